// Mapping stays linear in the number of joints: a human with 10^4 extra
// joints, and a 10^4-joint snake, map (or are refused) without deep recursion
// or quadratic scans. No timing is asserted; the suite's run time shows it.
#include <gtest/gtest.h>

#include "body/expect.h"
#include "body/human_rigs.h"

namespace motiondb::body {
namespace {

using testing::BuildHuman;
using testing::HumanNames;
using testing::Sided;
using V = Eigen::Vector3d;

TEST(Scale, HumanWithTenThousandExtraJoints) {
  HumanNames n;
  n.pelvis = "Hips";
  n.spine = std::vector<std::string>{"Spine"};
  n.chest = "Chest";
  n.neck = std::vector<std::string>{"Neck"};
  n.head = "Head";
  Sided(n.thigh, "Left", "Right", "Thigh");
  Sided(n.shin, "Left", "Right", "Shin");
  Sided(n.foot, "Left", "Right", "Foot");
  Sided(n.upper_arm, "Left", "Right", "UpperArm");
  Sided(n.forearm, "Left", "Right", "ForeArm");
  Sided(n.hand, "Left", "Right", "Hand");
  auto b = BuildHuman(n);
  // 100 straps of 100 tiny bones hanging forward off the chest, and a
  // 10,000-bone cloth chain under the head.
  for (int s = 0; s < 100; ++s) {
    int parent = b.skeleton().find("Chest");
    for (int k = 0; k < 100; ++k)
      parent = b.Add(testing::Numbered("strap", s) + testing::Numbered("_", k), parent,
                     V(0.01 * s, 130 - 0.05 * k, 5 + 0.05 * k));
  }
  int parent = b.skeleton().find("Head");
  b.Add("cloth0", parent, V(0, 150, -5));
  for (int k = 1; k < 10000; ++k) parent = b.Add(testing::Numbered("bead", k), k == 1 ? b.skeleton().find("cloth0") : parent, V(0, 150 - 0.001 * k, -5));
  ASSERT_GT(b.skeleton().joints.size(), 20000u);
  BodyMap m;
  Status st = MapSkeleton(b.skeleton(), nullptr, &m);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(testing::At(b.skeleton(), m, Landmark::kLeftHand), "LeftHand");
  EXPECT_EQ(testing::At(b.skeleton(), m, Landmark::kHead), "Head");
}

TEST(Scale, LongSnakeIsRefused) {
  testing::RigBuilder b;
  b.Add("s0", "", V(0, 0, 0));
  for (int i = 1; i < 10000; ++i) b.Add(testing::Numbered("s", i), i - 1, V(0, 0, 1.0 * i));
  BodyMap m;
  EXPECT_TRUE(MapSkeleton(b.skeleton(), nullptr, &m).IsInvalidArgument());
}

}  // namespace
}  // namespace motiondb::body
