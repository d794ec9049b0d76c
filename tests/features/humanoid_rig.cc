#include "humanoid_rig.h"

#include <cmath>
#include <numbers>

namespace motiondb::features::testing {

namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

struct Bone {
  const char* name;
  int parent;
  Vector3d offset;
  bool end_site;
  Vector3d end;
};

std::vector<Bone> CanonicalBones() {
  std::vector<Bone> b = {
      {"hips", -1, {0, 0, 0}, false, Vector3d::Zero()},
      {"spine", kHips, {0, 10, 0}, false, Vector3d::Zero()},
      {"chest", kSpine, {0, 15, 0}, false, Vector3d::Zero()},
      {"neck", kChest, {0, 20, 0}, false, Vector3d::Zero()},
      {"head", kNeck, {0, 10, 0}, true, {0, 15, 0}},
  };
  for (double side : {1.0, -1.0}) {  // left = +X
    const int base = static_cast<int>(b.size());
    b.push_back({side > 0 ? "l_clavicle" : "r_clavicle", kChest, {side * 3, 17, 0}, false, Vector3d::Zero()});
    b.push_back({side > 0 ? "l_shoulder" : "r_shoulder", base, {side * 14, 0, 0}, false, Vector3d::Zero()});
    b.push_back({side > 0 ? "l_elbow" : "r_elbow", base + 1, {side * 28, 0, 0}, false, Vector3d::Zero()});
    b.push_back({side > 0 ? "l_wrist" : "r_wrist", base + 2, {side * 25, 0, 0}, false, Vector3d::Zero()});
    b.push_back({side > 0 ? "l_fingers" : "r_fingers", base + 3, {side * 8, 0, 0}, true,
                 {side * 8, 0, 0}});
  }
  for (double side : {1.0, -1.0}) {
    const int base = static_cast<int>(b.size());
    b.push_back({side > 0 ? "l_hip" : "r_hip", kHips, {side * 9, -5, 0}, false, Vector3d::Zero()});
    b.push_back({side > 0 ? "l_knee" : "r_knee", base, {0, -42, 0}, false, Vector3d::Zero()});
    b.push_back({side > 0 ? "l_ankle" : "r_ankle", base + 1, {0, -42, 0}, false, Vector3d::Zero()});
    b.push_back({side > 0 ? "l_toe" : "r_toe", base + 2, {0, -7, 14}, true, {0, 0, 5}});
  }
  return b;
}

// The direction a joint's bone points in the canonical rest pose.
Vector3d BoneDirection(const std::vector<Bone>& bones, int j) {
  for (size_t c = 0; c < bones.size(); ++c)
    if (bones[c].parent == j) return bones[c].offset.normalized();
  return bones[static_cast<size_t>(j)].end.normalized();
}

body::BodyMap HumanoidMap() {
  using body::Landmark;
  body::BodyMap map;
  const int landmark_joint[body::kLandmarkCount] = {
      kHips, kSpine, kChest, kNeck, kHead, kLClavicle, kLShoulder, kLElbow, kLWrist,
      kRClavicle, kRShoulder, kRElbow, kRWrist, kLHip, kLKnee, kLAnkle, kLToe,
      kRHip, kRKnee, kRAnkle, kRToe};
  for (int i = 0; i < body::kLandmarkCount; ++i) map.landmarks[static_cast<size_t>(i)] = landmark_joint[i];
  auto leaf = [&](Node n) -> std::vector<int>& {
    return map.leaf_joints[static_cast<size_t>(static_cast<int>(n) - kFirstLeaf)];
  };
  leaf(Node::kHead) = {kNeck, kHead};
  leaf(Node::kTorso) = {kHips, kSpine, kChest};
  leaf(Node::kLeftArm) = {kLClavicle, kLShoulder};
  leaf(Node::kLeftHand) = {kLElbow, kLWrist, kLFingers};
  leaf(Node::kRightArm) = {kRClavicle, kRShoulder};
  leaf(Node::kRightHand) = {kRElbow, kRWrist, kRFingers};
  leaf(Node::kLeftLeg) = {kLHip};
  leaf(Node::kLeftFoot) = {kLKnee, kLAnkle, kLToe};
  leaf(Node::kRightLeg) = {kRHip};
  leaf(Node::kRightFoot) = {kRKnee, kRAnkle, kRToe};
  map.method = "test";
  return map;
}

std::vector<Channel> RotationChannels(RigStyle style) {
  if (style == RigStyle::kTPose) return {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  return {Channel::kXrotation, Channel::kYrotation, Channel::kZrotation};
}

// Euler angles (degrees) of q in the rig's channel order.
Vector3d ChannelAngles(RigStyle style, const Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  const Vector3d a = style == RigStyle::kTPose ? r.eulerAngles(2, 0, 1) : r.eulerAngles(0, 1, 2);
  return a / kDeg;
}

Quaterniond Rx(double deg) { return Quaterniond(AngleAxisd(deg * kDeg, Vector3d::UnitX())); }
Quaterniond Ry(double deg) { return Quaterniond(AngleAxisd(deg * kDeg, Vector3d::UnitY())); }
Quaterniond Rz(double deg) { return Quaterniond(AngleAxisd(deg * kDeg, Vector3d::UnitZ())); }

}  // namespace

Humanoid MakeHumanoid(RigStyle style, double scale) {
  Humanoid rig;
  rig.style = style;
  rig.map = HumanoidMap();
  const std::vector<Bone> bones = CanonicalBones();
  for (size_t j = 0; j < bones.size(); ++j) {
    if (style == RigStyle::kTPose) {
      rig.rest_frame.push_back(Quaterniond::Identity());
    } else {
      // Local X along the bone, rolled by an arbitrary per-joint angle.
      const Quaterniond along = Quaterniond::FromTwoVectors(Vector3d::UnitX(),
                                                            BoneDirection(bones, static_cast<int>(j)));
      rig.rest_frame.push_back(along * Quaterniond(AngleAxisd(0.7 * static_cast<double>(j) + 0.3,
                                                              Vector3d::UnitX())));
    }
  }
  for (size_t j = 0; j < bones.size(); ++j) {
    const Bone& b = bones[j];
    Joint joint;
    joint.name = b.name;
    joint.parent = b.parent;
    const Quaterniond parent_frame =
        b.parent >= 0 ? rig.rest_frame[static_cast<size_t>(b.parent)] : Quaterniond::Identity();
    const Vector3d offset = parent_frame.conjugate() * (scale * b.offset);
    joint.offset = {offset.x(), offset.y(), offset.z()};
    if (b.parent < 0)
      joint.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
    for (Channel c : RotationChannels(style)) joint.channels.push_back(c);
    if (b.end_site) {
      const Vector3d end = rig.rest_frame[j].conjugate() * (scale * b.end);
      joint.end_site = std::array<double, 3>{end.x(), end.y(), end.z()};
    }
    rig.skeleton.joints.push_back(joint);
  }
  return rig;
}

CanonicalPose TransformPose(const CanonicalPose& pose, const Quaterniond& rotation,
                            const Vector3d& translation, double scale) {
  CanonicalPose out = pose;
  out.root_position = rotation * (scale * pose.root_position) + translation;
  out.local[kHips] = rotation * pose.local[kHips];
  return out;
}

Motion MakeMotion(const Humanoid& rig, double fps, double seconds, const PoseAt& pose_at) {
  Motion m;
  m.skeleton = rig.skeleton;
  m.frame_time = 1.0 / fps;
  m.frame_count = static_cast<uint32_t>(std::llround(seconds * fps)) + 1;
  for (uint32_t f = 0; f < m.frame_count; ++f) {
    const CanonicalPose pose = pose_at(static_cast<double>(f) / fps);
    for (int j = 0; j < kHumanoidJoints; ++j) {
      const size_t u = static_cast<size_t>(j);
      const int parent = rig.skeleton.joints[u].parent;
      const Quaterniond parent_frame =
          parent >= 0 ? rig.rest_frame[static_cast<size_t>(parent)] : Quaterniond::Identity();
      // World rotations of this rig are the canonical ones times C_j.
      const Quaterniond q = parent_frame.conjugate() * pose.local[u] * rig.rest_frame[u];
      if (parent < 0)
        for (int a = 0; a < 3; ++a) m.values.push_back(static_cast<float>(pose.root_position[a]));
      const Vector3d angles = ChannelAngles(rig.style, q);
      for (int a = 0; a < 3; ++a) m.values.push_back(static_cast<float>(angles[a]));
    }
  }
  return m;
}

CanonicalPose WalkPose(double t, double speed, double turn_rate, double heading0) {
  CanonicalPose p;
  const double heading = heading0 + turn_rate * t;
  // Root travel along the heading (forward = Ry(heading) * +Z), integrated exactly.
  Vector3d travel;
  if (std::abs(turn_rate) < 1e-12) {
    travel = speed * t * Vector3d(std::sin(heading0), 0, std::cos(heading0));
  } else {
    travel = speed / turn_rate *
             Vector3d(std::cos(heading0) - std::cos(heading), 0, std::sin(heading) - std::sin(heading0));
  }
  const double phase = 2 * kPi * t;  // one stride per second
  p.root_position = travel + Vector3d(0, 95 + 2 * std::sin(2 * phase), 0);
  p.local[kHips] = Ry(heading / kDeg) * Ry(6 * std::sin(phase)) * Rx(3);
  p.local[kSpine] = Ry(-4 * std::sin(phase));
  p.local[kChest] = Rx(4) * Ry(-5 * std::sin(phase));
  p.local[kNeck] = Rx(-5);
  p.local[kHead] = Rx(5 * std::sin(2 * phase));
  for (double side : {1.0, -1.0}) {
    const int arm = side > 0 ? kLClavicle : kRClavicle;
    const int leg = side > 0 ? kLHip : kRHip;
    const double s = side * std::sin(phase);
    p.local[static_cast<size_t>(arm)] = Rz(side * 5);
    // Arms down from the T-pose, swinging opposite to the leg on their side.
    p.local[static_cast<size_t>(arm + 1)] = Rx(25 * s) * Rz(-side * 75);
    p.local[static_cast<size_t>(arm + 2)] = Ry(side * (20 + 10 * s));
    p.local[static_cast<size_t>(arm + 3)] = Rz(-side * 10);
    p.local[static_cast<size_t>(leg)] = Rx(-25 * s);
    p.local[static_cast<size_t>(leg + 1)] = Rx(20 + 20 * std::cos(phase + side * kPi / 2));
    p.local[static_cast<size_t>(leg + 2)] = Rx(-10 * s);
  }
  return p;
}

}  // namespace motiondb::features::testing
