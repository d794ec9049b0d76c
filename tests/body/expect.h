// Small assertions shared by the body-model tests.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "engine/body/body_map.h"

namespace motiondb::body::testing {

// The name of the joint at landmark `l`, or "" when unset.
inline std::string At(const Skeleton& s, const BodyMap& m, Landmark l) {
  int j = m.landmark(l);
  return j >= 0 ? s.joints[static_cast<size_t>(j)].name : std::string();
}

// The leaf a joint is in, or nullopt when it is ignored.
inline std::optional<Node> LeafOf(const BodyMap& m, int joint) {
  for (int i = 0; i < kLeafCount; ++i)
    for (int j : m.leaf_joints[static_cast<size_t>(i)])
      if (j == joint) return static_cast<Node>(i + kFirstLeaf);
  return std::nullopt;
}

inline std::optional<Node> LeafOf(const Skeleton& s, const BodyMap& m, const std::string& name) {
  return LeafOf(m, s.find(name));
}

// Every joint is in exactly one leaf or in the ignored list.
inline void ExpectPartition(const Skeleton& s, const BodyMap& m) {
  std::vector<int> seen(s.joints.size(), 0);
  for (const auto& leaf : m.leaf_joints)
    for (int j : leaf) ++seen[static_cast<size_t>(j)];
  for (int j : m.ignored) ++seen[static_cast<size_t>(j)];
  for (size_t j = 0; j < seen.size(); ++j) EXPECT_EQ(seen[j], 1) << s.joints[j].name;
}

struct Expected {
  std::string pelvis, chest, head;
  std::string thigh[2], shin[2], foot[2], toe[2];
  std::string upper_arm[2], forearm[2], hand[2];
};

inline void ExpectLandmarks(const Skeleton& s, const BodyMap& m, const Expected& e) {
  using L = Landmark;
  EXPECT_EQ(At(s, m, L::kPelvis), e.pelvis);
  EXPECT_EQ(At(s, m, L::kChest), e.chest);
  EXPECT_EQ(At(s, m, L::kHead), e.head);
  const L legs[2][4] = {{L::kLeftThigh, L::kLeftShin, L::kLeftFoot, L::kLeftToe},
                        {L::kRightThigh, L::kRightShin, L::kRightFoot, L::kRightToe}};
  const L arms[2][3] = {{L::kLeftUpperArm, L::kLeftForearm, L::kLeftHand},
                        {L::kRightUpperArm, L::kRightForearm, L::kRightHand}};
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(At(s, m, legs[i][0]), e.thigh[i]);
    EXPECT_EQ(At(s, m, legs[i][1]), e.shin[i]);
    EXPECT_EQ(At(s, m, legs[i][2]), e.foot[i]);
    EXPECT_EQ(At(s, m, legs[i][3]), e.toe[i]);
    EXPECT_EQ(At(s, m, arms[i][0]), e.upper_arm[i]);
    EXPECT_EQ(At(s, m, arms[i][1]), e.forearm[i]);
    EXPECT_EQ(At(s, m, arms[i][2]), e.hand[i]);
  }
  ExpectPartition(s, m);
}

}  // namespace motiondb::body::testing
