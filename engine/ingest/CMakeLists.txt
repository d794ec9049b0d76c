# Ingesting files, folders and globs with labels (what `motiondb ingest` does).
motiondb_stage(motiondb_ingest
  SOURCES labels.cc pipeline.cc bulk_ingest.cc
  DEPS motiondb_db motiondb_io)
