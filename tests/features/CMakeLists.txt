# Humanoid motions built in code, shared by the features and eval tests and
# compiled once (its Eigen geometry is one of the slowest test sources).
add_library(motiondb_test_rig STATIC humanoid_rig.cc)
target_include_directories(motiondb_test_rig PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(motiondb_test_rig PUBLIC motiondb_features)

motiondb_test(features_test
  SOURCES features_test.cc
  DEPS motiondb_features motiondb_test_rig)

# Real captures (../shared/data) through the importer and the body model.
motiondb_test(features_data_test
  SOURCES real_data_test.cc
  DEPS motiondb_features motiondb_io motiondb_body)
