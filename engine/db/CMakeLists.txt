# The public Database API (database.h, transaction.h): opening, ingest with index
# maintenance, remove, stat, verify, dump. Links every stage before it.
motiondb_stage(motiondb_db
  SOURCES database.cc ingest.cc index_api.cc query_api.cc stat.cc verify.cc verify_index.cc dump.cc dump_index.cc positions.cc
  DEPS motiondb_query motiondb_index motiondb_store nlohmann_json::nlohmann_json)
