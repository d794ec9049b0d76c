# Query scoring primitives (docs/design.md#queries): KMP matching, pattern-list
# similarity, hierarchical fusion and ranking, the exact stage's distance. See README.md.
motiondb_stage(motiondb_query
  SOURCES
    kmp.cc
    similarity.cc
    soft_alignment.cc
    fusion.cc
    dtw.cc
    motion_distance.cc
    hot_index.cc
    query_engine.cc
  DEPS motiondb_index motiondb_store motiondb_core Eigen3::Eigen)
