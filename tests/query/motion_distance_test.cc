// The exact stage's distance in the form the query stages compute it
// (query/motion_distance.h, GlobalTerms): the same global terms as
// GlobalDistance, for every node; aspects read in place equal to
// AspectsOf's; and the alignment's bounds below it.
#include "engine/query/motion_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace motiondb::query {
namespace {

// A signature of random shape, leaf movement and travel.
features::SequenceSignature RandomSignature(std::mt19937& rng) {
  std::normal_distribution<float> normal(0.0f, 0.3f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  features::SequenceSignature s;
  s.shape.resize(features::kSignatureFrames, features::kSignatureDims);
  for (Eigen::Index i = 0; i < s.shape.size(); ++i) s.shape.data()[i] = normal(rng);
  for (float& ms : s.leaf_ms) ms = unit(rng) * 0.2f;
  s.travel = {unit(rng), unit(rng), normal(rng), normal(rng), normal(rng), unit(rng)};
  s.frames = 5 + static_cast<uint32_t>(unit(rng) * 100);
  return s;
}

TEST(GlobalTerms, AreGlobalDistanceAsOneSquaredDistanceForEveryNode) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const features::SequenceSignature a = RandomSignature(rng), b = RandomSignature(rng);
    for (int n = 0; n < kNodeCount; ++n) {
      const Node node = static_cast<Node>(n);
      const auto ga = features::GlobalsOf(features::SummaryOf(a), node);
      const auto gb = features::GlobalsOf(features::SummaryOf(b), node);
      const int width = GlobalTermsWidth(node);
      std::vector<float> ta(static_cast<size_t>(width)), tb(static_cast<size_t>(width));
      GlobalTerms(ga, node, ta.data());
      GlobalTerms(gb, node, tb.data());
      const float expected = GlobalDistance(ga, gb);
      EXPECT_NEAR(GlobalTermsDistance(ta.data(), tb.data(), width), expected, 1e-4f * (1 + expected))
          << NodeName(node);
      EXPECT_EQ(GlobalTermsDistance(ta.data(), ta.data(), width), 0.0f);
      // The query's prepared terms are the same vector.
      EXPECT_EQ(PrepareQuery(a, node).terms, ta) << NodeName(node);
    }
  }
}

// A walk that turns in its middle parts against one along an even arc (the
// shape's turn column is centred: an even arc's part means are 0) and
// against the same turn on the spot: the whole body's uneven turn tells the
// first apart, saturates at kTurnSaturation, and reads nothing of a body
// that does not travel.
TEST(GlobalTerms, UnevenTurnTellsATurnWithinTheTakeFromAnArc) {
  features::SignatureSummary arc;
  arc.frames = 60;  // 6 s: 3 steps a part
  arc.travel.moving = 1;
  arc.travel.turn = 0.15f;
  features::SignatureSummary turn = arc, spin = arc;
  const int column = features::LeafColumn(Node::kTorso) + features::kTorsoTurnCol;
  const float to_shape = features::TermWeight(Node::kTorso);
  const float beyond[features::kPyramidParts] = {-0.1f, 0.1f, 0.1f, -0.1f};  // radians per step
  for (int p = 0; p < features::kPyramidParts; ++p) {
    turn.leaf_pyramid[static_cast<size_t>(p * features::kSignatureDims + column)] = beyond[p] * to_shape;
    spin.leaf_pyramid[static_cast<size_t>(p * features::kSignatureDims + column)] = 10 * beyond[p] * to_shape;
  }
  spin.travel.moving = 0;
  const auto body = [](const features::SignatureSummary& s) { return features::GlobalsOf(s, Node::kBody); };
  EXPECT_EQ(body(arc).uneven_turn, 0.0f);
  // |u| = sqrt(4 x (0.1 x 3)^2) = 0.6 rad, saturated: tanh(0.6).
  EXPECT_NEAR(body(turn).uneven_turn, features::kTurnSaturation * std::tanh(0.6f / features::kTurnSaturation), 1e-5f);
  EXPECT_EQ(body(spin).uneven_turn, 0.0f);
  turn.travel.moving = 1;
  for (int p = 0; p < features::kPyramidParts; ++p) turn.leaf_pyramid[static_cast<size_t>(p * features::kSignatureDims + column)] *= 100;
  EXPECT_LE(body(turn).uneven_turn, features::kTurnSaturation);
  EXPECT_GT(body(turn).uneven_turn, 0.99f * features::kTurnSaturation);
  // Parts have none.
  EXPECT_EQ(features::GlobalsOf(turn, Node::kLeftArmChain).uneven_turn, 0.0f);
  EXPECT_GT(GlobalDistance(body(turn), body(arc)), GlobalDistance(body(arc), body(arc)));
}

TEST(GlobalTerms, NonFiniteTermsAreNoAlignment) {
  const std::vector<float> q = {0.0f, 1.0f}, h = {std::numeric_limits<float>::infinity(), 1.0f};
  EXPECT_EQ(GlobalTermsDistance(q.data(), h.data(), 2), kNoAlignment);
}

TEST(AspectsInPlace, AreAspectsOfReadInPlace) {
  std::mt19937 rng(11);
  std::vector<features::FrameMatrix> reused;
  for (int n = 0; n < kNodeCount; ++n) {
    const features::SequenceSignature s = RandomSignature(rng);
    const Node node = static_cast<Node>(n);
    features::AspectsOf(s.shape.data(), s.leaf_ms, node, &reused);
    const std::vector<features::FrameMatrix> fresh = features::AspectsOf(s, node);
    const AspectViews views = ViewAspects(s.shape.data(), s.leaf_ms, node);
    ASSERT_EQ(reused.size(), fresh.size()) << NodeName(node);
    ASSERT_EQ(views.count, fresh.size()) << NodeName(node);
    for (size_t k = 0; k < fresh.size(); ++k) {
      EXPECT_EQ(reused[k], fresh[k]) << NodeName(node);
      // The aspect's leaves' columns side by side, in leaf order.
      const std::span<const Node> leaves = features::AspectLeaves(node, static_cast<int>(k));
      int width = 0;
      for (Node l : leaves) {
        for (int c = 0; c < features::LeafDim(l); ++c)
          for (int f = 0; f < features::kSignatureFrames; ++f)
            ASSERT_EQ(fresh[k](f, width + c), s.shape(f, features::LeafColumn(l) + c) * views.view[k].scale)
                << NodeName(node) << " leaf " << NodeName(l);
        width += features::LeafDim(l);
      }
      ASSERT_EQ(views.view[k].dims, static_cast<size_t>(width));
      for (int f = 0; f < features::kSignatureFrames; ++f)
        for (int c = 0; c < width; ++c)
          EXPECT_EQ(views.view[k].frame(f)[c] * views.view[k].scale, fresh[k](f, c)) << NodeName(node);
    }
  }
}

// PartsBound <= LB_Keogh (AlignmentBound) <= the alignment (AlignmentCost),
// read in place or from copies alike; and the parts bound is not vacuous
// where two stretches hold different poses.
TEST(AlignmentBounds, PartsBoundIsBelowLbKeoghWhichIsBelowTheAlignment) {
  std::mt19937 rng(5);
  std::normal_distribution<float> offset(0.0f, 0.5f);
  int informative = 0, pairs = 0;
  for (int trial = 0; trial < 30; ++trial) {
    features::SequenceSignature a = RandomSignature(rng), b = RandomSignature(rng);
    // Smooth the shapes (neighbouring frames alike, as real motion is) and
    // move b's pose in some parts of its frames.
    for (auto* s : {&a, &b})
      for (int f = 1; f < features::kSignatureFrames; ++f) s->shape.row(f) = 0.7f * s->shape.row(f - 1) + 0.3f * s->shape.row(f);
    for (int c = 0; c < features::kSignatureDims; ++c) {
      const float shift = offset(rng);
      for (int f = 0; f < features::kSignatureFrames / 2; ++f) b.shape(f, c) += shift;
    }
    for (int n = 0; n < kNodeCount; ++n) {
      const Node node = static_cast<Node>(n);
      const QueryView q = PrepareQuery(a, node);
      const features::SignatureSummary summary = features::SummaryOf(b);
      std::vector<float> terms(static_cast<size_t>(GlobalTermsWidth(node)));
      GlobalTerms(features::GlobalsOf(summary, node), node, terms.data());
      std::vector<float> aspect_parts(static_cast<size_t>(AspectPartsWidth(node)));
      AspectParts(summary, node, aspect_parts.data());
      const float parts = PartsBound(q, terms.data(), aspect_parts.data());
      const std::vector<features::FrameMatrix> copies = features::AspectsOf(b, node);
      const AspectViews in_place = ViewAspects(b.shape.data(), b.leaf_ms, node);
      const float lb = AlignmentBound(q, in_place.span());
      EXPECT_EQ(lb, AlignmentBound(q, ViewAspects(copies).span())) << NodeName(node);
      const float cost = AlignmentCost(q, in_place.span());
      EXPECT_EQ(cost, AlignmentCost(q, ViewAspects(copies).span())) << NodeName(node);
      EXPECT_GE(parts, 0.0f);
      EXPECT_LE(parts, lb) << NodeName(node);
      EXPECT_LE(lb, cost * (1 + 1e-5f)) << NodeName(node);
      ++pairs;
      if (parts > 0.2f * lb) ++informative;
    }
  }
  EXPECT_GT(informative, pairs / 4) << "the parts bound is rarely informative";
}

}  // namespace
}  // namespace motiondb::query
