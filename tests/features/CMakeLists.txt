motiondb_test(features_test
  SOURCES features_test.cc humanoid_rig.cc
  DEPS motiondb_features)

# Real captures (../shared/data) through the importer and the body model.
motiondb_test(features_data_test
  SOURCES real_data_test.cc
  DEPS motiondb_features motiondb_io motiondb_body)
