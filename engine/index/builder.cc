#include "engine/index/builder.h"

#include <chrono>
#include <map>

#include "engine/body/body_map.h"
#include "engine/index/analysis.h"
#include "engine/index/index_records.h"
#include "engine/index/index_store.h"
#include "engine/pattern/qt_cluster.h"
#include "engine/store/catalog.h"
#include "format/keys.h"

namespace motiondb::index {

namespace {

using Clock = std::chrono::steady_clock;
using store::Table;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Analysed {
  uint64_t id;
  std::array<int, body::kLandmarkCount> landmarks;
  uint32_t analysis_frames;
  std::array<NodeSegments, kNodeCount> nodes;
};

// Everything the write transaction needs, computed on a snapshot.
struct Plan {
  std::vector<uint64_t> ids;  // every stored sequence, indexed or skipped
  std::vector<Analysed> sequences;
  std::vector<pattern::PatternLibrary> libraries = EmptyLibraries();
  // Per node, the pattern of every segment, in (sequence, segment) order.
  std::array<std::vector<uint32_t>, kNodeCount> assignment;
};

Status AnalyseAll(store::Env& env, const IndexParams& params, const BuildProgress& progress, Plan* plan,
                  BuildReport* report) {
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(env.BeginRead(&txn));
  std::vector<store::SequenceRow> rows;
  MOTIONDB_RETURN_IF_ERROR(store::ListSequences(*txn, &rows));
  for (size_t i = 0; i < rows.size(); ++i) {
    const SequenceInfo& info = rows[i].info;
    plan->ids.push_back(info.id);
    Motion motion;
    MOTIONDB_RETURN_IF_ERROR(store::LoadMotion(*txn, rows[i], 0, info.frame_count, &motion));
    // The landmarks chosen at ingest (perhaps by a mapping file); captures from
    // before they were stored are mapped by the built-in rules.
    body::BodyMap map;
    SequenceAnalysis analysis;
    Status s;
    if (rows[i].landmarks.size() == body::kLandmarkCount) {
      std::array<int, body::kLandmarkCount> lm;
      std::copy(rows[i].landmarks.begin(), rows[i].landmarks.end(), lm.begin());
      map = MapFromLandmarks(lm);
    } else {
      s = body::MapSkeleton(motion.skeleton, nullptr, &map);
    }
    if (s.ok()) s = AnalyzeMotion(motion, map, params, AllNodes(), &analysis);
    if (!s.ok()) {
      report->skipped.push_back(info.name + ": " + s.message());
    } else {
      plan->sequences.push_back({info.id, map.landmarks, analysis.features.frames, std::move(analysis.nodes)});
    }
    if (progress) progress(i + 1, rows.size(), "analyse");
  }
  return Status::OK();
}

Status ClusterAll(const IndexParams& params, const BuildProgress& progress, Plan* plan) {
  for (int n = 0; n < kNodeCount; ++n) {
    Eigen::Index rows = 0, dim = 0;
    for (const Analysed& a : plan->sequences) {
      rows += a.nodes[n].descriptors.rows();
      if (a.nodes[n].descriptors.rows()) dim = a.nodes[n].descriptors.cols();
    }
    Eigen::MatrixXf points(rows, std::max<Eigen::Index>(dim, 1));
    Eigen::Index r = 0;
    for (const Analysed& a : plan->sequences)
      for (Eigen::Index i = 0; i < a.nodes[n].descriptors.rows(); ++i) points.row(r++) = a.nodes[n].descriptors.row(i);
    std::vector<pattern::Cluster> clusters;
    MOTIONDB_RETURN_IF_ERROR(
        pattern::QtPatterns(points, params.max_diameter[n], params.merge_diameter[n], &clusters));
    MOTIONDB_RETURN_IF_ERROR(pattern::PatternLibrary::FromClusters(points, clusters, &plan->libraries[n]));
    plan->assignment[n].assign(static_cast<size_t>(rows), 0);
    for (uint32_t c = 0; c < clusters.size(); ++c)
      for (uint32_t m : clusters[c].members) plan->assignment[n][m] = c;
    if (progress) progress(static_cast<size_t>(n + 1), kNodeCount, "cluster");
  }
  return Status::OK();
}

Status ClearIndex(store::WriteTxn& txn) {
  for (Table t : {Table::kSegments, Table::kPatterns, Table::kPatternLists, Table::kPostings})
    MOTIONDB_RETURN_IF_ERROR(txn.Clear(t));
  Status s = txn.Delete(Table::kMeta, format::kIndexMetaKey);
  return s.IsNotFound() ? Status::OK() : s;
}

// The sequences stored now are exactly those the plan analysed.
Status SameSequences(const store::Txn& txn, const Plan& plan, bool* same) {
  std::vector<store::SequenceRow> rows;
  MOTIONDB_RETURN_IF_ERROR(store::ListSequences(txn, &rows));
  *same = rows.size() == plan.ids.size();
  for (size_t i = 0; *same && i < rows.size(); ++i) *same = rows[i].info.id == plan.ids[i];
  return Status::OK();
}

Status WriteAll(store::WriteTxn& txn, const IndexParams& params, const Plan& plan, bool* same) {
  MOTIONDB_RETURN_IF_ERROR(SameSequences(txn, plan, same));
  if (!*same) return Status::OK();
  IndexMeta old;
  bool had_index = false;
  MOTIONDB_RETURN_IF_ERROR(LoadIndexMeta(txn, &old, &had_index));
  MOTIONDB_RETURN_IF_ERROR(ClearIndex(txn));
  IndexMeta meta;
  meta.generation = (had_index ? old.generation : 0) + 1;
  meta.params = params;
  std::map<std::pair<int, uint32_t>, std::vector<PostingEntry>> postings;
  std::array<size_t, kNodeCount> cursor{};
  for (const Analysed& a : plan.sequences) {
    const std::string key = format::IdKey(a.id);
    SequenceIndex si{a.id, a.landmarks, a.analysis_frames};
    MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kSegments, key, EncodeSequenceIndex(si, key)));
    for (int n = 0; n < kNodeCount; ++n) {
      const NodeSegments& segs = a.nodes[n];
      PatternList list{a.id, static_cast<uint8_t>(n), {}, segs.begins, segs.ends, segs.cuts};
      for (size_t i = 0; i < segs.size(); ++i) {
        const uint32_t p = plan.assignment[n][cursor[n]++];
        list.patterns.push_back(p);
        postings[{n, p}].push_back({a.id, static_cast<uint32_t>(i)});
      }
      const std::string list_key = format::PatternListKey(a.id, list.node);
      MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kPatternLists, list_key, EncodePatternList(list, list_key)));
    }
  }
  for (int n = 0; n < kNodeCount; ++n) {
    const pattern::PatternLibrary& lib = plan.libraries[n];
    meta.pattern_count[n] = lib.size();
    for (uint32_t id = 0; id < lib.size(); ++id) {
      PatternRow row{static_cast<uint8_t>(n), id, lib.pattern(id).count, lib.pattern(id).radius,
                     lib.pattern(id).representative};
      const std::string key = format::PatternKey(row.node, id);
      MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kPatterns, key, EncodePattern(row, key)));
    }
  }
  for (const auto& [np, entries] : postings) {
    const std::string key = format::PatternKey(static_cast<uint8_t>(np.first), np.second);
    MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kPostings, key,
                                     EncodePosting(static_cast<uint8_t>(np.first), np.second, entries, key)));
  }
  return txn.Put(Table::kMeta, format::kIndexMetaKey, EncodeIndexMeta(meta));
}

}  // namespace

Status BuildIndex(store::Env& env, const IndexParams& params, const BuildProgress& progress,
                  BuildReport* report) {
  constexpr int kAttempts = 3;  // ingests racing a build are rare; each retry sees them
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    *report = BuildReport();
    Plan plan;
    auto t0 = Clock::now();
    MOTIONDB_RETURN_IF_ERROR(AnalyseAll(env, params, progress, &plan, report));
    report->analysis_seconds = Since(t0);
    t0 = Clock::now();
    MOTIONDB_RETURN_IF_ERROR(ClusterAll(params, progress, &plan));
    report->clustering_seconds = Since(t0);
    t0 = Clock::now();
    bool same = false;
    MOTIONDB_RETURN_IF_ERROR(env.Write([&](store::WriteTxn& txn) { return WriteAll(txn, params, plan, &same); }));
    report->write_seconds = Since(t0);
    if (!same) continue;
    report->sequences = plan.sequences.size();
    for (int n = 0; n < kNodeCount; ++n) {
      report->segments += plan.assignment[n].size();
      report->patterns += plan.libraries[n].size();
    }
    if (progress) progress(1, 1, "write");
    return Status::OK();
  }
  return Status::IOError("index build: captures kept changing during the build; try again");
}

}  // namespace motiondb::index
