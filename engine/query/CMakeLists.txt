# Query scoring primitives (docs/design.md#queries): KMP matching, pattern-list
# similarity, hierarchical fusion and ranking, the exact stage's distance. See README.md.
motiondb_stage(motiondb_query
  SOURCES
    kmp.cc
    similarity.cc
    soft_alignment.cc
    pattern_pyramid.cc
    fusion.cc
    dtw.cc
    motion_distance.cc
    hot_index.cc
    visit_queue.cc
    query_engine.cc
  DEPS motiondb_index motiondb_store motiondb_core Eigen3::Eigen)
# The alignment kernels' clones (dtw.cc, simd.h). Without trapping math GCC
# may compute both sides of `a > 0 ? a : 0` and vectorise it as MAXPS; the
# values are the same, only floating-point exception flags could differ,
# and motiondb never reads them. -Wno-psabi: the kernels' internal helpers
# pass 8-float vectors by value, whose calling convention differs with and
# without AVX; they are inlined into each clone, so no call crosses it.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(dtw.cc PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-Wno-psabi")
endif()
