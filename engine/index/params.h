// The parameters an index is built with, stored in its meta record so every
// later ingest and query segments and matches exactly as the build did.
#pragma once

#include <array>

#include "engine/segment/segment.h"
#include "motiondb/motion.h"
#include "motiondb/options.h"
#include "motiondb/status.h"

namespace motiondb::index {

struct IndexParams {
  segment::SegmentOptions segment;        // fps = the features' analysis rate
  // QT diameter and incremental join distance per node (index = Node value).
  std::array<float, kNodeCount> max_diameter{};
  std::array<float, kNodeCount> merge_diameter{};
  std::array<float, kNodeCount> join_distance{};
  // One QT run of a build clusters at most this many segments of a node: a
  // fair sample of the captures when there are more, after which the other
  // segments join patterns as at ingest or are clustered in further rounds
  // (builder.h). See kDefaultQtExactLimit.
  uint32_t qt_exact_limit = 0;
};

// Exact QT's cost grows faster than linearly in a node's segment count, and
// most on near-duplicate data, where every segment is within the diameter of
// most others: measured on the 2-core machine, 6,100 near-identical synthetic
// segments of a node took ~10 s (scale_bench, 1,000 captures) and 8,192 took
// ~23 s (3,000 captures), while bandai's ~1,750 real segments per node take
// ~0.5 s. 8,192 keeps the worst case under half a minute per node and run, and
// is above every real dataset we hold (bandai: 1,750 per node), so indexes of
// real collections of that size are pure QT.
inline constexpr uint32_t kDefaultQtExactLimit = 8192;

// The defaults (see params.cc for how each was chosen).
IndexParams DefaultIndexParams();

// `params` with every node's diameters derived from `angle_degrees`.
IndexParams WithPatternAngle(IndexParams params, double angle_degrees);

// As key/value pairs (IndexMetaRecord.params) and back.
Tags ParamsToTags(const IndexParams& params);
Status ParamsFromTags(const Tags& tags, IndexParams* out);

}  // namespace motiondb::index
