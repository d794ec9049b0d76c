#include "engine/features/landmark_kinematics.h"

#include <algorithm>

namespace motiondb::features {

void LandmarkKinematics::Init(const Skeleton& skeleton, std::span<const int> targets) {
  skeleton_ = &skeleton;
  const size_t n = skeleton.joints.size();
  std::vector<bool> needed(n, false);
  for (int t : targets) {
    // Walk up to the root, stopping where an earlier target already marked the path.
    for (int j = t; j >= 0 && static_cast<size_t>(j) < n && !needed[static_cast<size_t>(j)];
         j = skeleton.joints[static_cast<size_t>(j)].parent) {
      needed[static_cast<size_t>(j)] = true;
    }
  }
  // Parents come before children in Skeleton::joints, so index order is a valid
  // evaluation order.
  order_.clear();
  for (size_t j = 0; j < n; ++j)
    if (needed[j]) order_.push_back(static_cast<int>(j));

  channel_start_.assign(n, 0);
  size_t cursor = 0;
  for (size_t j = 0; j < n; ++j) {
    channel_start_[j] = cursor;
    cursor += skeleton.joints[j].channels.size();
  }
  pose_.rotation.assign(n, Eigen::Quaterniond::Identity());
  pose_.position.assign(n, Eigen::Vector3d::Zero());
}

void LandmarkKinematics::Compute(std::span<const float> frame) {
  for (int j : order_) {
    const size_t u = static_cast<size_t>(j);
    const Joint& joint = skeleton_->joints[u];
    const float* ch = frame.data() + channel_start_[u];
    const Eigen::Quaterniond local_r = LocalRotation(*skeleton_, joint, ch);
    const Eigen::Vector3d local_t = LocalTranslation(joint, ch);
    if (joint.parent < 0) {
      pose_.rotation[u] = local_r;
      pose_.position[u] = local_t;
    } else {
      const size_t p = static_cast<size_t>(joint.parent);
      pose_.position[u] = pose_.position[p] + pose_.rotation[p] * local_t;
      pose_.rotation[u] = pose_.rotation[p] * local_r;
    }
  }
}

}  // namespace motiondb::features
