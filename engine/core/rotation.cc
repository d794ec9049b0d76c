#include "engine/core/rotation.h"

#include <algorithm>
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

// From the matrix entries of Rz * Rx * Ry: R(2,1) = sin x,
// R(0,1) = -sin z cos x, R(1,1) = cos z cos x, R(2,0) = -cos x sin y,
// R(2,2) = cos x cos y. Near gimbal lock (|sin x| ~ 1) atan2 still returns a
// valid pair, so the rotation is reproduced exactly even there.
std::array<double, 3> EulerZxyDegrees(const Eigen::Quaterniond& q) {
  constexpr double kRadToDeg = 180.0 / std::numbers::pi;
  Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  double x = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  double z, y;
  if (std::fabs(r(2, 1)) < 1.0 - 1e-12) {
    z = std::atan2(-r(0, 1), r(1, 1));
    y = std::atan2(-r(2, 0), r(2, 2));
  } else {
    // Gimbal lock: only z + y (or z - y) is defined; put it all in z.
    z = std::atan2(r(1, 0), r(0, 0));
    y = 0.0;
  }
  return {x * kRadToDeg, y * kRadToDeg, z * kRadToDeg};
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

namespace {

// `angle` plus the multiple of 2 pi that brings it nearest to `near`.
double Unwrapped(double angle, double near) {
  const double two_pi = 2 * std::numbers::pi;
  return angle + two_pi * std::round((near - angle) / two_pi);
}

}  // namespace

bool RotationChannelsFor(const Skeleton& skeleton, const Joint& joint, const Eigen::Quaterniond& local,
                         const float* near, float* out) {
  std::array<size_t, 3> slot{};
  std::array<int, 3> axis{};
  int found = 0;
  for (size_t i = 0; i < joint.channels.size(); ++i) {
    if (!IsRotation(joint.channels[i])) continue;
    if (found == 3) return false;
    slot[found] = i, axis[found] = ChannelAxis(joint.channels[i]);
    ++found;
  }
  if (found != 3 || axis[0] == axis[1] || axis[1] == axis[2] || axis[0] == axis[2]) return false;
  const double unit = skeleton.angles_in_radians ? 1.0 : kDegToRad;
  Eigen::Quaterniond r = local;
  if (joint.axis != std::array<double, 3>{}) {
    const std::array<double, 3> axis_rad = {joint.axis[0] * unit, joint.axis[1] * unit, joint.axis[2] * unit};
    const Eigen::Quaterniond c = EulerRotation(axis_rad, joint.axis_order);
    r = c.conjugate() * local * c;
  }
  // R = R_a0(e0) R_a1(e1) R_a2(e2); for three distinct axes the other solution
  // is (e0 + pi, pi - e1, e2 + pi), since R_i(pi) R_j(t) = R_j(-t) R_i(pi) and
  // R_i(pi) R_k(pi) is a half turn about the third axis.
  const Eigen::Vector3d e = r.normalized().toRotationMatrix().eulerAngles(axis[0], axis[1], axis[2]);
  const double pi = std::numbers::pi;
  const std::array<Eigen::Vector3d, 2> candidates = {e, Eigen::Vector3d(e[0] + pi, pi - e[1], e[2] + pi)};
  std::array<double, 3> best{};
  double best_distance = INFINITY;
  for (const Eigen::Vector3d& c : candidates) {
    std::array<double, 3> a{};
    double distance = 0;
    for (int k = 0; k < 3; ++k) {
      double n = static_cast<double>(near[slot[k]]) * unit;
      if (!std::isfinite(n)) n = 0;
      a[k] = Unwrapped(c[k], n);
      distance += std::abs(a[k] - n);
    }
    if (distance < best_distance) best_distance = distance, best = a;
  }
  for (int k = 0; k < 3; ++k) out[slot[k]] = static_cast<float>(best[k] / unit);
  return true;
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
