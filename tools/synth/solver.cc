#include "tools/synth/solver.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/rotation.h"

namespace motiondb::synth {

namespace {

constexpr double kDeg = 180 / std::numbers::pi;
constexpr double kRad = std::numbers::pi / 180;

float RoundAngle(double degrees) { return static_cast<float>(std::nearbyint(degrees * 1e4) / 1e4); }
float RoundLength(double cm) { return static_cast<float>(std::nearbyint(cm * 1e3) / 1e3); }

// The rotation the skeleton's Z X Y channels express for angles by axis
// (EulerRotation's "ZXY", skipping the axes that are exactly zero: the leg
// solver needs several of these per frame).
Eigen::Quaterniond FromZXY(const std::array<double, 3>& deg) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  if (deg[2] != 0) q = AxisRotation(2, deg[2] * kRad);
  if (deg[0] != 0) q = q * AxisRotation(0, deg[0] * kRad);
  if (deg[1] != 0) q = q * AxisRotation(1, deg[1] * kRad);
  return q;
}

// Channel index of joint j's first channel: the root has 6, every other joint 3.
size_t ChannelOffset(int j) { return j == 0 ? 0 : 3 + 3 * static_cast<size_t>(j); }

void WriteRotation(const std::array<double, 3>& deg, float* channels) {
  channels[0] = RoundAngle(deg[2]);  // Zrotation
  channels[1] = RoundAngle(deg[0]);  // Xrotation
  channels[2] = RoundAngle(deg[1]);  // Yrotation
}

struct LegAngles {
  std::array<double, 3> thigh{}, shin{}, foot{};
};

// Two-bone IK in the pelvis frame: `to_ankle` is the vector from the hip joint
// to the ankle target. The leg plane is first turned about Z (abduction), then
// the thigh pitched about X so that the bent leg points at the target; the
// knee only flexes backwards (+X).
LegAngles SolveLeg(const BodyDims& body, const Eigen::Vector3d& to_ankle) {
  const double l1 = body.thigh, l2 = body.shin;
  LegAngles leg;
  const double abduction = std::atan2(to_ankle.x(), std::max(1e-9, -to_ankle.y()));
  const double c = std::cos(abduction), s = std::sin(abduction);
  // In the leg plane (rotated back by -abduction): x' = 0.
  const double y = -s * to_ankle.x() + c * to_ankle.y();
  const double z = to_ankle.z();
  // A straight leg is a singular pose; keep the knee bent by at least the
  // thousandth of a length that float32 can still resolve.
  const double reach = std::clamp(std::hypot(y, z), std::abs(l1 - l2) + 1e-3, (l1 + l2) * 0.9999);
  const double cos_knee = (reach * reach - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  const double knee = std::acos(std::clamp(cos_knee, -1.0, 1.0));
  const double bent = std::atan2(-l2 * std::sin(knee), l1 + l2 * std::cos(knee));
  const double target = std::atan2(z, -y);
  leg.thigh = {(bent - target) * kDeg, 0, abduction * kDeg};
  leg.shin = {knee * kDeg, 0, 0};
  return leg;
}

}  // namespace

std::array<double, 3> EulerZXY(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  // Rz Rx Ry = [.. -sz cx ..; .. cz cx ..; -cx sy, sx, cx cy].
  const double x = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  const double z = std::atan2(-r(0, 1), r(1, 1));
  const double y = std::atan2(-r(2, 0), r(2, 2));
  return {x * kDeg, y * kDeg, z * kDeg};
}

void SolveFrame(const BodyDims& body, const Skeleton& skeleton, const BodyPose& pose,
                const Travel& travel, SolverState* state, std::span<float> out) {
  const Eigen::Quaterniond heading = AxisRotation(1, travel.heading * kRad);
  const Eigen::Vector3d origin(travel.x, 0, travel.z);
  const Eigen::Quaterniond root_rotation = heading * FromZXY(pose.pelvis_tilt);
  const Eigen::Vector3d root_position = origin + heading * pose.pelvis;

  // Root: position, then Z X Y rotation with its yaw kept continuous.
  std::array<double, 3> root_euler = EulerZXY(root_rotation);
  if (state->has_previous)
    root_euler[1] += 360 * std::nearbyint((state->root_yaw - root_euler[1]) / 360);
  state->has_previous = true;
  state->root_yaw = root_euler[1];
  for (int k = 0; k < 3; ++k) out[k] = RoundLength(root_position[k]);
  WriteRotation(root_euler, &out[3]);

  for (int j = 1; j < kJointCount; ++j)
    WriteRotation(pose.angles[j], &out[ChannelOffset(j)]);

  const Eigen::Quaterniond to_pelvis = root_rotation.conjugate();
  for (int side = 0; side < 2; ++side) {
    const int thigh = ThighOf(side);
    const auto& hip_offset = skeleton.joints[thigh].offset;
    const Eigen::Vector3d hip =
        root_position + root_rotation * Eigen::Vector3d(hip_offset[0], hip_offset[1], hip_offset[2]);
    const Eigen::Vector3d ankle = origin + heading * pose.ankle[side];
    LegAngles leg = SolveLeg(body, to_pelvis * (ankle - hip));
    // The foot's world rotation is the heading pitched by foot_pitch; undo
    // what the pelvis, thigh and shin already turned.
    const Eigen::Quaterniond above = root_rotation * FromZXY(leg.thigh) * FromZXY(leg.shin);
    const Eigen::Quaterniond wanted = heading * AxisRotation(0, pose.foot_pitch[side] * kRad);
    leg.foot = EulerZXY(above.conjugate() * wanted);
    WriteRotation(leg.thigh, &out[ChannelOffset(thigh)]);
    WriteRotation(leg.shin, &out[ChannelOffset(thigh + 1)]);
    WriteRotation(leg.foot, &out[ChannelOffset(thigh + 2)]);
  }
}

}  // namespace motiondb::synth
