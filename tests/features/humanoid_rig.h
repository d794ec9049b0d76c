// A humanoid skeleton built in code, in two rig conventions, and procedural
// motions for it — the test inputs of the features stage (no captured data).
//
//  - RigStyle::kTPose: identity local frames, T-pose rest in world axes
//    (Y up, facing +Z, left = +X), channels "Z X Y" (CMU-like).
//  - RigStyle::kBonesAlongX: every joint's local X runs along its bone with an
//    arbitrary roll, so the all-zero rest pose lies in a heap (Bandai-like);
//    channels "X Y Z".
// Both are driven by the same CanonicalPose (local rotations in the kTPose
// convention plus the root position), so both move identically in the world.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "engine/body/body_map.h"
#include "motiondb/motion.h"

namespace motiondb::features::testing {

enum class RigStyle { kTPose, kBonesAlongX };

struct Humanoid {
  RigStyle style = RigStyle::kTPose;
  Skeleton skeleton;
  body::BodyMap map;
  std::vector<Eigen::Quaterniond> rest_frame;  // C_j: kTPose frame -> this rig's frame
};

// Joint indices of the humanoid (both styles).
enum HumanoidJoint : int {
  kHips, kSpine, kChest, kNeck, kHead,
  kLClavicle, kLShoulder, kLElbow, kLWrist, kLFingers,
  kRClavicle, kRShoulder, kRElbow, kRWrist, kRFingers,
  kLHip, kLKnee, kLAnkle, kLToe,
  kRHip, kRKnee, kRAnkle, kRToe,
  kHumanoidJoints
};

// `scale` multiplies every bone (the canonical body is ~1.7 units tall x 100).
Humanoid MakeHumanoid(RigStyle style, double scale = 1.0);

// One frame in the kTPose convention.
struct CanonicalPose {
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
  std::vector<Eigen::Quaterniond> local =
      std::vector<Eigen::Quaterniond>(kHumanoidJoints, Eigen::Quaterniond::Identity());
};
using PoseAt = std::function<CanonicalPose(double seconds)>;

// The pose moved rigidly in the world: rotated by `rotation` about the origin,
// then translated; root travel scaled by `scale` (pair with MakeHumanoid's).
CanonicalPose TransformPose(const CanonicalPose& pose, const Eigen::Quaterniond& rotation,
                            const Eigen::Vector3d& translation, double scale = 1.0);

// `seconds` of motion sampled at `fps` (frame 0 at t = 0).
Motion MakeMotion(const Humanoid& rig, double fps, double seconds, const PoseAt& pose_at);

// A walk: forward at `speed` (units/s, before scaling), turning at `turn_rate`
// (rad/s about +Y, positive = to the left), 1 stride/s, starting at heading
// `heading0` (0 = facing +Z).
CanonicalPose WalkPose(double t, double speed, double turn_rate, double heading0 = 0.0);

}  // namespace motiondb::features::testing
