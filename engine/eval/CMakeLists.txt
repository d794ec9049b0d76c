# Leave-one-out retrieval evaluation over a labelled database (`motiondb eval`),
# and the brute-force DTW baseline it compares against (`--baseline dtw`).
motiondb_stage(motiondb_eval SOURCES evaluate.cc dtw_baseline.cc
  DEPS motiondb_ingest motiondb_db motiondb_query motiondb_index motiondb_features motiondb_body)
