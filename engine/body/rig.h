// Rig: a skeleton prepared for mapping — child lists, an Euler tour for O(1)
// ancestor tests, name cues per joint, which joints are left out
// (finger/face/prop subtrees), bone lengths and each joint's reach (the
// length of the longest body chain below it), and the poses geometry is read
// from.
//
// Lengths and directions are kept apart, because rigs differ in their rest
// frames (engine/body/README.md, "Rest frames"). A bone's length is the norm of
// its offset, the same in every pose of every rig convention, so everything the
// mappers decide from lengths (junctions, limb chains, zero-length helpers,
// the middle of the spine) holds whatever a joint's rest frame is. Directions
// (which branch rises to the head, which leg is the left one) are read from
// standing poses only: the rest pose when it is one, else frames of the
// capture (topology_mapper.cc).
//
// Rest pose = forward kinematics of the frame whose rotations are zero and
// whose position channels hold the joints' own offsets, so rigs that animate
// every joint's translation (Bandai) keep their bone lengths. Everything is
// O(joints) (plus O(joints) per sampled frame); BuildRig refuses only
// skeletons whose parent links are broken and motions whose values do not
// fit their skeleton.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/body/joint_names.h"
#include "engine/core/rotation.h"
#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::body {

struct Rig {
  const Skeleton* skeleton = nullptr;
  std::vector<std::vector<int>> children;
  std::vector<int> depth;
  std::vector<int> enter, leave;          // Euler tour: a is an ancestor of d iff
                                          // enter[a] <= enter[d] && leave[d] <= leave[a]
  Pose rest_pose;                         // the zero frame's world transforms
  std::vector<Eigen::Vector3d> rest;      // rest_pose.position
  // Frames of the capture, evenly spaced (empty when mapping a bare skeleton).
  std::vector<Pose> frames;
  std::vector<JointName> names;
  std::vector<bool> excluded;             // in an ignored subtree (or its root)
  std::vector<double> bone;               // length of the bone from the parent (0 at the root)
  std::vector<double> root_distance;      // summed bone lengths from the root
  std::vector<double> reach;              // longest path to a body leaf below
  // Body size: the reach of the first joint where the rig branches (so a long
  // root offset, as Bandai's joint_Root -> Hips, does not inflate it).
  double scale = 0.0;
  // Bones shorter than this are zero-length helpers (see rig.cc).
  double coincide_tolerance = 0.0;

  int size() const { return static_cast<int>(children.size()); }
  int parent(int j) const { return skeleton->joints[static_cast<size_t>(j)].parent; }
  // a is d or an ancestor of d.
  bool IsAncestor(int a, int d) const {
    return enter[static_cast<size_t>(a)] <= enter[static_cast<size_t>(d)] &&
           leave[static_cast<size_t>(d)] <= leave[static_cast<size_t>(a)];
  }
  int Lca(int a, int b) const;
  // The summed lengths of the bones on the tree path between a and b: how far
  // apart they are along the body, in any pose.
  double TreeDistance(int a, int b) const;
  // True when only zero-length bones (helpers) lie between a and b.
  bool Coincident(int a, int b) const { return TreeDistance(a, b) <= coincide_tolerance; }
  // True when the joint may be a landmark: in the body and not a helper.
  bool IsCandidate(int j) const {
    return !excluded[static_cast<size_t>(j)] && names[static_cast<size_t>(j)].cls == NameClass::kBody;
  }
  // Length of the branch that starts at child c: its bone plus its reach.
  double BranchLength(int c) const { return bone[static_cast<size_t>(c)] + reach[static_cast<size_t>(c)]; }
  // The joints strictly between `top` (an ancestor) and `bottom`, top-down.
  std::vector<int> PathBetween(int top, int bottom) const;
};

// How many frames of a capture BuildRig poses: evenly spaced over the take,
// enough that a walk, a squat or a dance shows standing frames among them
// (a standing moment lasts ~0.3 s of a stride), few enough that mapping costs
// no more than reading the file (64 x joints transforms).
inline constexpr int kPoseSamples = 64;

// `motion` may be null (a bare skeleton: the rest pose is the only pose);
// otherwise its values must fit `skeleton`, which must be motion->skeleton.
Status BuildRig(const Skeleton& skeleton, const Motion* motion, Rig* out);

}  // namespace motiondb::body
