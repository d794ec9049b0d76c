// Movement shares (movement_shares.h): which leaves of a node carry a
// stretch's movement, whatever its amplitude, and the cost of a difference.
#include "engine/query/movement_shares.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motiondb::query {
namespace {

using features::SequenceFeatures;

// `frames` frames in which the listed leaves swing (a sine of `amplitude` on
// their first column) and every other leaf holds still at a fixed pose.
SequenceFeatures Moving(uint32_t frames, std::initializer_list<Node> moving, float amplitude = 0.3f) {
  SequenceFeatures f;
  f.frames = frames;
  for (int l = 0; l < kLeafCount; ++l)
    f.leaf[static_cast<size_t>(l)] = Eigen::MatrixXf::Constant(frames, features::kLeafDims[static_cast<size_t>(l)], 0.2f);
  for (Node n : moving) {
    Eigen::MatrixXf& leaf = f.leaf[static_cast<size_t>(static_cast<int>(n) - kFirstLeaf)];
    for (uint32_t i = 0; i < frames; ++i) leaf(i, 0) += amplitude * std::sin(0.7f * static_cast<float>(i));
  }
  return f;
}

Eigen::VectorXf Body(const SequenceFeatures& f) { return MovementShares(f, Node::kBody, 0, f.frames); }

TEST(MovementSharesTest, SharesAreAUnitVectorOverTheNodesLeaves) {
  const Eigen::VectorXf right = Body(Moving(40, {Node::kRightArm, Node::kRightHand}));
  ASSERT_EQ(right.size(), kLeafCount);
  EXPECT_NEAR(right.squaredNorm(), 1.0f, 1e-5f);
  EXPECT_NEAR(right[static_cast<int>(Node::kRightArm) - kFirstLeaf], std::sqrt(0.5f), 1e-5f);
  EXPECT_EQ(right[static_cast<int>(Node::kLeftArm) - kFirstLeaf], 0.0f);
  EXPECT_EQ(MovementShares(Moving(40, {Node::kLeftHand}), Node::kLeftArmChain, 0, 40).size(), 2);
}

TEST(MovementSharesTest, OneArmAgainstBothCostsMoreThanAnotherAmplitude) {
  const SequenceFeatures right = Moving(40, {Node::kRightArm, Node::kRightHand});
  const SequenceFeatures both =
      Moving(40, {Node::kRightArm, Node::kRightHand, Node::kLeftArm, Node::kLeftHand});
  const SequenceFeatures small_right = Moving(40, {Node::kRightArm, Node::kRightHand}, 0.05f);
  const SequenceFeatures left = Moving(40, {Node::kLeftArm, Node::kLeftHand});
  EXPECT_NEAR(SharesCost(Body(right), Body(small_right)), 0.0f, 1e-6f);  // a smaller, tired wave
  const float one_vs_both = SharesCost(Body(right), Body(both));
  const float right_vs_left = SharesCost(Body(right), Body(left));
  EXPECT_GT(one_vs_both, 0.05f);
  EXPECT_GT(right_vs_left, one_vs_both);
  EXPECT_FLOAT_EQ(right_vs_left, SharesCost(Body(left), Body(right)));
  EXPECT_NEAR(right_vs_left, 2 * SharesCost(Body(right), Body(Moving(40, {}))), 1e-5f);  // disjoint: the most
}

TEST(MovementSharesTest, StillEmptyAndLeafStretches) {
  EXPECT_EQ(Body(Moving(40, {})).squaredNorm(), 0.0f);  // nothing moves
  EXPECT_EQ(MovementShares(Moving(40, {Node::kHead}), Node::kBody, 30, 30).squaredNorm(), 0.0f);
  EXPECT_EQ(MovementShares(Moving(40, {Node::kHead}), Node::kBody, 50, 60).squaredNorm(), 0.0f);
  // A leaf is the whole of its own movement.
  const Eigen::VectorXf head = MovementShares(Moving(40, {Node::kHead}), Node::kHead, 0, 40);
  ASSERT_EQ(head.size(), 1);
  EXPECT_FLOAT_EQ(head[0], 1.0f);
  EXPECT_EQ(SharesCost(head, MovementShares(Moving(40, {Node::kHead}, 0.01f), Node::kHead, 0, 40)), 0.0f);
  EXPECT_TRUE(std::isinf(SharesCost(head, Body(Moving(40, {Node::kHead})))));
}

}  // namespace
}  // namespace motiondb::query
