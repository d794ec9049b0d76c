motiondb_test(pattern_test
  SOURCES qt_cluster_test.cc descriptor_test.cc pattern_library_test.cc kmeans_test.cc
  DEPS motiondb_pattern)
