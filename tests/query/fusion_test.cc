// Hierarchical fusion: the formulas on hand-computed trees, absent nodes, and
// deterministic ranking.
#include "engine/query/fusion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace motiondb::query {
namespace {

int I(Node n) { return static_cast<int>(n); }

TEST(FusionTest, NodeNumberingPutsParentsFirst) {
  // FuseDown/FuseUp walk the nodes in index order; this is what makes it valid.
  for (int i = 1; i < kNodeCount; ++i) EXPECT_LT(I(NodeParent(static_cast<Node>(i))), i);
}

TEST(FusionTest, FuseDownFollowsTheFormulaFromTheRoot) {
  NodeScores raw;
  raw.fill(0.0f);
  raw[I(Node::kBody)] = 1.0f;
  const float a = 0.5f;
  const NodeScores fused = FuseDown(raw, a);
  EXPECT_FLOAT_EQ(fused[I(Node::kBody)], 1.0f);
  EXPECT_FLOAT_EQ(fused[I(Node::kUpperBody)], 0.5f);           // 0.5·0 + 0.5·1
  EXPECT_FLOAT_EQ(fused[I(Node::kLeftArmChain)], 0.25f);       // 0.5·0 + 0.5·0.5
  EXPECT_FLOAT_EQ(fused[I(Node::kLeftHand)], 0.125f);
  EXPECT_FLOAT_EQ(fused[I(Node::kRightFoot)], 0.125f);
}

TEST(FusionTest, FuseUpAveragesChildrenToTheRoot) {
  NodeScores raw;
  raw.fill(0.0f);
  raw[I(Node::kLeftHand)] = 1.0f;  // one of the two leaves under left_arm_chain
  const float a = 0.5f;
  const NodeScores fused = FuseUp(raw, a);
  EXPECT_FLOAT_EQ(fused[I(Node::kLeftHand)], 1.0f);
  EXPECT_FLOAT_EQ(fused[I(Node::kLeftArmChain)], 0.25f);  // 0.5·0 + 0.5·mean(0, 1)
  // upper_body's children: trunk (0), left chain (0.25), right chain (0).
  EXPECT_FLOAT_EQ(fused[I(Node::kUpperBody)], 0.5f * (0.25f / 3.0f));
  const float upper = 0.5f * (0.25f / 3.0f);
  EXPECT_FLOAT_EQ(fused[I(Node::kBody)], 0.5f * (upper + 0.0f) / 2.0f);  // lower_body is 0
}

TEST(FusionTest, EqualScoresStayEqualAndStayInRange) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int trial = 0; trial < 200; ++trial) {
    NodeScores raw;
    for (float& s : raw) s = u(rng);
    for (const NodeScores& f : {FuseDown(raw, u(rng)), FuseUp(raw, u(rng))}) {
      for (float s : f) {
        EXPECT_GE(s, 0.0f);
        EXPECT_LE(s, 1.0f);
      }
    }
  }
  NodeScores same;
  same.fill(0.8f);
  for (float s : FuseDown(same)) EXPECT_FLOAT_EQ(s, 0.8f);
  for (float s : FuseUp(same)) EXPECT_FLOAT_EQ(s, 0.8f);
}

TEST(FusionTest, AlphaOneKeepsRawScores) {
  NodeScores raw;
  for (int i = 0; i < kNodeCount; ++i) raw[i] = static_cast<float>(i) / kNodeCount;
  EXPECT_EQ(FuseDown(raw, 1.0f), raw);
  EXPECT_EQ(FuseUp(raw, 1.0f), raw);
}

TEST(FusionTest, AbsentNodesCarryNoEvidence) {
  NodeScores raw;
  raw.fill(0.5f);
  raw[I(Node::kLeftHand)] = kAbsentScore;
  raw[I(Node::kRightArmChain)] = kAbsentScore;
  const NodeScores down = FuseDown(raw);
  EXPECT_TRUE(std::isnan(down[I(Node::kLeftHand)]));
  // right_arm below an absent chain: nothing to blend, its own score stays.
  EXPECT_FLOAT_EQ(down[I(Node::kRightArm)], 0.5f);
  const NodeScores up = FuseUp(raw);
  EXPECT_FLOAT_EQ(up[I(Node::kLeftArmChain)], 0.5f);   // averages left_arm only
  EXPECT_FLOAT_EQ(up[I(Node::kRightArmChain)], 0.5f);  // absent: mean of children
  EXPECT_FLOAT_EQ(up[I(Node::kBody)], 0.5f);
  for (float s : FuseUp(AbsentScores())) EXPECT_TRUE(std::isnan(s));
}

TEST(FusionTest, OwnEvidenceDominatesContextByDefault) {
  // A candidate with a clearly better hand wins a hand query even when the rest
  // of its body matches worse.
  NodeScores good_hand, good_body;
  good_hand.fill(0.2f);
  good_body.fill(0.9f);
  good_hand[I(Node::kLeftHand)] = 0.9f;
  good_body[I(Node::kLeftHand)] = 0.4f;
  EXPECT_GT(FusedScoreFor(good_hand, Node::kLeftHand), FusedScoreFor(good_body, Node::kLeftHand));
  // ...but context breaks a tie.
  good_body[I(Node::kLeftHand)] = 0.9f;
  EXPECT_LT(FusedScoreFor(good_hand, Node::kLeftHand), FusedScoreFor(good_body, Node::kLeftHand));
}

TEST(FusionTest, RankHitsByScoreThenIdWithNanLast) {
  std::vector<Hit> hits{{5, 0.5f}, {3, kAbsentScore}, {2, 0.9f}, {4, 0.5f}, {1, kAbsentScore}, {9, 0.1f}};
  std::vector<Hit> shuffled = hits;
  std::reverse(shuffled.begin(), shuffled.end());
  RankHits(&hits);
  RankHits(&shuffled);
  const std::vector<uint64_t> want{2, 4, 5, 9, 1, 3};
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(hits[i].id, want[i]);
    EXPECT_EQ(shuffled[i].id, want[i]);
  }
  RankHits(&hits, 2);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_EQ(hits[1].id, 4u);
}

}  // namespace
}  // namespace motiondb::query
