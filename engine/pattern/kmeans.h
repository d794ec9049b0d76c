// k-means (k-means++ seeding, Lloyd iterations) and clustering accuracy: the
// baseline and the measure of the paper's Table 1 (QT 97.4 %, k-means 94.7 %).
//
// Both are deterministic: the seeding draws from a std::mt19937_64 with the given
// seed (its output is fixed by the standard) mapped to [0, 1) by hand, not
// through the library's distributions, which are implementation-defined.
// Errors: InvalidArgument for k outside [1, n] or non-finite points.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "motiondb/status.h"

namespace motiondb::pattern {

struct KMeansResult {
  std::vector<uint32_t> assignment;  // cluster of each row
  Eigen::MatrixXf centers;           // k x dim
  int iterations = 0;                // Lloyd iterations run
};

// Lloyd stops when no assignment changes; the cap bounds the run time (on
// separated data it converges in tens of iterations).
inline constexpr int kKMeansMaxIterations = 100;

Status KMeans(const Eigen::MatrixXf& points, int k, uint64_t seed, KMeansResult* out,
              int max_iterations = kKMeansMaxIterations);

// Fraction of points whose cluster's majority label is their own label (rewards
// over-splitting: every singleton is pure).
double Purity(const std::vector<int32_t>& labels, const std::vector<uint32_t>& assignment);

// Fraction of points correctly clustered under the best one-to-one matching of
// clusters to labels (Hungarian method); points of unmatched clusters count as
// wrong, so over- and under-splitting are both penalised. REQUIRES: equal sizes.
double MatchedAccuracy(const std::vector<int32_t>& labels,
                       const std::vector<uint32_t>& assignment);

}  // namespace motiondb::pattern
