// Curve analysis: the fast forms of its scores agree bit for bit with the
// direct definitions they replace.
#include "engine/segment/curve_analysis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace motiondb::segment {
namespace {

// NoveltyScores as its header defines it: for every t, a double loop over the
// frames after and before it.
std::vector<double> DirectNovelty(const Eigen::MatrixXd& curve, uint32_t window, uint32_t min_side) {
  const int64_t n = curve.rows(), w = window;
  std::vector<double> novelty(n, 0.0);
  if (n < 2 || w < 1) return novelty;
  for (int64_t t = 1; t < n; ++t) {
    const int64_t begin = std::max<int64_t>(t - w, 0), end = std::min<int64_t>(t + w, n);
    if (std::min(t - begin, end - t) < static_cast<int64_t>(std::max<uint32_t>(min_side, 1))) continue;
    std::vector<double> after(end - t, std::numeric_limits<double>::infinity());
    std::vector<double> before(t - begin, std::numeric_limits<double>::infinity());
    for (int64_t j = t; j < end; ++j)
      for (int64_t i = begin; i < t; ++i) {
        const double d2 = (curve.row(j) - curve.row(i)).squaredNorm();
        after[j - t] = std::min(after[j - t], d2);
        before[i - begin] = std::min(before[i - begin], d2);
      }
    double forward = 0, backward = 0;
    for (double d2 : after) forward += std::sqrt(d2);
    for (double d2 : before) backward += std::sqrt(d2);
    novelty[t] = 0.5 * (forward / after.size() + backward / before.size());
  }
  return novelty;
}

// SmoothAlongTime as it was first written: row by row.
Eigen::MatrixXd RowSmoothing(const Eigen::MatrixXd& curve, double sigma) {
  const Eigen::Index n = curve.rows();
  if (sigma <= 0 || n < 2) return curve;
  const Eigen::Index radius = static_cast<Eigen::Index>(std::ceil(3.0 * sigma));
  Eigen::VectorXd kernel(2 * radius + 1);
  for (Eigen::Index o = -radius; o <= radius; ++o) kernel(o + radius) = std::exp(-0.5 * (o / sigma) * (o / sigma));
  kernel /= kernel.sum();
  Eigen::MatrixXd smooth = Eigen::MatrixXd::Zero(n, curve.cols());
  for (Eigen::Index t = 0; t < n; ++t)
    for (Eigen::Index o = -radius; o <= radius; ++o)
      smooth.row(t) += kernel(o + radius) * curve.row(std::clamp<Eigen::Index>(t + o, 0, n - 1));
  return smooth;
}

Eigen::MatrixXd RandomWalk(int64_t n, int dims, std::mt19937* rng) {
  std::normal_distribution<double> step(0.0, 1.0);
  Eigen::MatrixXd curve(n, dims);
  for (int64_t t = 0; t < n; ++t)  // with repeated frames
    for (int c = 0; c < dims; ++c)
      curve(t, c) = (t > 0 ? curve(t - 1, c) : 0.0) + ((*rng)() % 4 == 0 ? 0.0 : step(*rng));
  return curve;
}

TEST(CurveAnalysis, SmoothingEqualsRowByRow) {
  std::mt19937 rng(3);
  for (int64_t n : {0, 1, 2, 5, 90, 301})
    for (double sigma : {0.0, 0.5, 0.99, 3.0}) {
      const Eigen::MatrixXd curve = RandomWalk(n, 6, &rng);
      const Eigen::MatrixXd want = RowSmoothing(curve, sigma), got = SmoothAlongTime(curve, sigma);
      ASSERT_EQ(got.rows(), want.rows());
      for (Eigen::Index i = 0; i < got.size(); ++i)
        ASSERT_EQ(got.data()[i], want.data()[i]) << "n " << n << " sigma " << sigma << " at " << i;
    }
}

TEST(CurveAnalysis, NoveltyEqualsTheDirectDefinition) {
  std::mt19937 rng(7);
  for (int64_t n : {0, 1, 2, 3, 7, 40, 61, 130, 257}) {
    for (uint32_t window : {1u, 2u, 5u, 60u}) {
      for (uint32_t min_side : {0u, 1u, 30u}) {
        const Eigen::MatrixXd curve = RandomWalk(n, 3, &rng);
        EXPECT_EQ(NoveltyScores(curve, window, min_side), DirectNovelty(curve, window, min_side))
            << "n " << n << " window " << window << " min_side " << min_side;
      }
    }
  }
}

}  // namespace
}  // namespace motiondb::segment
