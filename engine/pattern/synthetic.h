// Synthetic labelled descriptors for the tests and benchmarks of this stage,
// until real segments are available: clusters shaped like motion patterns —
// each a centre plus a few latent factors of variation (tempo, amplitude,
// style) mapped into the descriptor space, plus small isotropic noise — of
// varied sizes, and optionally uniformly scattered outliers.
//
// Deterministic for a given seed on every platform (own uniform and normal
// draws from std::mt19937_64). Generated in code: no data files ship.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace motiondb::pattern {

struct SyntheticSpec {
  uint32_t points = 1000;
  int dim = 32;
  int clusters = 20;
  // Cluster sizes follow weight(rank) = rank^-size_skew (1: Zipf-like).
  double size_skew = 0.7;
  int latent_factors = 3;       // intrinsic dimension of a cluster
  double latent_spread = 0.15;  // std of each latent factor
  double jitter = 0.02;         // std of the isotropic noise per coordinate
  double centre_spread = 1.0;   // std of the cluster centres per coordinate
  double outlier_fraction = 0.0;
  uint64_t seed = 1;
};

struct SyntheticData {
  Eigen::MatrixXf points;       // spec.points x spec.dim, rows shuffled
  std::vector<int32_t> labels;  // cluster of each row; -1 for outliers
};

SyntheticData MakeSyntheticClusters(const SyntheticSpec& spec);

}  // namespace motiondb::pattern
