# Low-level storage: the LMDB environment, record encoding, catalog reads, frame chunks.
motiondb_stage(motiondb_store
  SOURCES lmdb_env.cc records.cc catalog.cc frame_store.cc
  DEPS motiondb_format motiondb_core LMDB::LMDB Threads::Threads)
