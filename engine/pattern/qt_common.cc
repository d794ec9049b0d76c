// Input checks and the medoid, shared by every QT implementation so that they
// agree on representatives and radii too.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

#include "engine/pattern/qt_internal.h"

namespace motiondb::pattern::internal {

Status CheckQtInput(const Eigen::MatrixXf& points, float max_diameter) {
  if (!std::isfinite(max_diameter) || max_diameter < 0.0f) {
    return Status::InvalidArgument("QT clustering: max diameter must be finite and >= 0, got " +
                                   std::to_string(max_diameter));
  }
  if (points.rows() > std::numeric_limits<uint32_t>::max() - 1) {
    return Status::ResourceLimit("QT clustering: more than 2^32-2 points");
  }
  for (Eigen::Index r = 0; r < points.rows(); ++r) {
    if (!points.row(r).allFinite()) {
      return Status::InvalidArgument("QT clustering: point " + std::to_string(r) +
                                     " has a non-finite coordinate");
    }
  }
  return Status::OK();
}

void SetMedoid(const PointSet& points, Cluster* cluster) {
  const std::vector<uint32_t>& m = cluster->members;
  uint32_t best = m.front();
  float best_max = std::numeric_limits<float>::infinity();
  for (uint32_t c : m) {
    float worst = 0.0f;
    // Branch and bound: a candidate is dropped as soon as it is strictly worse
    // than the best so far; equal ones run to the end and lose to the lower index.
    for (uint32_t o : m) {
      worst = std::max(worst, points.SquaredDistance(c, o));
      if (worst > best_max) break;
    }
    if (worst < best_max) best = c, best_max = worst;
  }
  cluster->representative = best;
  cluster->radius = std::sqrt(best_max);
}

int ThreadCount(const QtOptions& options) {
  if (options.threads > 0) return options.threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace motiondb::pattern::internal
