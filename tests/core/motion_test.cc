#include "motiondb/motion.h"

#include <gtest/gtest.h>

#include "motiondb/status.h"

namespace motiondb {
namespace {

TEST(NodeTree, HasEighteenNodesInFourLayers) {
  int per_layer[5] = {};
  for (int i = 0; i < kNodeCount; ++i) ++per_layer[NodeLayer(static_cast<Node>(i))];
  EXPECT_EQ(per_layer[1], 1);
  EXPECT_EQ(per_layer[2], 2);
  EXPECT_EQ(per_layer[3], 5);
  EXPECT_EQ(per_layer[4], 10);
}

TEST(NodeTree, LeavesOfAnInnerNodeAreTheLeavesOfItsChildren) {
  for (int i = 0; i < kNodeCount; ++i) {
    Node n = static_cast<Node>(i);
    if (IsLeaf(n)) {
      EXPECT_TRUE(NodeChildren(n).empty());
      ASSERT_EQ(NodeLeaves(n).size(), 1u);
      EXPECT_EQ(NodeLeaves(n)[0], n);
      continue;
    }
    std::vector<Node> via_children;
    for (Node c : NodeChildren(n)) {
      EXPECT_EQ(NodeParent(c), n);
      for (Node l : NodeLeaves(c)) via_children.push_back(l);
    }
    std::vector<Node> direct(NodeLeaves(n).begin(), NodeLeaves(n).end());
    EXPECT_EQ(direct, via_children) << NodeName(n);
  }
}

TEST(NodeTree, NamesRoundTrip) {
  for (int i = 0; i < kNodeCount; ++i) {
    Node n = static_cast<Node>(i);
    EXPECT_EQ(ParseNode(NodeName(n)), n);
  }
  EXPECT_FALSE(ParseNode("left_tentacle").has_value());
}

TEST(Skeleton, ChannelOffsets) {
  Skeleton s;
  s.joints.resize(3);
  s.joints[0].channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                          Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  s.joints[1].parent = 0;
  s.joints[2].parent = 1;
  s.joints[2].channels = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  s.joints[2].name = "Hand";
  EXPECT_EQ(s.channel_count(), 9u);
  EXPECT_EQ(s.channel_offset(2), 6u);
  EXPECT_EQ(s.find("Hand"), 2);
  EXPECT_EQ(s.find("Foot"), -1);
}

TEST(Status, CarriesCodeAndContext) {
  Status s = Status::InvalidArgument("line 3: bad channel").WithContext("a.bvh");
  EXPECT_TRUE(s.IsInvalidArgument());
  EXPECT_EQ(s.message(), "a.bvh: line 3: bad channel");
  EXPECT_EQ(s.ToString(), "InvalidArgument: a.bvh: line 3: bad channel");
  EXPECT_TRUE(Status::OK().ok());
}

}  // namespace
}  // namespace motiondb
