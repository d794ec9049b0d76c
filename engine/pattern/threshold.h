// The QT diameter: a principled default from the feature units, and an optional
// estimate from the data itself. Neither is tuned to any dataset.
//
// Units: a node's per-frame features are unit direction vectors (and velocities
// normalised to the same scale), so a distance between two frames with one
// direction differing by angle theta is the chord 2 sin(theta / 2); a frame of
// `frame_dim` floats holds frame_dim / 3 such vectors. A descriptor distance is
// the RMS over time of those frame distances (descriptor.h).
#pragma once

#include <Eigen/Core>

#include "motiondb/options.h"
#include "motiondb/status.h"

namespace motiondb::pattern {

// kDefaultPatternAngleDegrees (motiondb/options.h) is the largest angle by
// which the directions of two segments of one pattern may differ, RMS over
// time and over the node's vectors. 30 degrees: every member is then within
// about 15 degrees of the representative, the scale of rest-pose and
// marker-placement differences between studios and skeleton conventions — below
// it, one motion captured twice would split; above it, a raised arm and a
// half-raised one would merge.

// The chord for `angle_degrees` applied to all frame_dim / 3 unit vectors of a
// frame: sqrt(frame_dim / 3) * 2 sin(angle / 2). The duration coordinate adds
// to it as a doubling of duration costs 0.5 (descriptor.h). frame_dim >= 1.
float DefaultMaxDiameter(int frame_dim, double angle_degrees = kDefaultPatternAngleDegrees);

// The usual merge diameter for the second QT pass: half the clustering diameter.
// Two clusters whose representatives are closer than D/2 overlap — a point
// within D/2 of both representatives could have joined either — so they are
// one pattern split by the greedy order; their union stays within about 2D.
inline float DefaultMergeDiameter(float max_diameter) { return 0.5f * max_diameter; }

// A diameter from the data: `factor` times the `quantile` of the distances from
// each descriptor to its nearest other descriptor. The nearest-neighbour
// distance measures how densely repetitions of a motion sample its pattern; a
// median ignores the isolated segments in the tail, and a factor 4 lets a
// pattern span a few such spacings on each side of its representative.
// Errors: InvalidArgument for fewer than 2 points, a quantile outside [0, 1], or
// non-finite coordinates.
Status EstimateMaxDiameter(const Eigen::MatrixXf& descriptors, float* max_diameter,
                           double quantile = 0.5, double factor = 4.0);

}  // namespace motiondb::pattern
