// Frame features: the body-relative quantities of every source frame, before
// resampling — 18 unit segment directions in their body frames (the table in
// frame_features.cc, in leaf order), and the pelvis position, heading angle and
// height that root travel is derived from after resampling (features.cc).
//
// Also the per-sequence measurements these need: the world's up axis, the leg
// length and the floor height.
//
// Pure functions over BodyPoints; no failure modes (degenerate directions keep
// the previous frame's value).
#pragma once

#include <Eigen/Core>

#include "engine/features/body_points.h"
#include "engine/features/resample.h"

namespace motiondb::features {

inline constexpr int kDirectionCount = 18;
// Columns of a frame row after the 3 * kDirectionCount direction columns.
inline constexpr int kRowPelvisCol = 3 * kDirectionCount;  // world x, y, z
inline constexpr int kRowHeadingCol = kRowPelvisCol + 3;   // radians, unwrapped
inline constexpr int kRowHeightCol = kRowHeadingCol + 1;   // leg lengths above the floor
inline constexpr int kRowCols = kRowHeightCol + 1;

struct BodyMeasure {
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  // Horizontal world axes with e2 = up x e1: heading = atan2(f.e2, f.e1).
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d e2 = Eigen::Vector3d::UnitX();
  double leg_length = 1.0;  // hip->knee->ankle, mean of both sides and all frames
  double floor = 0.0;       // height of the floor along `up`
};

// REQUIRES: points.frames() >= 1.
BodyMeasure MeasureBody(const BodyPoints& points);

// One row per source frame, kRowCols columns.
RowMatrix FrameRows(const BodyPoints& points, const BodyMeasure& measure);

// The forward and left axes of a heading angle (see BodyMeasure).
Eigen::Vector3d HeadingForward(const BodyMeasure& m, double heading);
Eigen::Vector3d HeadingLeft(const BodyMeasure& m, double heading);

}  // namespace motiondb::features
