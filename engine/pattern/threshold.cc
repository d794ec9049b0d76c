#include "engine/pattern/threshold.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "engine/pattern/point_set.h"
#include "engine/pattern/ball_tree.h"

namespace motiondb::pattern {

float DefaultMaxDiameter(int frame_dim, double angle_degrees) {
  const double vectors = std::max(1.0, frame_dim / 3.0);
  const double chord = 2.0 * std::sin(angle_degrees * std::numbers::pi / 360.0);
  return static_cast<float>(std::sqrt(vectors) * chord);
}

Status EstimateMaxDiameter(const Eigen::MatrixXf& descriptors, float* max_diameter,
                           double quantile, double factor) {
  if (descriptors.rows() < 2) {
    return Status::InvalidArgument("estimate diameter: need at least 2 descriptors");
  }
  if (!(quantile >= 0.0 && quantile <= 1.0) || !(factor > 0.0)) {
    return Status::InvalidArgument("estimate diameter: quantile must be in [0, 1], factor > 0");
  }
  if (!descriptors.allFinite()) {
    return Status::InvalidArgument("estimate diameter: non-finite descriptor coordinate");
  }
  const PointSet points(descriptors);
  const BallTree tree(points, points.size());
  std::vector<float> nearest(points.size());
  for (uint32_t p = 0; p < points.size(); ++p) {
    uint32_t best = std::numeric_limits<uint32_t>::max();
    float best_d2 = 0.0f;
    tree.Nearest(points.row(p), p, &best, &best_d2);
    nearest[p] = std::sqrt(best_d2);
  }
  const size_t k = static_cast<size_t>(std::lround(quantile * (nearest.size() - 1)));
  std::nth_element(nearest.begin(), nearest.begin() + k, nearest.end());
  *max_diameter = static_cast<float>(factor * nearest[k]);
  return Status::OK();
}

}  // namespace motiondb::pattern
