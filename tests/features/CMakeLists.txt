motiondb_test(features_test
  SOURCES features_test.cc humanoid_rig.cc
  DEPS motiondb_features)
