// Pieces shared by the brute-force and the fast QT (not part of the stage API).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/pattern/point_set.h"
#include "engine/pattern/qt_cluster.h"
#include "motiondb/status.h"

namespace motiondb::pattern::internal {

// InvalidArgument unless the diameter and every coordinate are finite and the
// diameter is >= 0.
Status CheckQtInput(const Eigen::MatrixXf& points, float max_diameter);

// The squared threshold both implementations compare against.
inline float SquaredThreshold(float max_diameter) { return max_diameter * max_diameter; }

// Fills representative and radius of a cluster whose members are set (sorted).
void SetMedoid(const PointSet& points, Cluster* cluster);

// The worker count for `options`.
int ThreadCount(const QtOptions& options);

}  // namespace motiondb::pattern::internal
