// LandmarkKinematics: forward kinematics restricted to the joints that features
// measure (the landmark joints, a few joints near the hands and feet) and their
// ancestors.
//
// Big rigs carry 150+ joints (fingers, face, helpers) of which features need
// about 30; computing only those keeps feature extraction in the milliseconds
// per thousand frames. The per-joint math is engine/core/rotation.h's
// (LocalRotation, LocalTranslation), so results match ForwardKinematics exactly
// for the joints computed. Entries of joints that were not asked for are left
// unspecified.
//
// Ownership: holds a pointer to the skeleton given to Init, which must outlive
// this object. Not thread-safe; use one object per thread.
#pragma once

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "engine/core/rotation.h"
#include "motiondb/motion.h"

namespace motiondb::features {

class LandmarkKinematics {
 public:
  // Prepares FK for `targets` (joint indices; out-of-range ones are ignored)
  // and every ancestor of them.
  void Init(const Skeleton& skeleton, std::span<const int> targets);

  // Poses the prepared joints for one frame.
  // REQUIRES: Init was called; frame.size() == skeleton.channel_count().
  void Compute(std::span<const float> frame);

  // World position / rotation of a prepared joint in the last Compute.
  const Eigen::Vector3d& position(int joint) const {
    return pose_.position[static_cast<size_t>(joint)];
  }
  const Eigen::Quaterniond& rotation(int joint) const {
    return pose_.rotation[static_cast<size_t>(joint)];
  }
  // World position of a prepared joint's end site (its position if it has none).
  Eigen::Vector3d EndSite(int joint) const { return EndSitePosition(*skeleton_, pose_, joint); }

  // How many joints each Compute poses (for reports and benchmarks).
  size_t posed_joint_count() const { return order_.size(); }

 private:
  const Skeleton* skeleton_ = nullptr;
  std::vector<int> order_;             // prepared joints, parents before children
  std::vector<size_t> channel_start_;  // first channel of every joint in a frame
  Pose pose_;
};

}  // namespace motiondb::features
