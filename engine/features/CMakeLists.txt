# Joint-angle features (docs/design.md#features): Motion + BodyMap -> per-node feature
# matrices at the analysis rate. See features.h.
motiondb_stage(motiondb_features
  SOURCES
    landmark_kinematics.cc
    body_points.cc
    frame_features.cc
    resample.cc
    features.cc
    travel.cc
    signature.cc
  DEPS motiondb_body motiondb_core Eigen3::Eigen)
