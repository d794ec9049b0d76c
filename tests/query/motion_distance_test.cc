// The exact stage's distance in the form the query stages compute it
// (query/motion_distance.h, GlobalTerms): the same global terms as
// GlobalDistance, for every node, and aspects made in place equal to
// AspectsOf's.
#include "engine/query/motion_distance.h"

#include <gtest/gtest.h>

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

TEST(GlobalTerms, NonFiniteTermsAreNoAlignment) {
  const std::vector<float> q = {0.0f, 1.0f}, h = {std::numeric_limits<float>::infinity(), 1.0f};
  EXPECT_EQ(GlobalTermsDistance(q.data(), h.data(), 2), kNoAlignment);
}

TEST(AspectsInPlace, EqualAspectsOfAndReuseTheirMemory) {
  std::mt19937 rng(11);
  std::vector<features::FrameMatrix> reused;
  for (int n = 0; n < kNodeCount; ++n) {
    const features::SequenceSignature s = RandomSignature(rng);
    const Node node = static_cast<Node>(n);
    features::AspectsOf(s.shape.data(), s.leaf_ms, node, &reused);
    const std::vector<features::FrameMatrix> fresh = features::AspectsOf(s, node);
    ASSERT_EQ(reused.size(), fresh.size()) << NodeName(node);
    for (size_t k = 0; k < fresh.size(); ++k) EXPECT_EQ(reused[k], fresh[k]) << NodeName(node);
  }
}

}  // namespace
}  // namespace motiondb::query
