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
};

// The defaults (see params.cc for how each was chosen).
IndexParams DefaultIndexParams();

// `params` with every node's diameters derived from `angle_degrees`.
IndexParams WithPatternAngle(IndexParams params, double angle_degrees);

// As key/value pairs (IndexMetaRecord.params) and back.
Tags ParamsToTags(const IndexParams& params);
Status ParamsFromTags(const Tags& tags, IndexParams* out);

}  // namespace motiondb::index
