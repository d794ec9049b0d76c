# The public Database API (database.h, transaction.h, maintenance.h): opening,
# ingest with index maintenance, remove, stat, verify, dump; backup, recover,
# load. Links every stage before it.
motiondb_stage(motiondb_db
  SOURCES database.cc ingest.cc remove.cc index_api.cc query_api.cc stat.cc verify.cc verify_index.cc dump.cc
          dump_index.cc positions.cc backup.cc recover.cc load.cc
  DEPS motiondb_query motiondb_index motiondb_store nlohmann_json::nlohmann_json)
