// The index's records as `motiondb dump` prints them (dump_json.h). Every
// field of a record is printed, so a dump shows all that the index holds.
#include "engine/db/dump_json.h"

#include <array>

namespace motiondb::dump {

using nlohmann::json;

namespace {

std::string_view NodeNameOf(uint8_t node) { return NodeName(static_cast<Node>(node)); }

json PerNode(const std::array<uint32_t, kNodeCount>& values) {
  json out = json::object();
  for (int n = 0; n < kNodeCount; ++n) out[std::string(NodeName(static_cast<Node>(n)))] = values[n];
  return out;
}

json ShortestFloats(const auto& values) {
  json out = json::array();
  for (float v : values) out.push_back(ShortestAsDouble(v));
  return out;
}

// Frame by frame, the leaves' columns side by side: the stored layout
// (FORMAT.md CoarseFeaturesRecord).
json CoarseJson(const features::SequenceFeatures& f) {
  json rows = json::array();
  for (uint32_t r = 0; r < f.frames; ++r) {
    json row = json::array();
    for (const Eigen::MatrixXf& leaf : f.leaf)
      for (Eigen::Index c = 0; c < leaf.cols(); ++c) row.push_back(ShortestAsDouble(leaf(r, c)));
    rows.push_back(std::move(row));
  }
  return {{"fps", f.fps}, {"frames", f.frames}, {"source_fps", f.source_fps},
          {"source_frames", f.source_frames}, {"values", rows}};
}

}  // namespace

json IndexMetaJson(const index::IndexMeta& m) {
  return {{"table", "meta"}, {"key", format::kIndexMetaKey}, {"generation", m.generation},
          {"params", TagsJson(index::ParamsToTags(m.params))},  // holds every node's diameters too
          {"pattern_count", PerNode(m.pattern_count)}};
}

json SequenceIndexJson(const index::SequenceIndex& s) {
  json j = {{"table", "segments"}, {"sequence", s.sequence_id}, {"landmarks", s.landmarks},
            {"analysis_frames", s.analysis_frames}};
  if (s.has_coarse) j["coarse"] = CoarseJson(s.coarse);
  return j;
}

json SignatureJson(uint64_t sequence_id, const features::SequenceSignature& s) {
  json shape = json::array();
  for (Eigen::Index r = 0; r < s.shape.rows(); ++r) shape.push_back(ShortestFloats(s.shape.row(r)));
  const features::TravelSignature& t = s.travel;
  return {{"table", "signatures"}, {"sequence", sequence_id}, {"frames", s.frames},
          {"leaf_ms", ShortestFloats(s.leaf_ms)},
          {"travel", ShortestFloats(std::array<float, 6>{t.gait, t.stepping, t.moving, t.forward, t.left, t.turn})},
          {"shape", shape}};
}

json SummaryBlockJson(const index::SummaryBlock& b) {
  json rows = json::array();
  for (const index::SummaryRow& r : b.rows) {
    const features::SignatureSummary& s = r.summary;
    const features::TravelSignature& t = s.travel;
    rows.push_back({{"sequence", r.sequence_id}, {"source_frames", r.source_frames}, {"frames", s.frames},
                    {"leaf_pyramid", ShortestFloats(s.leaf_pyramid)}, {"leaf_ms", ShortestFloats(s.leaf_ms)},
                    {"travel", ShortestFloats(std::array<float, 6>{t.gait, t.stepping, t.moving, t.forward, t.left, t.turn})}});
  }
  return {{"table", "summaries"}, {"block", b.block}, {"rows", rows}};
}

json PatternJson(const index::PatternRow& p) {
  return {{"table", "patterns"}, {"node", NodeNameOf(p.node)}, {"id", p.id}, {"count", p.count},
          {"radius", ShortestAsDouble(p.radius)}, {"representative", ShortestFloats(p.representative)}};
}

json PatternListJson(const index::PatternList& l) {
  return {{"table", "pattern_lists"}, {"sequence", l.sequence_id}, {"node", NodeNameOf(l.node)},
          {"patterns", l.patterns}, {"begins", l.begins}, {"ends", l.ends}, {"cuts", l.cuts}};
}

json PostingJson(const format::PostingChunkKeyParts& key, const std::vector<index::PostingEntry>& entries) {
  json e = json::array();
  for (const index::PostingEntry& p : entries) e.push_back({p.sequence_id, p.position});
  return {{"table", "postings"}, {"node", NodeNameOf(key.node)}, {"pattern", key.pattern}, {"entries", e}};
}

}  // namespace motiondb::dump
