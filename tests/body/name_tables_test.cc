// The built-in name tables, on skeletons built in code with each convention's
// joint names.
#include <gtest/gtest.h>

#include "body/expect.h"
#include "body/human_rigs.h"

namespace motiondb::body {
namespace {

using testing::BuildHuman;
using testing::Expected;
using testing::HumanNames;
using testing::Sided;

// Fills the per-side names of `n` and `e` from one stem per landmark.
void Limbs(HumanNames* n, Expected* e, const std::string& l, const std::string& r, bool suffix,
           const std::string& thigh, const std::string& shin, const std::string& foot,
           const std::string& toe, const std::string& upper, const std::string& fore,
           const std::string& hand) {
  Sided(n->thigh, l, r, thigh, suffix);
  Sided(n->shin, l, r, shin, suffix);
  Sided(n->foot, l, r, foot, suffix);
  Sided(n->toe, l, r, toe, suffix);
  Sided(n->upper_arm, l, r, upper, suffix);
  Sided(n->forearm, l, r, fore, suffix);
  Sided(n->hand, l, r, hand, suffix);
  for (int s = 0; s < 2; ++s) {
    e->thigh[s] = n->thigh[s], e->shin[s] = n->shin[s], e->foot[s] = n->foot[s], e->toe[s] = n->toe[s];
    e->upper_arm[s] = n->upper_arm[s], e->forearm[s] = n->forearm[s], e->hand[s] = n->hand[s];
  }
  e->pelvis = n->pelvis, e->chest = n->chest, e->head = n->head;
}

BodyMap MapOk(const Skeleton& s, const std::string& method) {
  BodyMap m;
  Status st = MapSkeleton(s, nullptr, &m);
  EXPECT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(m.method, method);
  return m;
}

TEST(NameTables, CmuMotionBuilder) {
  HumanNames n;
  n.pelvis = "Hips";
  n.spine = std::vector<std::string>{"LowerBack", "Spine"};
  n.chest = "Spine1";
  n.neck = std::vector<std::string>{"Neck", "Neck1"};
  n.head = "Head";
  Expected e;
  Limbs(&n, &e, "Left", "Right", false, "UpLeg", "Leg", "Foot", "ToeBase", "Arm", "ForeArm", "Hand");
  n.hip_helper[0] = "LHipJoint", n.hip_helper[1] = "RHipJoint";
  Sided(n.clavicle, "Left", "Right", "Shoulder");
  auto b = BuildHuman(n);
  b.Add("LeftFingerBase", "LeftHand", b.Pos("LeftHand") + Eigen::Vector3d(0.5, 0, 0));
  b.Add("LThumb", "LeftHand", b.Pos("LeftHand") + Eigen::Vector3d(0.5, 0, 1));
  BodyMap m = MapOk(b.skeleton(), "cmu");
  testing::ExpectLandmarks(b.skeleton(), m, e);
  const Skeleton& s = b.skeleton();
  EXPECT_EQ(testing::LeafOf(s, m, "LHipJoint"), Node::kLeftLeg);
  EXPECT_EQ(testing::LeafOf(s, m, "LeftShoulder"), Node::kLeftArm);
  EXPECT_EQ(testing::LeafOf(s, m, "LeftForeArm"), Node::kLeftHand);
  EXPECT_EQ(testing::LeafOf(s, m, "LeftLeg"), Node::kLeftFoot);
  EXPECT_EQ(testing::LeafOf(s, m, "Neck"), Node::kHead);
  EXPECT_EQ(testing::LeafOf(s, m, "Spine1"), Node::kTorso);
  EXPECT_EQ(testing::LeafOf(s, m, "LThumb"), std::nullopt);
  EXPECT_EQ(testing::At(s, m, Landmark::kLeftClavicle), "LeftShoulder");
  EXPECT_EQ(testing::At(s, m, Landmark::kNeck), "Neck");
}

TEST(NameTables, CmuMaxVariant) {
  HumanNames n;
  n.pelvis = "Hips";
  n.spine = std::vector<std::string>{"lowerback", "Chest"};
  n.chest = "Chest2";
  n.neck = std::vector<std::string>{"lowerneck", "Neck"};
  n.head = "Head";
  Expected e;
  Limbs(&n, &e, "Left", "Right", false, "Hip", "Knee", "Ankle", "Toe", "Shoulder", "Elbow", "Wrist");
  n.hip_helper[0] = "LHipJoint", n.hip_helper[1] = "RHipJoint";
  Sided(n.clavicle, "Left", "Right", "Collar");
  auto b = BuildHuman(n);
  testing::ExpectLandmarks(b.skeleton(), MapOk(b.skeleton(), "cmu-max"), e);
}

TEST(NameTables, CmuAsfNames) {
  HumanNames n;
  n.pelvis = "hip";
  n.spine = std::vector<std::string>{"lowerback", "upperback"};
  n.chest = "thorax";
  n.neck = std::vector<std::string>{"lowerneck", "upperneck"};
  n.head = "head";
  Expected e;
  Limbs(&n, &e, "l", "r", false, "femur", "tibia", "foot", "toes", "humerus", "radius", "wrist");
  n.hip_helper[0] = "lhipjoint", n.hip_helper[1] = "rhipjoint";
  Sided(n.clavicle, "l", "r", "clavicle");
  auto b = BuildHuman(n);
  b.Add("lhand", "lwrist", b.Pos("lwrist"));
  b.Add("lfingers", "lhand", b.Pos("lwrist") + Eigen::Vector3d(5, 0, 0));
  BodyMap m = MapOk(b.skeleton(), "cmu-asf");
  testing::ExpectLandmarks(b.skeleton(), m, e);
  EXPECT_EQ(testing::LeafOf(b.skeleton(), m, "lhand"), Node::kLeftHand);
}

TEST(NameTables, Daz) {
  HumanNames n;
  n.pelvis = "hip";
  n.spine = std::vector<std::string>{"abdomen"};
  n.chest = "chest";
  n.neck = std::vector<std::string>{"neck"};
  n.head = "head";
  Expected e;
  Limbs(&n, &e, "l", "r", false, "Thigh", "Shin", "Foot", "Toe", "Shldr", "ForeArm", "Hand");
  Sided(n.clavicle, "l", "r", "Collar");
  auto b = BuildHuman(n);
  testing::ExpectLandmarks(b.skeleton(), MapOk(b.skeleton(), "daz"), e);
}

TEST(NameTables, BandaiWithRootAboveHips) {
  HumanNames n;
  n.above_pelvis = std::vector<std::string>{"joint_Root"};
  n.pelvis = "Hips";
  n.spine = std::vector<std::string>{"Spine"};
  n.chest = "Chest";
  n.neck = std::vector<std::string>{"Neck"};
  n.head = "Head";
  Expected e;
  Limbs(&n, &e, "_L", "_R", true, "UpperLeg", "LowerLeg", "Foot", "Toes", "UpperArm", "LowerArm", "Hand");
  Sided(n.clavicle, "_L", "_R", "Shoulder", true);
  auto b = BuildHuman(n);
  BodyMap m = MapOk(b.skeleton(), "bandai");
  testing::ExpectLandmarks(b.skeleton(), m, e);
  EXPECT_EQ(testing::LeafOf(b.skeleton(), m, "joint_Root"), Node::kTorso);
}

TEST(NameTables, MixamoWithAnyPrefix) {
  for (std::string prefix : {"mixamorig:", "mixamorig1:", "Character|mixamorig12:"}) {
    HumanNames n;
  n.pelvis = prefix + "Hips";
  n.spine = std::vector<std::string>{prefix + "Spine", prefix + "Spine1"};
  n.chest = prefix + "Spine2";
  n.neck = std::vector<std::string>{prefix + "Neck"};
  n.head = prefix + "Head";
    Expected e;
    Limbs(&n, &e, prefix + "Left", prefix + "Right", false, "UpLeg", "Leg", "Foot", "ToeBase", "Arm",
          "ForeArm", "Hand");
    Sided(n.clavicle, prefix + "Left", prefix + "Right", "Shoulder");
    auto b = BuildHuman(n);
    b.Add(prefix + "HeadTop_End", prefix + "Head", b.Pos(prefix + "Head") + Eigen::Vector3d(0, 20, 0));
    b.Add(prefix + "LeftHandIndex1", prefix + "LeftHand", b.Pos(prefix + "LeftHand") + Eigen::Vector3d(8, 0, 0));
    BodyMap m = MapOk(b.skeleton(), "mixamo");
    testing::ExpectLandmarks(b.skeleton(), m, e);
  }
}

TEST(NameTables, Lafan) {
  HumanNames n;
  n.pelvis = "Hips";
  n.spine = std::vector<std::string>{"Spine", "Spine1"};
  n.chest = "Spine2";
  n.neck = std::vector<std::string>{"Neck"};
  n.head = "Head";
  Expected e;
  Limbs(&n, &e, "Left", "Right", false, "UpLeg", "Leg", "Foot", "Toe", "Arm", "ForeArm", "Hand");
  Sided(n.clavicle, "Left", "Right", "Shoulder");
  auto b = BuildHuman(n);
  testing::ExpectLandmarks(b.skeleton(), MapOk(b.skeleton(), "lafan"), e);
}

TEST(NameTables, TablesDoNotNeedRestGeometry) {
  // Bandai's zero pose is not a T-pose (every bone lies along its local X);
  // names alone must place the landmarks.
  HumanNames n;
  n.pelvis = "Hips";
  n.spine = std::vector<std::string>{"Spine"};
  n.chest = "Chest";
  n.neck = std::vector<std::string>{"Neck"};
  n.head = "Head";
  Expected e;
  Limbs(&n, &e, "_L", "_R", true, "UpperLeg", "LowerLeg", "Foot", "Toes", "UpperArm", "LowerArm", "Hand");
  Skeleton s = BuildHuman(n).Take();
  for (Joint& j : s.joints) {
    double len = std::hypot(j.offset[0], j.offset[1], j.offset[2]);
    j.offset = {len, 0, 0};
  }
  BodyMap m;
  ASSERT_TRUE(MapSkeleton(s, nullptr, &m).ok());
  testing::ExpectLandmarks(s, m, e);
}

}  // namespace
}  // namespace motiondb::body
