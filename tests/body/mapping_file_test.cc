// ReadMappingFile and the overrides it feeds into MapSkeleton.
#include <gtest/gtest.h>

#include "body/expect.h"
#include "body/human_rigs.h"

namespace motiondb::body {
namespace {

using testing::BuildHuman;
using testing::HumanNames;
using V = Eigen::Vector3d;

TEST(MappingFile, ParsesLandmarksLeavesIgnoresAndComments) {
  MappingOverride o;
  Status st = ReadMappingFile(
      "\xEF\xBB\xBF# Biped rig\r\n"
      "Bip01 L Thigh = left_thigh   # trailing comment\n"
      "\n"
      "  Bip01 Ponytail1 = head\n"
      "Bip01 Head = leaf:head\n"
      "Bip01 Neck=neck\n"
      "ignore Bip01 Prop1\n",
      "biped.map", &o);
  ASSERT_TRUE(st.ok()) << st.ToString();
  ASSERT_EQ(o.landmarks.size(), 3u);
  EXPECT_EQ(o.landmarks[2].first, "Bip01 Neck");
  EXPECT_EQ(o.landmarks[2].second, Landmark::kNeck);
  EXPECT_EQ(o.landmarks[0].first, "Bip01 L Thigh");
  EXPECT_EQ(o.landmarks[0].second, Landmark::kLeftThigh);
  EXPECT_EQ(o.landmarks[1].first, "Bip01 Ponytail1");
  EXPECT_EQ(o.landmarks[1].second, Landmark::kHead);
  ASSERT_EQ(o.leaves.size(), 1u);
  EXPECT_EQ(o.leaves[0].first, "Bip01 Head");
  EXPECT_EQ(o.leaves[0].second, Node::kHead);
  ASSERT_EQ(o.ignored.size(), 1u);
  EXPECT_EQ(o.ignored[0], "Bip01 Prop1");
}

void ExpectError(std::string_view text, const std::string& message) {
  MappingOverride o;
  Status st = ReadMappingFile(text, "rig.map", &o);
  ASSERT_TRUE(st.IsInvalidArgument()) << text;
  EXPECT_EQ(st.message(), message);
}

TEST(MappingFile, ErrorsNameFileAndLine) {
  ExpectError("a = pelvis\nb pelvis\n", "rig.map:2: expected 'joint = landmark_or_leaf' or 'ignore joint', got 'b pelvis'");
  ExpectError("\n\nknee = kneecap\n", "rig.map:3: unknown landmark or leaf 'kneecap'");
  ExpectError("spine = upper_body\n", "rig.map:1: 'upper_body' is not a leaf of the body tree");
  ExpectError(" = pelvis\n", "rig.map:1: missing joint name before '='");
  ExpectError("hips =\n", "rig.map:1: missing landmark or leaf after '='");
  ExpectError("a = pelvis\nb = pelvis\n", "rig.map:2: landmark 'pelvis' is already mapped at line 1");
  ExpectError("a = pelvis\nignore a\n", "rig.map:2: joint 'a' is already mapped at line 1");
  ExpectError("ignore\n", "rig.map:1: expected 'joint = landmark_or_leaf' or 'ignore joint', got 'ignore'");
}

// A 3ds Max Biped rig: names no table knows and a structure (clavicles on the
// neck, thighs on the spine) the file pins down.
HumanNames Biped() {
  HumanNames n;
  n.above_pelvis = std::vector<std::string>{"Bip01"};
  n.pelvis = "Bip01 Pelvis";
  n.spine = std::vector<std::string>{"Bip01 Spine", "Bip01 Spine1"};
  n.chest = "Bip01 Neck";
  n.neck = std::vector<std::string>{};
  n.head = "Bip01 Head";
  for (int s = 0; s < 2; ++s) {
    std::string p = s == 0 ? "Bip01 L " : "Bip01 R ";
    n.thigh[s] = p + "Thigh", n.shin[s] = p + "Calf", n.foot[s] = p + "Foot", n.toe[s] = p + "Toe0";
    n.clavicle[s] = p + "Clavicle", n.upper_arm[s] = p + "UpperArm", n.forearm[s] = p + "Forearm";
    n.hand[s] = p + "Hand";
  }
  return n;
}

TEST(MappingFile, OverridesLandmarksAndIgnoresJoints) {
  auto b = BuildHuman(Biped());
  b.Add("Bip01 L Prop1", "Bip01 L Hand", b.Pos("Bip01 L Hand") + V(10, 0, 0));
  b.Add("Bip01 Gadget", "Bip01 Head", b.Pos("Bip01 Head") + V(0, 10, 10));
  MappingOverride o;
  ASSERT_TRUE(ReadMappingFile("Bip01 L Calf = left_shin\n"       // also what topology finds
                              "Bip01 R Forearm = right_forearm\n"
                              "Bip01 Spine1 = spine\n"
                              "Bip01 Spine = leaf:left_leg\n"     // a deliberate oddity
                              "ignore Bip01 Gadget\n"
                              "Not In This Rig = pelvis\n",
                              "biped.map", &o)
                  .ok());
  BodyMap m;
  Status st = MapSkeleton(b.skeleton(), &o, &m);
  ASSERT_TRUE(st.ok()) << st.ToString();
  const Skeleton& s = b.skeleton();
  EXPECT_EQ(m.method, "mapping file + topology");
  EXPECT_EQ(testing::At(s, m, Landmark::kSpine), "Bip01 Spine1");
  EXPECT_EQ(testing::At(s, m, Landmark::kLeftShin), "Bip01 L Calf");
  EXPECT_EQ(testing::At(s, m, Landmark::kChest), "Bip01 Neck");
  EXPECT_EQ(testing::LeafOf(s, m, "Bip01 Spine"), Node::kLeftLeg);
  EXPECT_EQ(testing::LeafOf(s, m, "Bip01 Gadget"), std::nullopt);
  EXPECT_EQ(testing::LeafOf(s, m, "Bip01 L Prop1"), std::nullopt);  // "prop" by name
  testing::ExpectPartition(s, m);
}

TEST(MappingFile, CompletesARigTheAutomaticMappersRefuse) {
  // A rig whose legs stick out sideways (a "star" pose) and whose names do not
  // say where the knees and ankles are: topology refuses it, a file naming
  // every required landmark maps it.
  HumanNames n = Biped();
  n.shin[0] = "Bip01 L Link1", n.shin[1] = "Bip01 R Link1";
  n.foot[0] = "Bip01 L Link2", n.foot[1] = "Bip01 R Link2";
  auto b = BuildHuman(n);
  Skeleton s = b.Take();
  for (int side = 0; side < 2; ++side) {
    double x = side == 0 ? 1 : -1;
    s.joints[static_cast<size_t>(s.find(n.shin[side]))].offset = {43 * x, 0, 0};
    s.joints[static_cast<size_t>(s.find(n.foot[side]))].offset = {42 * x, 0, 0};
  }
  BodyMap m;
  ASSERT_FALSE(MapSkeleton(s, nullptr, &m).ok());
  std::string text;
  auto line = [&](const std::string& joint, const std::string& landmark) { text += joint + " = " + landmark + "\n"; };
  line(n.pelvis, "pelvis"), line(n.chest, "chest"), line(n.head, "head");
  for (int side = 0; side < 2; ++side) {
    std::string p = side == 0 ? "left_" : "right_";
    line(n.thigh[side], p + "thigh"), line(n.shin[side], p + "shin"), line(n.foot[side], p + "foot");
    line(n.upper_arm[side], p + "upper_arm"), line(n.forearm[side], p + "forearm");
    line(n.hand[side], p + "hand");
  }
  MappingOverride o;
  ASSERT_TRUE(ReadMappingFile(text, "star.map", &o).ok());
  Status st = MapSkeleton(s, &o, &m);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(m.method, "mapping file");
  EXPECT_EQ(testing::At(s, m, Landmark::kLeftFoot), n.foot[0]);
  testing::ExpectPartition(s, m);
}

TEST(MappingFile, StructureErrorsNameTheJoints) {
  auto b = BuildHuman(Biped());
  MappingOverride o;
  ASSERT_TRUE(ReadMappingFile("Bip01 L Hand = left_forearm\nBip01 L Forearm = left_hand\n", "x.map", &o).ok());
  BodyMap m;
  Status st = MapSkeleton(b.skeleton(), &o, &m);
  ASSERT_TRUE(st.IsInvalidArgument());
  EXPECT_NE(st.message().find("left_hand (Bip01 L Forearm) is not below left_forearm (Bip01 L Hand)"),
            std::string::npos)
      << st.message();
}

TEST(Describe, ListsLeavesLandmarksIgnoredAndMethod) {
  auto b = BuildHuman(Biped());
  b.Add("Bip01 L Finger0", "Bip01 L Hand", b.Pos("Bip01 L Hand") + V(5, 0, 0));
  BodyMap m;
  ASSERT_TRUE(MapSkeleton(b.skeleton(), nullptr, &m).ok());
  std::string text = DescribeMapping(b.skeleton(), m);
  EXPECT_NE(text.find("method: topology"), std::string::npos) << text;
  EXPECT_NE(text.find("left_leg    Bip01 L Thigh\n"), std::string::npos) << text;
  EXPECT_NE(text.find("left_upper_arm   Bip01 L UpperArm\n"), std::string::npos) << text;
  EXPECT_NE(text.find("neck             (none)\n"), std::string::npos) << text;
  EXPECT_NE(text.find("ignored (1): Bip01 L Finger0 (finger)"), std::string::npos) << text;
}

}  // namespace
}  // namespace motiondb::body
