# The hierarchical motion index: analysis (features -> ISOMAP -> descriptors),
# its records, incremental maintenance and the full build.
motiondb_stage(motiondb_index
  SOURCES params.cc analysis.cc index_records.cc index_store.cc builder.cc builder_memory.cc
  DEPS motiondb_store motiondb_pattern motiondb_segment motiondb_features motiondb_body motiondb_fbs)
