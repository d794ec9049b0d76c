# The storage engine: LMDB environment, records, the Database API.
motiondb_stage(motiondb_store
  SOURCES lmdb_env.cc records.cc catalog.cc frame_store.cc database.cc ingest.cc
          stat.cc verify.cc dump.cc
  DEPS motiondb_format motiondb_core PkgConfig::LMDB nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(motiondb_store PRIVATE MOTIONDB_VERSION_STRING="${PROJECT_VERSION}")
