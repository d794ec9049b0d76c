// Rigs that are not a human body are refused with InvalidArgument naming what
// could not be mapped.
#include <gtest/gtest.h>

#include "body/expect.h"
#include "body/human_rigs.h"

namespace motiondb::body {
namespace {

using testing::RigBuilder;
using V = Eigen::Vector3d;

void ExpectRefused(const Skeleton& s, const std::string& mentions) {
  BodyMap m;
  Status st = MapSkeleton(s, nullptr, &m);
  ASSERT_TRUE(st.IsInvalidArgument()) << st.ToString();
  EXPECT_NE(st.message().find(mentions), std::string::npos) << st.message();
}

TEST(Refuse, QuadrupedWithTail) {
  // Spine horizontal along +Z, four legs hanging down, a tail behind.
  RigBuilder b;
  b.Add("Hips", "", V(0, 60, 0));
  b.Add("Back", "Hips", V(0, 62, 30));
  b.Add("Withers", "Back", V(0, 64, 60));
  b.Add("NeckA", "Withers", V(0, 75, 75));
  b.Add("Skull", "NeckA", V(0, 85, 90));
  b.Add("TailA", "Hips", V(0, 58, -15));
  b.Add("TailB", "TailA", V(0, 50, -35));
  for (std::string s : {"Left", "Right"}) {
    double x = s == "Left" ? 1 : -1;
    b.Add(s + "HindUp", "Hips", V(10 * x, 55, 0));
    b.Add(s + "HindMid", s + "HindUp", V(10 * x, 30, -5));
    b.Add(s + "HindLow", s + "HindMid", V(10 * x, 5, 0));
    b.Add(s + "FrontUp", "Withers", V(10 * x, 58, 60));
    b.Add(s + "FrontMid", s + "FrontUp", V(10 * x, 30, 62));
    b.Add(s + "FrontLow", s + "FrontMid", V(10 * x, 5, 62));
  }
  ExpectRefused(b.skeleton(), "left_leg");
  ExpectRefused(b.skeleton(), "not a biped");
}

TEST(Refuse, LoneHand) {
  RigBuilder b;
  b.Add("Wrist", "", V(0, 0, 0));
  for (int f = 0; f < 5; ++f) {
    std::string p = "Wrist";
    for (int k = 1; k <= 3; ++k) {
      std::string name = testing::Numbered("Digit", f) + testing::Numbered("_", k);
      b.Add(name, p, V(f * 2.0 - 4, 3.0 * k + 4, 0));
      p = name;
    }
  }
  ExpectRefused(b.skeleton(), "unmapped leaves head, torso");
}

TEST(Refuse, NamedLoneHand) {
  RigBuilder b;
  b.Add("RightHand", "", V(0, 0, 0));
  for (std::string f : {"Thumb", "Index", "Middle", "Ring", "Pinky"}) b.Add("RightHand" + f + "1", "RightHand", V(1, 5, 0));
  ExpectRefused(b.skeleton(), "right_hand");
}

TEST(Refuse, SingleJoint) {
  RigBuilder b;
  b.Add("Object", "", V(0, 0, 0));
  ExpectRefused(b.skeleton(), "pelvis");
}

TEST(Refuse, Snake) {
  RigBuilder b;
  b.Add("s0", "", V(0, 0, 0));
  for (int i = 1; i < 60; ++i) b.Add(testing::Numbered("s", i), i - 1, V(0, 0, 5.0 * i));
  ExpectRefused(b.skeleton(), "a chain, not a body");
}

TEST(Refuse, EmptyAndBrokenSkeletons) {
  BodyMap m;
  EXPECT_TRUE(MapSkeleton(Skeleton(), nullptr, &m).IsInvalidArgument());
  RigBuilder b;
  b.Add("a", "", V(0, 0, 0));
  b.Add("b", "a", V(0, 1, 0));
  Skeleton s = b.Take();
  s.joints[1].parent = 5;
  Status st = MapSkeleton(s, nullptr, &m);
  EXPECT_TRUE(st.IsInvalidArgument());
  EXPECT_NE(st.message().find("'b'"), std::string::npos);
}

TEST(Refuse, TableNamesOnAHalfBody) {
  // Only the upper body of a Mixamo rig: no legs, so no table and no topology.
  RigBuilder b;
  b.Add("Hips", "", V(0, 95, 0));
  b.Add("Spine", "Hips", V(0, 115, 0));
  b.Add("Neck", "Spine", V(0, 140, 0));
  b.Add("Head", "Neck", V(0, 150, 0));
  for (std::string s : {"Left", "Right"}) {
    double x = s == "Left" ? 1 : -1;
    b.Add(s + "Arm", "Spine", V(18 * x, 140, 0));
    b.Add(s + "ForeArm", s + "Arm", V(47 * x, 140, 0));
    b.Add(s + "Hand", s + "ForeArm", V(72 * x, 140, 0));
  }
  ExpectRefused(b.skeleton(), "left_thigh");
}

}  // namespace
}  // namespace motiondb::body
