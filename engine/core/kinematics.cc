// ValidateMotion and JointPositions (motiondb/kinematics.h).
#include "motiondb/kinematics.h"

#include <cmath>
#include <string>

#include "engine/core/rotation.h"

namespace motiondb {

Status ValidateMotion(const Motion& m) {
  if (m.skeleton.joints.empty()) return Status::InvalidArgument("motion has no joints");
  for (size_t j = 0; j < m.skeleton.joints.size(); ++j) {
    const int32_t parent = m.skeleton.joints[j].parent;
    if ((j == 0) != (parent < 0) || parent >= static_cast<int32_t>(j))
      return Status::InvalidArgument("joint '" + m.skeleton.joints[j].name + "' has a bad parent");
  }
  if (!(m.frame_time > 0) || !std::isfinite(m.frame_time))
    return Status::InvalidArgument("frame time must be positive");
  if (m.values.size() != static_cast<size_t>(m.frame_count) * m.channel_count())
    return Status::InvalidArgument("motion holds " + std::to_string(m.values.size()) + " values, expected " +
                                   std::to_string(static_cast<size_t>(m.frame_count) * m.channel_count()));
  for (float v : m.values)
    if (!std::isfinite(v)) return Status::InvalidArgument("motion holds a non-finite value");
  return Status::OK();
}

Status JointPositions(const Motion& motion, uint32_t begin, uint32_t end, std::vector<float>* out) {
  MOTIONDB_RETURN_IF_ERROR(ValidateMotion(motion));
  if (begin > end || end > motion.frame_count)
    return Status::InvalidArgument("frames " + std::to_string(begin) + ":" + std::to_string(end) + " outside 0:" +
                                   std::to_string(motion.frame_count));
  const size_t joints = motion.skeleton.joints.size();
  std::vector<float> xyz;
  xyz.reserve(static_cast<size_t>(end - begin) * joints * 3);
  Pose pose;
  for (uint32_t f = begin; f < end; ++f) {
    ForwardKinematics(motion.skeleton, motion.frame(f), &pose);
    for (const Eigen::Vector3d& p : pose.position)
      for (int a = 0; a < 3; ++a) xyz.push_back(static_cast<float>(p[a]));
  }
  *out = std::move(xyz);
  return Status::OK();
}

}  // namespace motiondb
