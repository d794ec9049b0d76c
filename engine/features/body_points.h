// BodyPoints: the world positions, frame by frame, of the points of the body
// that features measure — landmark joints plus a hand end and a toe per side —
// resolved once per skeleton from its BodyMap.
//
// Rigs differ in which optional joints they have and in placeholder joints that
// sit on top of another (CMU's lclavicle and lowerneck have zero offsets;
// Bandai's end sites are zero). Every point is therefore resolved to a weighted
// sum of joint positions and end sites so that each segment between two points
// keeps its anatomical meaning on every rig (see the rules in body_points.cc).
// Only the toe may stay unresolved: a foot direction then falls back to the
// body's forward direction (features.cc).
//
// Failure: Resolve returns InvalidArgument when a required landmark is missing
// or out of range, or the legs or arms have zero length; `*this` is then
// unspecified.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "engine/body/body_map.h"
#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::features {

enum class Point : uint8_t {
  kPelvis,
  kChest,
  kNeck,
  kHead,
  kLeftArmRoot,  // clavicle, or the chest when the rig has no real clavicle
  kLeftShoulder,
  kLeftElbow,
  kLeftWrist,
  kLeftHandEnd,  // centroid of the hand's first bones, or a straight wrist
  kRightArmRoot,
  kRightShoulder,
  kRightElbow,
  kRightWrist,
  kRightHandEnd,
  kLeftHip,
  kLeftKnee,
  kLeftAnkle,
  kLeftToe,  // may be unresolved (see toe_resolved)
  kRightHip,
  kRightKnee,
  kRightAnkle,
  kRightToe,
};
inline constexpr int kPointCount = 22;

class BodyPoints {
 public:
  // Resolves the points for `motion`'s skeleton and computes them for every frame.
  // REQUIRES: motion.values.size() == frame_count * channel_count.
  Status Resolve(const Motion& motion, const body::BodyMap& map);

  uint32_t frames() const { return frames_; }
  const Eigen::Vector3d& at(uint32_t frame, Point p) const {
    return positions_[static_cast<size_t>(frame) * kPointCount + static_cast<size_t>(p)];
  }
  // False when the rig has no usable toe on that side.
  bool toe_resolved(bool left) const { return toe_resolved_[left ? 0 : 1]; }
  // Joints posed per frame (the landmarks' ancestors and a few hand/foot joints).
  size_t posed_joint_count() const { return posed_joint_count_; }

 private:
  struct Term {
    int joint;
    bool end_site;
    double weight;
  };
  using Recipe = std::vector<Term>;  // position = sum of weight * point

  std::array<Recipe, kPointCount> recipes_;
  std::array<bool, 2> toe_resolved_{};
  uint32_t frames_ = 0;
  size_t posed_joint_count_ = 0;
  std::vector<Eigen::Vector3d> positions_;  // frames_ * kPointCount

  friend class PointResolver;
};

}  // namespace motiondb::features
