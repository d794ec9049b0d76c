// DTW against a brute-force full-matrix implementation on random small inputs,
// LB_Keogh as a lower bound, and subsequence DTW finding a planted copy.
#include "engine/query/dtw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace motiondb::query {
namespace {

Eigen::MatrixXf RandomMatrix(std::mt19937* rng, int rows, int cols) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  Eigen::MatrixXf m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int d = 0; d < cols; ++d) m(i, d) = g(*rng);
  }
  return m;
}

// A smooth trajectory (random walk), closer to motion features than noise.
Eigen::MatrixXf RandomWalk(std::mt19937* rng, int rows, int cols) {
  Eigen::MatrixXf m = RandomMatrix(rng, rows, cols) * 0.2f;
  for (int i = 1; i < rows; ++i) m.row(i) += m.row(i - 1);
  return m;
}

// Full (n+1)×(m+1) table; cells outside `in_band` are unreachable.
template <typename Band>
float BruteForceDtw(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b, Band in_band) {
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(b.rows());
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<std::vector<float>> D(n + 1, std::vector<float>(m + 1, inf));
  D[0][0] = 0;
  for (int i = 1; i <= n; ++i) {
    for (int j = 1; j <= m; ++j) {
      if (!in_band(i - 1, j - 1)) continue;
      const float best = std::min({D[i - 1][j - 1], D[i - 1][j], D[i][j - 1]});
      D[i][j] = (a.row(i - 1) - b.row(j - 1)).squaredNorm() + best;
    }
  }
  return D[n][m];
}

float Unconstrained(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  return BruteForceDtw(a, b, [](int, int) { return true; });
}

TEST(DtwTest, MatchesBruteForceInTheBand) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial % 13, m = 1 + (trial * 7) % 17, d = 1 + trial % 4;
    const float band = std::vector<float>{0.0f, 0.1f, 0.25f, 0.5f, 1.0f}[trial % 5];
    const Eigen::MatrixXf a = RandomMatrix(&rng, n, d), b = RandomMatrix(&rng, m, d);
    const size_t r = BandRadius(n, m, band);
    const float want = BruteForceDtw(a, b, [&](int i, int j) { return InBand(i, j, n, m, r); });
    const float got = DtwDistance(a, b, {band});
    ASSERT_TRUE(std::isfinite(want)) << "band must stay connected: n=" << n << " m=" << m;
    EXPECT_NEAR(got, want, 1e-4f * (1 + want)) << "trial " << trial;
    EXPECT_NEAR(DtwDistance(b, a, {band}), got, 1e-4f * (1 + want)) << "symmetric";
  }
}

TEST(DtwTest, FullBandIsUnconstrainedDtw) {
  std::mt19937 rng(22);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::MatrixXf a = RandomMatrix(&rng, 2 + trial % 9, 3), b = RandomMatrix(&rng, 1 + trial % 11, 3);
    EXPECT_NEAR(DtwDistance(a, b, {1.0f}), Unconstrained(a, b), 1e-4f);
  }
}

TEST(DtwTest, BandInvariants) {
  EXPECT_EQ(BandRadius(100, 100, 0.1f), 10u);
  EXPECT_EQ(BandRadius(3, 40, 0.1f), 20u);  // the slope (39/2) rounded up wins
  EXPECT_EQ(BandRadius(5, 5, 0.0f), 1u);
  EXPECT_EQ(BandRadius(7, 9, 2.0f), 9u);
  for (size_t n : {1u, 2u, 5u, 30u}) {
    for (size_t m : {1u, 3u, 30u, 91u}) {
      const size_t r = BandRadius(n, m, 0.1f);
      EXPECT_TRUE(InBand(0, 0, n, m, r));
      EXPECT_TRUE(InBand(n - 1, m - 1, n, m, r));
      EXPECT_FALSE(InBand(n, 0, n, m, r));
    }
  }
}

TEST(DtwTest, IdenticalIsZeroAndInvalidIsInfinite) {
  std::mt19937 rng(23);
  const Eigen::MatrixXf a = RandomMatrix(&rng, 20, 5);
  EXPECT_EQ(DtwDistance(a, a), 0.0f);
  EXPECT_EQ(DtwDistance(a, Eigen::MatrixXf(0, 5)), kNoAlignment);
  EXPECT_EQ(DtwDistance(a, RandomMatrix(&rng, 20, 4)), kNoAlignment);
  EXPECT_EQ(LbKeogh(MakeKeoghEnvelope(a, 2), RandomMatrix(&rng, 19, 5)), kNoAlignment);
}

TEST(DtwTest, EarlyAbandonIsExactBelowTheThreshold) {
  std::mt19937 rng(24);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::MatrixXf a = RandomMatrix(&rng, 15, 3), b = RandomMatrix(&rng, 12, 3);
    const float exact = DtwDistance(a, b);
    EXPECT_EQ(DtwDistance(a, b, {}, exact * 1.001f + 1e-6f), exact);
    const float threshold = exact * std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
    const float got = DtwDistance(a, b, {}, threshold);
    EXPECT_TRUE(got == kNoAlignment || got == exact);
  }
}

TEST(DtwTest, LbKeoghNeverExceedsDtw) {
  std::mt19937 rng(25);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = 1 + trial % 30, d = 1 + trial % 5;
    const float band = std::vector<float>{0.0f, 0.05f, 0.1f, 0.3f}[trial % 4];
    const Eigen::MatrixXf q = RandomWalk(&rng, n, d), c = RandomWalk(&rng, n, d);
    const KeoghEnvelope env = MakeKeoghEnvelope(q, BandRadius(n, n, band));
    const float lb = LbKeogh(env, c);
    const float dtw = DtwDistance(q, c, {band});
    EXPECT_LE(lb, dtw * (1 + 1e-5f) + 1e-6f) << "trial " << trial;
    // Abandoning never reports less than the threshold it stopped at.
    EXPECT_GE(LbKeogh(env, c, lb * 0.5f), std::min(lb, lb * 0.5f));
  }
}

// LB_Enhanced: the ends' band minima plus LB_Keogh of the rows between,
// for every number of bands, band width and a scaled, strided candidate;
// and stopping early never reports less than the limit it stopped at.
TEST(DtwTest, LbEnhancedNeverExceedsDtw) {
  std::mt19937 rng(27);
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 2 + trial % 33, d = 1 + trial % 6, wide = d + 3;
    const float band = std::vector<float>{0.0f, 0.05f, 0.1f, 0.3f, 1.0f}[trial % 5];
    const size_t radius = BandRadius(n, n, band);
    const RowMajor q = RandomWalk(&rng, n, d), frames = RandomWalk(&rng, n, wide);
    const RowMajor qt = q;
    const KeoghEnvelope env = MakeKeoghEnvelope(q, radius);
    const RowMajor upper = env.upper, lower = env.lower;
    const FrameView qv{qt.data(), size_t(n), size_t(d)}, uv{upper.data(), size_t(n), size_t(d)},
        lv{lower.data(), size_t(n), size_t(d)};
    const FrameView c{frames.data() + 1, size_t(n), size_t(d), size_t(wide), 0.5f + 0.01f * float(trial % 50)};
    std::vector<float> tail(size_t(n) + 1);
    LbKeogh(uv, lv, c, kNoAlignment, tail.data());
    const float dtw = DtwDistance(c, qv, radius);
    for (size_t bands = 0; 2 * bands <= size_t(n); ++bands) {
      const float middle = tail[bands] - tail[size_t(n) - bands];
      const float ends = LbEnhancedEnds(c, qv, radius, bands);
      EXPECT_LE(ends + middle, dtw * (1 + 1e-5f) + 1e-5f) << "trial " << trial << ", " << bands << " bands";
      EXPECT_GE(LbEnhancedEnds(c, qv, radius, bands, middle, 0.5f * (ends + middle)),
                std::min(ends, 0.5f * (ends + middle) - middle) - 1e-5f);
    }
    EXPECT_EQ(LbEnhancedEnds(c, qv, radius, size_t(n) / 2 + 1), kNoAlignment);
  }
}

// A view with a stride and a scale reads what a scaled copy of those columns
// holds: DTW and LB_Keogh give the same bits either way.
TEST(DtwTest, StridedScaledViewsEqualScaledCopies) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 4 + trial % 20, wide = 9, first = trial % 4, d = 1 + trial % 5;
    const float scale = 0.25f + 0.1f * static_cast<float>(trial);
    using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const RowMajor frames = RandomWalk(&rng, n, wide);
    const RowMajor copy = frames.middleCols(first, d) * scale;
    const RowMajor other = RandomWalk(&rng, n, d);
    const FrameView in_place{frames.data() + first, size_t(n), size_t(d), size_t(wide), scale};
    const FrameView copied{copy.data(), size_t(n), size_t(d)};
    const FrameView q{other.data(), size_t(n), size_t(d)};
    const size_t radius = BandRadius(n, n, 0.1f);
    EXPECT_EQ(DtwDistance(in_place, q, radius), DtwDistance(copied, q, radius)) << trial;
    EXPECT_EQ(DtwDistance(q, in_place, radius), DtwDistance(q, copied, radius)) << trial;
    const KeoghEnvelope env = MakeKeoghEnvelope(other, radius);
    const RowMajor up = env.upper, lo = env.lower;
    const FrameView u{up.data(), size_t(n), size_t(d)}, l{lo.data(), size_t(n), size_t(d)};
    EXPECT_EQ(LbKeogh(u, l, in_place), LbKeogh(u, l, copied)) << trial;
  }
}

// Padded copies (zeros to whole lanes) give the same bits as the views they
// copy, for every width around the lane width, strided and scaled or not.
TEST(DtwTest, PaddedFramesGiveTheSameBitsAsTheirViews) {
  std::mt19937 rng(47);
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 8 + trial % 25, d = 1 + trial % 20, wide = d + trial % 3;
    const float scale = trial % 2 ? 1.0f : 0.3f + 0.05f * static_cast<float>(trial);
    const RowMajor frames = RandomWalk(&rng, n, wide), other = RandomWalk(&rng, n, d);
    const FrameView candidate{frames.data() + (wide - d), size_t(n), size_t(d), size_t(wide), scale};
    const FrameView query{other.data(), size_t(n), size_t(d)};
    const PaddedFrames padded_candidate(candidate), padded_query(query);
    ASSERT_TRUE(padded_query.view().padded);
    const size_t radius = BandRadius(n, n, 0.1f);
    const float dtw = DtwDistance(candidate, query, radius);
    EXPECT_EQ(DtwDistance(candidate, padded_query.view(), radius), dtw) << trial;
    EXPECT_EQ(DtwDistance(padded_candidate.view(), padded_query.view(), radius), dtw) << trial;
    const KeoghEnvelope env = MakeKeoghEnvelope(other, radius);
    const RowMajor up = env.upper, lo = env.lower;
    const FrameView u{up.data(), size_t(n), size_t(d)}, l{lo.data(), size_t(n), size_t(d)};
    const PaddedFrames pu(u), pl(l);
    EXPECT_EQ(LbKeogh(pu.view(), pl.view(), candidate), LbKeogh(u, l, candidate)) << trial;
    EXPECT_EQ(LbKeogh(pu.view(), pl.view(), padded_candidate.view()), LbKeogh(u, l, candidate)) << trial;
    EXPECT_EQ(LbEnhancedEnds(candidate, padded_query.view(), radius, 2), LbEnhancedEnds(candidate, query, radius, 2))
        << trial;
  }
}

}  // namespace
}  // namespace motiondb::query
