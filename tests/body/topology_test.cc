// The topology mapper, on conventions no table knows: MakeHuman, Xsens,
// Rokoko, Kinect, Blender rigify, a Character-Creator-style rig with fingers,
// face and twist joints, and rigs whose names carry no cue at all.
#include <gtest/gtest.h>

#include "body/expect.h"
#include "body/human_rigs.h"

namespace motiondb::body {
namespace {

using testing::BuildHuman;
using testing::Expected;
using testing::Facing;
using testing::HumanNames;
using testing::RigBuilder;
using testing::Sided;
using V = Eigen::Vector3d;

BodyMap MapByTopologyOk(const Skeleton& s) {
  BodyMap m;
  Status st = MapSkeleton(s, nullptr, &m);
  EXPECT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(m.method, "topology");
  return m;
}

// Expected landmarks for a rig built by BuildHuman: the names it was given.
Expected FromNames(const HumanNames& n) {
  Expected e;
  e.pelvis = n.pelvis;
  e.chest = n.chest;
  e.head = n.head;
  for (int s = 0; s < 2; ++s) {
    e.thigh[s] = n.thigh[s], e.shin[s] = n.shin[s], e.foot[s] = n.foot[s], e.toe[s] = n.toe[s];
    e.upper_arm[s] = n.upper_arm[s], e.forearm[s] = n.forearm[s], e.hand[s] = n.hand[s];
  }
  return e;
}

TEST(Topology, Xsens) {
  HumanNames n;
  n.pelvis = "Pelvis";
  n.spine = std::vector<std::string>{"L5", "L3", "T12"};
  n.chest = "T8";
  n.neck = std::vector<std::string>{"Neck"};
  n.head = "Head";
  Sided(n.thigh, "Left", "Right", "UpperLeg");
  Sided(n.shin, "Left", "Right", "LowerLeg");
  Sided(n.foot, "Left", "Right", "Foot");
  Sided(n.toe, "Left", "Right", "Toe");
  Sided(n.clavicle, "Left", "Right", "Shoulder");
  Sided(n.upper_arm, "Left", "Right", "UpperArm");
  Sided(n.forearm, "Left", "Right", "ForeArm");
  Sided(n.hand, "Left", "Right", "Hand");
  auto b = BuildHuman(n);
  BodyMap m = MapByTopologyOk(b.skeleton());
  testing::ExpectLandmarks(b.skeleton(), m, FromNames(n));
  EXPECT_EQ(testing::At(b.skeleton(), m, Landmark::kLeftClavicle), "LeftShoulder");
  EXPECT_NE(m.landmark(Landmark::kSpine), -1);
}

TEST(Topology, Rokoko) {
  HumanNames n;
  n.pelvis = "Hips";
  n.spine = std::vector<std::string>{"Spine1", "Spine2", "Spine3"};
  n.chest = "Spine4";
  n.neck = std::vector<std::string>{"Neck"};
  n.head = "Head";
  Sided(n.thigh, "Left", "Right", "Thigh");
  Sided(n.shin, "Left", "Right", "Shin");
  Sided(n.foot, "Left", "Right", "Foot");
  Sided(n.toe, "Left", "Right", "Toe");
  Sided(n.clavicle, "Left", "Right", "Shoulder");
  Sided(n.upper_arm, "Left", "Right", "Arm");
  Sided(n.forearm, "Left", "Right", "ForeArm");
  Sided(n.hand, "Left", "Right", "Hand");
  auto b = BuildHuman(n);
  testing::ExpectLandmarks(b.skeleton(), MapByTopologyOk(b.skeleton()), FromNames(n));
}

TEST(Topology, KinectWristIsTheHandLandmark) {
  HumanNames n;
  n.pelvis = "SpineBase";
  n.spine = std::vector<std::string>{"SpineMid"};
  n.chest = "SpineShoulder";
  n.neck = std::vector<std::string>{"Neck"};
  n.head = "Head";
  Sided(n.thigh, "Left", "Right", "Hip", true);
  Sided(n.shin, "Left", "Right", "Knee", true);
  Sided(n.foot, "Left", "Right", "Ankle", true);
  Sided(n.toe, "Left", "Right", "Foot", true);
  Sided(n.upper_arm, "Left", "Right", "Shoulder", true);
  Sided(n.forearm, "Left", "Right", "Elbow", true);
  Sided(n.hand, "Left", "Right", "Wrist", true);
  auto b = BuildHuman(n);
  for (std::string side : {"Left", "Right"}) {
    V w = b.Pos("Wrist" + side);
    V out(w.x() > 0 ? 1 : -1, 0, 0);
    b.Add("Hand" + side, "Wrist" + side, w + 8 * out);
    b.Add("HandTip" + side, "Hand" + side, w + 16 * out);
    b.Add("Thumb" + side, "Hand" + side, w + V(0, 0, 6));
  }
  BodyMap m = MapByTopologyOk(b.skeleton());
  testing::ExpectLandmarks(b.skeleton(), m, FromNames(n));
  EXPECT_EQ(testing::LeafOf(b.skeleton(), m, "HandLeft"), Node::kLeftHand);
}

TEST(Topology, BlenderRigify) {
  HumanNames n;
  n.pelvis = "spine";
  n.spine = std::vector<std::string>{"spine.001", "spine.002"};
  n.chest = "spine.003";
  n.neck = std::vector<std::string>{"spine.004", "spine.005"};
  n.head = "spine.006";
  Sided(n.thigh, ".L", ".R", "thigh", true);
  Sided(n.shin, ".L", ".R", "shin", true);
  Sided(n.foot, ".L", ".R", "foot", true);
  Sided(n.toe, ".L", ".R", "toe", true);
  Sided(n.clavicle, ".L", ".R", "shoulder", true);
  Sided(n.upper_arm, ".L", ".R", "upper_arm", true);
  Sided(n.forearm, ".L", ".R", "forearm", true);
  Sided(n.hand, ".L", ".R", "hand", true);
  auto b = BuildHuman(n);
  for (std::string side : {".L", ".R"}) {
    double x = side == ".L" ? 1 : -1;
    b.Add("pelvis" + side, "spine", b.Pos("spine") + V(12 * x, 5, 8));       // a short leaf bone
    b.Add("breast" + side, "spine.003", b.Pos("spine.003") + V(9 * x, -5, 10));
  }
  BodyMap m = MapByTopologyOk(b.skeleton());
  testing::ExpectLandmarks(b.skeleton(), m, FromNames(n));
  EXPECT_EQ(testing::LeafOf(b.skeleton(), m, "pelvis.L"), Node::kTorso);
}

TEST(Topology, MakeHumanWithSplitBones) {
  RigBuilder b;
  b.Add("root", "", V(0, 95, 0));
  std::string up = "root";
  for (int i = 5; i >= 1; --i) {
    std::string name = testing::Numbered("spine0", i);
    b.Add(name, up, V(0, 95 + 8.0 * (6 - i), 0));
    up = name;
  }
  b.Add("neck01", "spine01", V(0, 141, 0));
  b.Add("neck02", "neck01", V(0, 145, 1));
  b.Add("neck03", "neck02", V(0, 149, 1));
  b.Add("head", "neck03", V(0, 152, 1));
  b.EndSite("head", V(0, 172, 1));
  for (std::string s : {"L", "R"}) {
    double x = s == "L" ? 1 : -1;
    auto n = [&](const std::string& stem) { return stem + "." + s; };
    b.Add(n("pelvis"), "root", V(0, 95, 0));
    b.Add(n("upperleg01"), n("pelvis"), V(9 * x, 90, 0));
    b.Add(n("upperleg02"), n("upperleg01"), V(9 * x, 69, 0));
    b.Add(n("lowerleg01"), n("upperleg02"), V(9 * x, 47, 1));
    b.Add(n("lowerleg02"), n("lowerleg01"), V(9 * x, 27, 0));
    b.Add(n("foot"), n("lowerleg02"), V(9 * x, 6, 0));
    b.Add(n("toe1-1"), n("foot"), V(9 * x, 1, 12));
    b.Add(n("clavicle"), "spine01", V(3 * x, 138, 2));
    b.Add(n("shoulder01"), n("clavicle"), V(15 * x, 140, 0));
    b.Add(n("upperarm01"), n("shoulder01"), V(18 * x, 140, 0));
    b.Add(n("upperarm02"), n("upperarm01"), V(32 * x, 140, 0));
    b.Add(n("lowerarm01"), n("upperarm02"), V(47 * x, 140, 0));
    b.Add(n("lowerarm02"), n("lowerarm01"), V(60 * x, 140, 0));
    b.Add(n("wrist"), n("lowerarm02"), V(72 * x, 140, 0));
    b.Add(n("finger3-1"), n("wrist"), V(80 * x, 140, 0));
  }
  Expected e;
  e.pelvis = "root";
  e.chest = "spine01";
  e.head = "head";
  for (int i = 0; i < 2; ++i) {
    std::string s = i == 0 ? ".L" : ".R";
    e.thigh[i] = "upperleg01" + s, e.shin[i] = "lowerleg01" + s, e.foot[i] = "foot" + s;
    e.toe[i] = "toe1-1" + s, e.upper_arm[i] = "upperarm01" + s, e.forearm[i] = "lowerarm01" + s;
    e.hand[i] = "wrist" + s;
  }
  BodyMap m = MapByTopologyOk(b.skeleton());
  testing::ExpectLandmarks(b.skeleton(), m, e);
  EXPECT_EQ(testing::LeafOf(b.skeleton(), m, "upperleg02.L"), Node::kLeftLeg);
  EXPECT_EQ(testing::LeafOf(b.skeleton(), m, "lowerleg02.L"), Node::kLeftFoot);
  EXPECT_EQ(testing::At(b.skeleton(), m, Landmark::kLeftClavicle), "clavicle.L");
}

// A Character-Creator-style rig of 170 joints: a hip with the legs on their
// own pelvis joint beside the spine, twist helpers, 15 finger and 10 toe
// joints per side, a face of 80 joints and a prop.
Skeleton BigRig() {
  RigBuilder b;
  auto cc = [](const std::string& s) { return "CC_Base_" + s; };
  b.Add(cc("BoneRoot"), "", V(0, 0, 0));
  b.Add(cc("Hip"), cc("BoneRoot"), V(0, 96, 0));
  b.Add(cc("Pelvis"), cc("Hip"), V(0, 95, 0));
  b.Add(cc("Waist"), cc("Hip"), V(0, 103, -1));
  b.Add(cc("Spine01"), cc("Waist"), V(0, 115, -1));
  b.Add(cc("Spine02"), cc("Spine01"), V(0, 132, 0));
  b.Add(cc("NeckTwist01"), cc("Spine02"), V(0, 142, 0));
  b.Add(cc("NeckTwist02"), cc("NeckTwist01"), V(0, 147, 1));
  b.Add(cc("Head"), cc("NeckTwist02"), V(0, 152, 1));
  b.Add(cc("FacialBone"), cc("Head"), V(0, 158, 6));
  b.Add(cc("JawRoot"), cc("FacialBone"), V(0, 155, 4));
  for (int i = 0; i < 78; ++i)
    b.Add(cc(testing::Numbered("Face", i)), cc("FacialBone"), V(0.1 * i - 2, 158, 9));
  b.Add(cc("Prop_Hat"), cc("Head"), V(0, 175, 0));
  for (std::string s : {"L", "R"}) {
    double x = s == "L" ? 1 : -1;
    auto n = [&](const std::string& stem) { return cc(s + "_" + stem); };
    b.Add(n("Thigh"), cc("Pelvis"), V(9 * x, 90, 0));
    b.Add(n("ThighTwist01"), n("Thigh"), V(9 * x, 75, 0));
    b.Add(n("Calf"), n("Thigh"), V(9 * x, 47, 1));
    b.Add(n("CalfTwist01"), n("Calf"), V(9 * x, 30, 1));
    b.Add(n("Foot"), n("Calf"), V(9 * x, 6, 0));
    b.Add(n("ToeBase"), n("Foot"), V(9 * x, 1, 12));
    for (int t = 0; t < 5; ++t) {
      b.Add(n(testing::Numbered("Toe", t) + "1"), n("ToeBase"), V((6 + t) * x, 1, 14));
      b.Add(n(testing::Numbered("Toe", t) + "2"), n(testing::Numbered("Toe", t) + "1"), V((6 + t) * x, 1, 16));
    }
    b.Add(n("Clavicle"), cc("Spine02"), V(3 * x, 138, 2));
    b.Add(n("Upperarm"), n("Clavicle"), V(18 * x, 140, 0));
    b.Add(n("UpperarmTwist01"), n("Upperarm"), V(28 * x, 140, 0));
    b.Add(n("UpperarmTwist02"), n("Upperarm"), V(38 * x, 140, 0));
    b.Add(n("Forearm"), n("Upperarm"), V(47 * x, 140, -1));
    b.Add(n("ForearmTwist01"), n("Forearm"), V(55 * x, 140, 0));
    b.Add(n("ForearmTwist02"), n("Forearm"), V(63 * x, 140, 0));
    b.Add(n("Hand"), n("Forearm"), V(72 * x, 140, 0));
    const char* fingers[] = {"Thumb", "Index", "Mid", "Ring", "Pinky"};
    for (int f = 0; f < 5; ++f)
      for (int k = 1; k <= 3; ++k) {
        std::string name = n(std::string(fingers[f]) + std::to_string(k));
        std::string parent = k == 1 ? n("Hand") : n(std::string(fingers[f]) + std::to_string(k - 1));
        b.Add(name, parent, V((72 + 4 * k) * x, 140, 3.0 - f));
      }
    b.Add(n("Breast"), cc("Spine02"), V(9 * x, 128, 10));
  }
  return b.Take();
}

TEST(Topology, BigRigWithFingersFaceAndTwists) {
  Skeleton s = BigRig();
  ASSERT_EQ(s.joints.size(), 170u);
  BodyMap m = MapByTopologyOk(s);
  Expected e;
  e.pelvis = "CC_Base_Pelvis";
  e.chest = "CC_Base_Spine02";
  e.head = "CC_Base_Head";
  for (int i = 0; i < 2; ++i) {
    std::string p = i == 0 ? "CC_Base_L_" : "CC_Base_R_";
    e.thigh[i] = p + "Thigh", e.shin[i] = p + "Calf", e.foot[i] = p + "Foot", e.toe[i] = p + "ToeBase";
    e.upper_arm[i] = p + "Upperarm", e.forearm[i] = p + "Forearm", e.hand[i] = p + "Hand";
  }
  testing::ExpectLandmarks(s, m, e);
  EXPECT_EQ(testing::LeafOf(s, m, "CC_Base_L_UpperarmTwist01"), std::nullopt);
  EXPECT_EQ(testing::LeafOf(s, m, "CC_Base_L_Index2"), std::nullopt);
  EXPECT_EQ(testing::LeafOf(s, m, "CC_Base_JawRoot"), std::nullopt);
  EXPECT_EQ(testing::LeafOf(s, m, "CC_Base_Prop_Hat"), std::nullopt);
  EXPECT_EQ(testing::LeafOf(s, m, "CC_Base_Waist"), Node::kTorso);
  EXPECT_EQ(testing::LeafOf(s, m, "CC_Base_L_Toe12"), Node::kLeftFoot);
}

// Names without any cue ("n7"): structure and rest geometry alone, in every
// orientation a BVH may come in, and with unnamed fingers on the hands.
class Anonymous : public ::testing::TestWithParam<Facing> {};

TEST_P(Anonymous, GeometryFindsLimbsAndSides) {
  int k = 0;
  auto next = [&] { return testing::Numbered("n", k++); };
  HumanNames n;
  n.pelvis = next();
  n.spine = std::vector<std::string>{next()};
  n.chest = next();
  n.neck = std::vector<std::string>{next()};
  n.head = next();
  for (int s = 0; s < 2; ++s) {
    n.thigh[s] = next(), n.shin[s] = next(), n.foot[s] = next(), n.toe[s] = next();
    n.clavicle[s] = next(), n.upper_arm[s] = next(), n.forearm[s] = next(), n.hand[s] = next();
  }
  auto b = BuildHuman(n, GetParam());
  for (int s = 0; s < 2; ++s)
    for (int f = 0; f < 5; ++f) {
      std::string a = next(), c = next();
      double x = s == 0 ? 1 : -1;
      b.Add(a, n.hand[s], testing::Orient(V(78 * x, 140, 3.0 - f), GetParam()));
      b.Add(c, a, testing::Orient(V(84 * x, 140, 3.0 - f), GetParam()));
    }
  BodyMap m = MapByTopologyOk(b.skeleton());
  testing::ExpectLandmarks(b.skeleton(), m, FromNames(n));
}

INSTANTIATE_TEST_SUITE_P(Facings, Anonymous,
                         ::testing::Values(Facing::kPlusZ, Facing::kMinusZ, Facing::kZUp));

TEST(Topology, NamesOverruleGeometryForSides) {
  // A rig facing -Z whose names say which side is which.
  HumanNames n;
  n.pelvis = "Pelvis";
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
  auto b = BuildHuman(n, Facing::kMinusZ);
  testing::ExpectLandmarks(b.skeleton(), MapByTopologyOk(b.skeleton()), FromNames(n));
}

}  // namespace
}  // namespace motiondb::body
