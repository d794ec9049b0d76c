#include "engine/io/asf_to_bvh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/rotation.h"

namespace motiondb::io {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Euler angles (degrees, indexed by axis) with R = Rz(z) * Rx(x) * Ry(y).
// From the matrix entries of that product: R(2,1) = sin x,
// R(0,1) = -sin z cos x, R(1,1) = cos z cos x, R(2,0) = -cos x sin y,
// R(2,2) = cos x cos y. Near gimbal lock (|sin x| ~ 1) atan2 still returns a
// valid pair, so the rotation is reproduced exactly even there.
std::array<double, 3> EulerZxyDegrees(const Eigen::Quaterniond& q) {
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

bool HasPosition(const Joint& j) {
  return std::any_of(j.channels.begin(), j.channels.end(), [](Channel c) { return !IsRotation(c); });
}
bool HasRotation(const Joint& j) {
  return std::any_of(j.channels.begin(), j.channels.end(), [](Channel c) { return IsRotation(c); });
}

}  // namespace

Motion ConvertAsfToBvhConvention(const Motion& motion, uint32_t begin, uint32_t end) {
  const Skeleton& src = motion.skeleton;
  Motion out;
  out.source = SourceFormat::kBvh;
  out.frame_time = motion.frame_time;
  out.frame_count = end - begin;
  out.skeleton.name = src.name;
  out.skeleton.length_unit = src.length_unit;
  out.skeleton.angles_in_radians = false;
  for (const Joint& j : src.joints) {
    Joint b;
    b.name = j.name;
    b.parent = j.parent;
    b.offset = j.offset;
    b.end_site = j.end_site;
    if (HasPosition(j))
      b.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
    if (HasRotation(j)) {
      for (Channel c : {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation})
        b.channels.push_back(c);
    }
    out.skeleton.joints.push_back(std::move(b));
  }
  out.values.reserve(static_cast<size_t>(out.frame_count) * out.channel_count());
  for (uint32_t f = begin; f < end; ++f) {
    const float* frame = motion.frame(f).data();
    for (const Joint& j : src.joints) {
      if (HasPosition(j)) {
        Eigen::Vector3d t = LocalTranslation(j, frame);
        for (int a = 0; a < 3; ++a) out.values.push_back(static_cast<float>(t[a]));
      }
      if (HasRotation(j)) {
        std::array<double, 3> e = EulerZxyDegrees(LocalRotation(src, j, frame));
        for (int a : {2, 0, 1}) out.values.push_back(static_cast<float>(e[static_cast<size_t>(a)]));
      }
      frame += j.channels.size();
    }
  }
  return out;
}

}  // namespace motiondb::io
