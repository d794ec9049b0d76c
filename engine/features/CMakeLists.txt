# Joint-angle features (DESIGN.md step 2): Motion + BodyMap -> per-node feature
# matrices at the analysis rate. See features.h.
set(_features_deps motiondb_core Eigen3::Eigen)
if(TARGET motiondb_body)
  list(APPEND _features_deps motiondb_body)
endif()
motiondb_stage(motiondb_features
  SOURCES
    landmark_kinematics.cc
    body_points.cc
    frame_features.cc
    resample.cc
    features.cc
  DEPS ${_features_deps})
