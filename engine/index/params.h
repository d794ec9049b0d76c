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
  // (builder.h). See kDefaultQtExactLimit (motiondb/options.h) and below.
  uint32_t qt_exact_limit = 0;
  // The feature definition the index was computed from (features.h's
  // kFeaturesVersion when built by this motiondb).
  uint32_t features_version = 0;
  // The layout of the index's records (kIndexLayoutVersion when written by
  // this motiondb).
  uint32_t layout_version = 0;
};

// The layout of the index's records, the one version number of it
// (FORMAT.md, "Index"): 1, a pattern's posting whole under its pattern key
// and no re-ranking features in the sequence records; 2 (since the key
// "layout.version" was recorded), chunked postings and every sequence record
// holding its coarse features; 3, the same records in either of two slots of
// the index tables, the one meta/index_slot names (written by builds in
// bounded transactions), so a motiondb that knows only slot 0 refuses it.
// Layout 2 is layout 3 in slot 0 and is read as it is. Bump it with any
// change to how an index record is laid out or what it must hold;
// CheckIndexLayout is where it is checked.
inline constexpr uint32_t kIndexLayoutVersion = 3;
inline constexpr uint32_t kIndexLayoutSlotZeroOnly = 2;

// How kDefaultQtExactLimit (motiondb/options.h) was chosen. Exact QT's
// threshold graph holds every pair of a node's segments within one
// diameter, so where segments crowd (a part that barely moves: the head, the
// trunk) its time and memory grow as the square of the segment count. With
// the paper's QT rule (qt_cluster.h; since commit 5e7ee43), one thread of the
// 2-core machine (`qt_bench --points`, descriptors from segment_export),
// synthetic head segments (`motiondb synth`, 87 % of pairs within the
// diameter): 2,000 0.51 s, 4,000 2.8 s, 10,772 17.7 s and 790 MB for its 101 M
// edges. On 700 synthetic captures (~10,800 segments per node, `index build
// --exact-limit L`, then `eval --every 5`): limit 2,048 builds in 31 s at
// 102 MB peak with re-ranked mAP 0.894; every node whole (16,384) in 167 s at
// 926 MB with 0.893. So the limit buys time and memory at no cost to
// retrieval, and 2,048 keeps a collection the size of bandai dataset-2
// clustered exactly (35,764 of its 36,616 segments).
//
// Earlier, with the least-diameter growth (cubic on crowded nodes), the same
// measurements chose the limit: synthetic head 2,000 0.7 s, 3,000 21 s, 4,000
// 73 s, 8,192 445 s; bandai dataset-2 limits 4,096 / 2,048 / 1,024 gave
// re-ranked mAP 0.789 / 0.789 / 0.788 and KMP alone 0.540 / 0.540 / 0.507;
// 700 synthetic captures 0.857 / 0.875 / 0.890 (that growth made a few huge
// patterns of a crowded node, which joining within half a diameter split).
// It was 4,096 until re-ranking became the default.

// The limit of an index whose metadata has no qt.exact_limit (written before
// the key existed): FORMAT.md fixes it at the default of that time.
inline constexpr uint32_t kUnrecordedQtExactLimit = 8192;
// The feature version of an index whose metadata has none (written before the
// key existed).
inline constexpr uint32_t kUnrecordedFeaturesVersion = 1;

// NotSupported, asking for a rebuild, unless the index's records are of this
// motiondb's layout: the check every reader of index records makes first
// (verify, dump, remove), instead of guessing a layout from a record.
Status CheckIndexLayout(const IndexParams& params);
// CheckIndexLayout, and NotSupported, asking for a rebuild, unless the index
// was computed from this motiondb's features too: comparing stored patterns
// and features with features of another definition would rank by the
// difference between the definitions. Queries and indexing ingests check it.
Status CheckIndexVersion(const IndexParams& params);

// The defaults (see params.cc for how each was chosen).
IndexParams DefaultIndexParams();

// `params` with every node's diameters derived from `angle_degrees`.
IndexParams WithPatternAngle(IndexParams params, double angle_degrees);

// As key/value pairs (IndexMetaRecord.params) and back.
Tags ParamsToTags(const IndexParams& params);
Status ParamsFromTags(const Tags& tags, IndexParams* out);

}  // namespace motiondb::index
