#include "engine/core/rotation.h"

#include <cmath>
#include <numbers>

namespace motiondb {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;

int AxisOfLetter(char c) {
  switch (c) {
    case 'X': case 'x': return 0;
    case 'Y': case 'y': return 1;
    default: return 2;
  }
}
}  // namespace

Eigen::Quaterniond AxisRotation(int axis, double radians) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)));
}

Eigen::Quaterniond EulerRotation(const std::array<double, 3>& radians_by_axis,
                                 std::string_view order) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (char c : order) {
    int axis = AxisOfLetter(c);
    q = q * AxisRotation(axis, radians_by_axis[axis]);
  }
  return q;
}

Eigen::Quaterniond LocalRotation(const Skeleton& skeleton, const Joint& joint,
                                 const float* channels) {
  const double unit = skeleton.angles_in_radians ? 1.0 : kDegToRad;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (size_t i = 0; i < joint.channels.size(); ++i) {
    Channel c = joint.channels[i];
    if (!IsRotation(c)) continue;
    double a = static_cast<double>(channels[i]);
    if (!std::isfinite(a)) a = 0.0;  // importers refuse these; stay total anyway
    q = q * AxisRotation(ChannelAxis(c), a * unit);
  }
  if (joint.axis != std::array<double, 3>{}) {
    std::array<double, 3> axis_rad = {joint.axis[0] * unit, joint.axis[1] * unit,
                                      joint.axis[2] * unit};
    Eigen::Quaterniond c = EulerRotation(axis_rad, joint.axis_order);
    q = c * q * c.conjugate();
  }
  return q.normalized();
}

Eigen::Vector3d LocalTranslation(const Joint& joint, const float* channels) {
  Eigen::Vector3d t(joint.offset[0], joint.offset[1], joint.offset[2]);
  for (size_t i = 0; i < joint.channels.size(); ++i) {
    Channel c = joint.channels[i];
    if (IsRotation(c)) continue;
    double v = static_cast<double>(channels[i]);
    t[ChannelAxis(c)] = std::isfinite(v) ? v : 0.0;
  }
  return t;
}

void ForwardKinematics(const Skeleton& skeleton, std::span<const float> frame, Pose* out) {
  const size_t n = skeleton.joints.size();
  out->rotation.resize(n);
  out->position.resize(n);
  size_t cursor = 0;
  for (size_t j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    const float* ch = frame.data() + cursor;
    cursor += joint.channels.size();
    Eigen::Quaterniond local_r = LocalRotation(skeleton, joint, ch);
    Eigen::Vector3d local_t = LocalTranslation(joint, ch);
    if (joint.parent < 0) {
      out->rotation[j] = local_r;
      out->position[j] = local_t;
    } else {
      const size_t p = static_cast<size_t>(joint.parent);
      out->position[j] = out->position[p] + out->rotation[p] * local_t;
      out->rotation[j] = out->rotation[p] * local_r;
    }
  }
}

Eigen::Vector3d EndSitePosition(const Skeleton& skeleton, const Pose& pose, int joint) {
  const Joint& j = skeleton.joints[static_cast<size_t>(joint)];
  if (!j.end_site) return pose.position[static_cast<size_t>(joint)];
  Eigen::Vector3d e((*j.end_site)[0], (*j.end_site)[1], (*j.end_site)[2]);
  return pose.position[static_cast<size_t>(joint)] + pose.rotation[static_cast<size_t>(joint)] * e;
}

}  // namespace motiondb
