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
  // The feature definition the index was computed from (features.h's
  // kFeaturesVersion when built by this motiondb).
  uint32_t features_version = 0;
};

// Exact QT's cost grows faster than linearly in a node's segment count, and
// most where segments crowd within one diameter of each other (a part that
// barely moves: the head, the trunk). Measured one QT run per node on one
// thread of the 2-core machine (`qt_bench --points`, descriptors exported by
// segment_export):
//   real, bandai + CMU (391 captures): head 4,190 segments 12 s, left_foot
//     4,596 segments 8 s; bandai dataset-2's ~2,000 per node ~0.5 s;
//   synthetic (`motiondb synth --count 3000`), head: 2,000 0.7 s, 3,000 21 s,
//     4,000 73 s, 8,192 445 s; trunk 8,192: 145 s.
// Above the limit a build samples (builder.h). What sampling costs, measured
// with re-ranking as the default ranking (`index build --exact-limit L`, then
// `eval`):
//   bandai dataset-2 (~2,000 segments per node): limits 4,096 / 2,048 / 1,024
//     give re-ranked mAP 0.789 / 0.789 / 0.788 and cross-style 0.806 / 0.807
//     / 0.806; KMP alone 0.540 / 0.540 / 0.507; clustering 12.2 / 11.2 /
//     2.9 s;
//   synthetic, 700 captures (~10,800 segments per node): clustering 119 /
//     17.8 / 3.0 s, re-ranked mAP 0.857 / 0.875 / 0.890 (every 5th capture
//     queried), KMP alone 0.794 / 0.803 / 0.816: on crowded nodes exact QT
//     makes a few huge patterns that tell little apart, and joining within
//     half a diameter makes finer ones.
// 2,048 keeps the worst case (a crowded node) near a second, where 4,096
// took over a minute, without costing retrieval on either set, and leaves a
// collection the size of bandai dataset-2 clustered exactly (35,764 of its
// 36,616 segments). It was 4,096 until re-ranking became the default.
inline constexpr uint32_t kDefaultQtExactLimit = 2048;
// The limit of an index whose metadata has no qt.exact_limit (written before
// the key existed): FORMAT.md fixes it at the default of that time.
inline constexpr uint32_t kUnrecordedQtExactLimit = 8192;
// The feature version of an index whose metadata has none (written before the
// key existed).
inline constexpr uint32_t kUnrecordedFeaturesVersion = 1;

// NotSupported, asking for a rebuild, unless the index was computed from this
// motiondb's features: comparing stored patterns and features with features of
// another definition would rank by the difference between the definitions.
Status CheckFeaturesVersion(const IndexParams& params);

// The defaults (see params.cc for how each was chosen).
IndexParams DefaultIndexParams();

// `params` with every node's diameters derived from `angle_degrees`.
IndexParams WithPatternAngle(IndexParams params, double angle_degrees);

// As key/value pairs (IndexMetaRecord.params) and back.
Tags ParamsToTags(const IndexParams& params);
Status ParamsFromTags(const Tags& tags, IndexParams* out);

}  // namespace motiondb::index
