# Leave-one-out retrieval evaluation over a labelled database (`motiondb eval`).
motiondb_stage(motiondb_eval SOURCES evaluate.cc DEPS motiondb_ingest motiondb_db)
