#include "engine/index/params.h"

#include <charconv>
#include <string>

#include "engine/features/features.h"
#include "engine/index/index_records.h"
#include "engine/pattern/pattern_library.h"
#include "engine/pattern/threshold.h"

namespace motiondb::index {

IndexParams WithPatternAngle(IndexParams p, double angle_degrees) {
  const float diameter = pattern::DefaultMaxDiameter(3, angle_degrees);
  for (int n = 0; n < kNodeCount; ++n) {
    p.max_diameter[n] = diameter;
    p.merge_diameter[n] = pattern::DefaultMergeDiameter(diameter);
    p.join_distance[n] = pattern::DefaultJoinDistance(diameter);
  }
  return p;
}

IndexParams DefaultIndexParams() {
  IndexParams p;
  p.segment.fps = features::kAnalysisFps;
  p.qt_exact_limit = kDefaultQtExactLimit;
  p.features_version = features::kFeaturesVersion;
  p.layout_version = kIndexLayoutVersion;
  // Every node's per-frame feature has unit scale: each leaf's terms are unit
  // vectors weighted 1/sqrt(terms) and an inner node divides its leaves by
  // sqrt(leaves) (features.h). So one chord serves all nodes: the threshold of
  // a single unit direction turned by kDefaultPatternAngleDegrees
  // (motiondb/options.h), which applied to the whole normalised vector means
  // "every bone of the part turned by that angle through the whole segment".
  return WithPatternAngle(p, kDefaultPatternAngleDegrees);
}

namespace {

std::string Num(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool ParseNum(const std::string& s, double* v) {
  auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// `v`, parsed from `text`, as a uint32 count >= 1, or Corruption.
Status PositiveCount(const std::string& key, const std::string& text, double v, uint32_t* out) {
  if (!(v >= 1 && v <= 4294967295.0 && v == static_cast<uint32_t>(v)))
    return Status::Corruption("index parameter " + key + " = '" + text + "'");
  *out = static_cast<uint32_t>(v);
  return Status::OK();
}

}  // namespace

Tags ParamsToTags(const IndexParams& p) {
  Tags t = {{"segment.fps", Num(p.segment.fps)},
            {"segment.neighbors", Num(p.segment.neighbors)},
            {"segment.dims", Num(p.segment.dims)},
            {"segment.min_clip_seconds", Num(p.segment.min_clip_seconds)},
            {"segment.max_clip_seconds", Num(p.segment.max_clip_seconds)},
            {"segment.landmark_threshold", Num(p.segment.landmark_threshold)},
            {"segment.landmarks", Num(p.segment.landmarks)},
            {"segment.isomap_stride", Num(p.segment.isomap_stride)},
            {"qt.exact_limit", Num(p.qt_exact_limit)},
            {"features.version", Num(p.features_version)},
            {"layout.version", Num(p.layout_version)}};
  for (int n = 0; n < kNodeCount; ++n) {
    const std::string node(NodeName(static_cast<Node>(n)));
    t.emplace_back("qt.max_diameter." + node, Num(p.max_diameter[n]));
    t.emplace_back("qt.merge_diameter." + node, Num(p.merge_diameter[n]));
    t.emplace_back("qt.join_distance." + node, Num(p.join_distance[n]));
  }
  return t;
}

Status ParamsFromTags(const Tags& tags, IndexParams* out) {
  IndexParams p = DefaultIndexParams();
  p.qt_exact_limit = kUnrecordedQtExactLimit;  // unless the tags say otherwise
  p.features_version = kUnrecordedFeaturesVersion;
  p.layout_version = 0;  // unrecorded, decided below
  p.segment.isomap_stride = 1;  // before the key existed, ISOMAP embedded every frame
  for (const auto& [key, text] : tags) {
    double v = 0;
    if (!ParseNum(text, &v)) return Status::Corruption("index parameter " + key + " = '" + text + "'");
    if (key == "segment.fps") p.segment.fps = v;
    else if (key == "segment.neighbors") p.segment.neighbors = static_cast<int>(v);
    else if (key == "segment.dims") p.segment.dims = static_cast<int>(v);
    else if (key == "segment.min_clip_seconds") p.segment.min_clip_seconds = v;
    else if (key == "segment.max_clip_seconds") p.segment.max_clip_seconds = v;
    else if (key == "segment.landmark_threshold") p.segment.landmark_threshold = static_cast<uint32_t>(v);
    else if (key == "segment.landmarks") p.segment.landmarks = static_cast<uint32_t>(v);
    else if (key == "segment.isomap_stride") MOTIONDB_RETURN_IF_ERROR(PositiveCount(key, text, v, &p.segment.isomap_stride));
    else if (key == "qt.exact_limit") MOTIONDB_RETURN_IF_ERROR(PositiveCount(key, text, v, &p.qt_exact_limit));
    else if (key == "features.version") MOTIONDB_RETURN_IF_ERROR(PositiveCount(key, text, v, &p.features_version));
    else if (key == "layout.version") MOTIONDB_RETURN_IF_ERROR(PositiveCount(key, text, v, &p.layout_version));
    else {
      bool known = false;
      for (int n = 0; n < kNodeCount && !known; ++n) {
        const std::string node(NodeName(static_cast<Node>(n)));
        if (key == "qt.max_diameter." + node) p.max_diameter[n] = static_cast<float>(v), known = true;
        if (key == "qt.merge_diameter." + node) p.merge_diameter[n] = static_cast<float>(v), known = true;
        if (key == "qt.join_distance." + node) p.join_distance[n] = static_cast<float>(v), known = true;
      }
      if (!known) return Status::NotSupported("unknown index parameter " + key);
    }
  }
  // Before the key existed: every index with features version 2 was written
  // in layout 2 (both predate it); one without could be of either, so it is
  // taken for the oldest and rebuilt.
  if (p.layout_version == 0) p.layout_version = p.features_version >= 2 ? 2 : 1;
  MOTIONDB_RETURN_IF_ERROR(segment::ValidateOptions(p.segment));
  *out = p;
  return Status::OK();
}

Status CheckIndexLayout(const IndexParams& params) {
  if (params.layout_version == kIndexLayoutVersion || params.layout_version == kIndexLayoutSlotZeroOnly)
    return Status::OK();
  return Status::NotSupported("the index was written in layout " + std::to_string(params.layout_version) +
                              ", this motiondb reads layout " + std::to_string(kIndexLayoutVersion) + "; " +
                              std::string(kRebuildIndex));
}

Status CheckIndexVersion(const IndexParams& params) {
  MOTIONDB_RETURN_IF_ERROR(CheckIndexLayout(params));
  if (params.features_version == features::kFeaturesVersion) return Status::OK();
  return Status::NotSupported("the index was computed from features of version " +
                              std::to_string(params.features_version) + ", this motiondb computes version " +
                              std::to_string(features::kFeaturesVersion) + "; " + std::string(kRebuildIndex));
}

}  // namespace motiondb::index
