// Rig: a skeleton prepared for mapping — child lists, an Euler tour for O(1)
// ancestor tests, rest-pose positions, name cues per joint, which joints are
// left out (finger/face/prop subtrees), and each joint's reach (the length of
// the longest body chain below it).
//
// Rest pose = forward kinematics of the frame whose rotations are zero and
// whose position channels hold the joints' own offsets, so rigs that animate
// every joint's translation (Bandai) keep their bone lengths. Everything is
// O(joints); BuildRig refuses only skeletons whose parent links are broken.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/body/joint_names.h"
#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::body {

struct Rig {
  const Skeleton* skeleton = nullptr;
  std::vector<std::vector<int>> children;
  std::vector<int> depth;
  std::vector<int> enter, leave;          // Euler tour: a is an ancestor of d iff
                                          // enter[a] <= enter[d] && leave[d] <= leave[a]
  std::vector<Eigen::Vector3d> rest;      // rest-pose world positions
  std::vector<JointName> names;
  std::vector<bool> excluded;             // in an ignored subtree (or its root)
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
  bool Coincident(int a, int b) const {
    return (rest[static_cast<size_t>(a)] - rest[static_cast<size_t>(b)]).norm() <= coincide_tolerance;
  }
  // True when the joint may be a landmark: in the body and not a helper.
  bool IsCandidate(int j) const {
    return !excluded[static_cast<size_t>(j)] && names[static_cast<size_t>(j)].cls == NameClass::kBody;
  }
  // Length of the branch that starts at child c: its bone plus its reach.
  double BranchLength(int c) const;
  // The joints strictly between `top` (an ancestor) and `bottom`, top-down.
  std::vector<int> PathBetween(int top, int bottom) const;
};

Status BuildRig(const Skeleton& skeleton, Rig* out);

}  // namespace motiondb::body
