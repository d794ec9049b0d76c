#include "engine/pattern/synthetic.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace motiondb::pattern {
namespace {

class Draw {
 public:
  explicit Draw(uint64_t seed) : rng_(seed) {}
  double Uniform() { return double(rng_() >> 11) * 0x1.0p-53; }
  double Normal() {  // Box-Muller
    const double u = 1.0 - Uniform(), v = Uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }
  uint64_t Below(uint64_t n) { return static_cast<uint64_t>(Uniform() * double(n)); }

 private:
  std::mt19937_64 rng_;
};

}  // namespace

SyntheticData MakeSyntheticClusters(const SyntheticSpec& spec) {
  Draw draw(spec.seed);
  const int k = std::max(1, spec.clusters);
  const uint32_t outliers = static_cast<uint32_t>(spec.outlier_fraction * spec.points);
  const uint32_t clustered = spec.points - outliers;
  // Sizes by rank weight, rounded down, the remainder spread from the largest.
  std::vector<double> weight(k);
  for (int c = 0; c < k; ++c) weight[c] = std::pow(c + 1.0, -spec.size_skew);
  double total = 0.0;
  for (double w : weight) total += w;
  std::vector<uint32_t> size(k);
  uint32_t assigned = 0;
  for (int c = 0; c < k; ++c) assigned += size[c] = uint32_t(clustered * weight[c] / total);
  for (int c = 0; assigned < clustered; c = (c + 1) % k) ++size[c], ++assigned;

  SyntheticData data;
  data.points.resize(spec.points, spec.dim);
  data.labels.resize(spec.points);
  uint32_t row = 0;
  Eigen::VectorXf centre(spec.dim);
  Eigen::MatrixXf factors(spec.dim, spec.latent_factors);
  for (int c = 0; c < k; ++c) {
    for (int d = 0; d < spec.dim; ++d) centre[d] = float(spec.centre_spread * draw.Normal());
    // Random factor directions of unit length.
    for (int f = 0; f < spec.latent_factors; ++f) {
      for (int d = 0; d < spec.dim; ++d) factors(d, f) = float(draw.Normal());
      factors.col(f).normalize();
    }
    for (uint32_t i = 0; i < size[c]; ++i, ++row) {
      Eigen::VectorXf p = centre;
      for (int f = 0; f < spec.latent_factors; ++f) {
        p += float(spec.latent_spread * draw.Normal()) * factors.col(f);
      }
      for (int d = 0; d < spec.dim; ++d) p[d] += float(spec.jitter * draw.Normal());
      data.points.row(row) = p.transpose();
      data.labels[row] = c;
    }
  }
  // Outliers: uniform in the box the centres occupy (+-2 std).
  for (; row < spec.points; ++row) {
    for (int d = 0; d < spec.dim; ++d) {
      data.points(row, d) = float(spec.centre_spread * (4.0 * draw.Uniform() - 2.0));
    }
    data.labels[row] = -1;
  }
  // Shuffle rows (Fisher-Yates with our own draws) so clusters are not contiguous.
  for (uint32_t i = spec.points; i > 1; --i) {
    const uint32_t j = static_cast<uint32_t>(draw.Below(i));
    data.points.row(i - 1).swap(data.points.row(j));
    std::swap(data.labels[i - 1], data.labels[j]);
  }
  return data;
}

}  // namespace motiondb::pattern
