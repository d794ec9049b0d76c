#include "engine/index/builder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <thread>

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

// One stored capture, loaded and mapped, waiting for its analysis.
struct Loaded {
  uint64_t id;
  std::string name;
  Motion motion;
  body::BodyMap map;
  Status status;  // of the mapping; not OK: skipped
};

Status LoadOne(const store::Txn& txn, const store::SequenceRow& row, Loaded* out) {
  const SequenceInfo& info = row.info;
  out->id = info.id;
  out->name = info.name;
  MOTIONDB_RETURN_IF_ERROR(store::LoadMotion(txn, row, 0, info.frame_count, &out->motion));
  // The landmarks chosen at ingest (perhaps by a mapping file); captures from
  // before they were stored are mapped by the built-in rules.
  if (row.landmarks.size() == body::kLandmarkCount) {
    std::array<int, body::kLandmarkCount> lm;
    std::copy(row.landmarks.begin(), row.landmarks.end(), lm.begin());
    out->map = MapFromLandmarks(lm);
  } else {
    out->status = body::MapSkeleton(out->motion.skeleton, nullptr, &out->map);
  }
  return Status::OK();
}

// Features and segmentation of every stored capture. Captures are read from the
// snapshot in batches (so memory holds one batch of motions, not the database)
// and each batch is analysed on all cores; results keep the stored order, so the
// plan does not depend on the thread count.
Status AnalyseAll(store::Env& env, const IndexParams& params, const BuildProgress& progress, Plan* plan,
                  BuildReport* report) {
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(env.BeginRead(&txn));
  std::vector<store::SequenceRow> rows;
  MOTIONDB_RETURN_IF_ERROR(store::ListSequences(*txn, &rows));
  const size_t threads = std::max(1u, std::thread::hardware_concurrency());
  // 8 captures per thread keep every core busy to the end of a batch while a
  // batch of motions stays a few MB.
  const size_t batch = 8 * threads;
  for (size_t first = 0; first < rows.size(); first += batch) {
    const size_t count = std::min(batch, rows.size() - first);
    std::vector<Loaded> loaded(count);
    for (size_t i = 0; i < count; ++i) MOTIONDB_RETURN_IF_ERROR(LoadOne(*txn, rows[first + i], &loaded[i]));
    std::vector<SequenceAnalysis> analyses(count);
    std::atomic<size_t> next{0};
    auto work = [&] {
      for (size_t i; (i = next.fetch_add(1)) < count;) {
        if (loaded[i].status.ok()) {
          loaded[i].status = AnalyzeMotion(loaded[i].motion, loaded[i].map, params, AllNodes(), &analyses[i]);
        }
      }
    };
    std::vector<std::thread> workers;
    for (size_t t = 1; t < std::min(threads, count); ++t) workers.emplace_back(work);
    work();
    for (std::thread& w : workers) w.join();
    for (size_t i = 0; i < count; ++i) {
      plan->ids.push_back(loaded[i].id);
      if (!loaded[i].status.ok()) {
        report->skipped.push_back(loaded[i].name + ": " + loaded[i].status.message());
      } else {
        plan->sequences.push_back({loaded[i].id, loaded[i].map.landmarks, analyses[i].features.frames,
                                   std::move(analyses[i].nodes)});
      }
    }
    if (progress) progress(first + count, rows.size(), "analyse");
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
