# Low-level storage: the LMDB environment (and its guard against damaged files: lmdb_guard,
# lmdb_format, page_walk, data_file), record encoding, catalog reads, frame chunks.
motiondb_stage(motiondb_store
  SOURCES lmdb_env.cc lmdb_guard.cc lmdb_format.cc page_walk.cc data_file.cc records.cc catalog.cc frame_store.cc
  DEPS motiondb_format motiondb_core LMDB::LMDB Threads::Threads)
