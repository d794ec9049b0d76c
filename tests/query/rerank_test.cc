// The re-ranking cost of one stretch (rerank.h): normalised aspects aligned by
// DTW, plus the tempo term that DTW's scaled band cannot charge.
#include "engine/query/rerank.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/query/dtw.h"

namespace motiondb::query {
namespace {

// A smooth multi-column movement of `frames` frames: a few sines of different
// phases and periods, so no two frames are alike.
Eigen::MatrixXf Movement(int frames, float periods = 2.0f) {
  Eigen::MatrixXf m(frames, 4);
  for (int i = 0; i < frames; ++i)
    for (int c = 0; c < 4; ++c)
      m(i, c) = std::sin(6.2831853f * periods * static_cast<float>(i) / static_cast<float>(frames) + 0.7f * c) *
                (1.0f + 0.3f * c);
  return m;
}

// `m` played `factor` times slower: every frame held `factor` frames.
Eigen::MatrixXf Slower(const Eigen::MatrixXf& m, int factor) {
  Eigen::MatrixXf out(m.rows() * factor, m.cols());
  for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) = m.row(i / factor);
  return out;
}

TEST(RerankTest, TempoCostIsSymmetricInTheRatioAndGrowsWithIt) {
  EXPECT_EQ(TempoCost(30, 30), 0.0f);
  EXPECT_FLOAT_EQ(TempoCost(20, 40), TempoCost(40, 20));
  EXPECT_GT(TempoCost(20, 60), TempoCost(20, 40));
  EXPECT_LT(TempoCost(50, 60), 0.01f);  // takes a fifth apart in length pay ~nothing
  EXPECT_EQ(TempoCost(0, 10), kNoAlignment);
  EXPECT_EQ(TempoCost(10, 0), kNoAlignment);
}

TEST(RerankTest, AStretchMatchesItselfAtZero) {
  const std::vector<Eigen::MatrixXf> q = {Movement(30), Movement(30, 1.0f)};
  EXPECT_EQ(StretchCost(q, q), 0.0f);
}

TEST(RerankTest, ASlowedCopyCostsItsTempoThoughDtwAlignsItFreely) {
  const Eigen::MatrixXf q = Movement(25);
  const Eigen::MatrixXf slow = Slower(q, 3);
  // What the tempo term is for: the band follows the scaled diagonal, so DTW
  // alone aligns every held frame with its original at no cost.
  EXPECT_NEAR(DtwDistance(q, slow), 0.0f, 1e-6f);
  EXPECT_NEAR(StretchCost({q}, {slow}), TempoCost(25, 75), 1e-6f);
  EXPECT_GT(StretchCost({q}, {slow}), StretchCost({q}, {Slower(q, 2)}));
}

TEST(RerankTest, ADifferentMovementCostsMoreThanTheSameOneSlightlySlower) {
  const Eigen::MatrixXf q = Movement(30);
  const float same_slower = StretchCost({q}, {Movement(36)});
  const float other = StretchCost({q}, {Movement(30, 5.0f)});
  EXPECT_GT(same_slower, 0.0f);
  EXPECT_LT(same_slower, other);
}

TEST(RerankTest, NothingToAlignIsInfinite) {
  const Eigen::MatrixXf q = Movement(20);
  EXPECT_EQ(StretchCost({}, {}), kNoAlignment);
  EXPECT_EQ(StretchCost({q}, {q, q}), kNoAlignment);
  EXPECT_EQ(StretchCost({q}, {Eigen::MatrixXf(0, 4)}), kNoAlignment);
  EXPECT_EQ(StretchCost({q}, {Eigen::MatrixXf::Zero(20, 3)}), kNoAlignment);
}

}  // namespace
}  // namespace motiondb::query
