#include "engine/index/builder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iterator>
#include <map>

#include "engine/body/body_map.h"
#include "engine/core/parallel.h"
#include "engine/index/analysis.h"
#include "engine/index/index_records.h"
#include "engine/index/index_store.h"
#include "engine/pattern/qt_cluster.h"
#include "engine/pattern/qt_internal.h"
#include "engine/store/catalog.h"
#include "format/keys.h"

namespace motiondb::index {

namespace {

using Clock = std::chrono::steady_clock;
using store::Table;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Analysed {
  uint64_t id;
  size_t stored;  // position in the stored order of the snapshot it was read from
  std::array<int, body::kLandmarkCount> landmarks;
  std::array<NodeSegments, kNodeCount> nodes;  // descriptors dropped once assigned
  std::array<std::vector<uint32_t>, kNodeCount> patterns;  // per segment
};

// Everything the write transaction needs, computed on a snapshot.
struct Plan {
  std::vector<uint64_t> ids;  // every stored sequence, indexed or skipped
  std::vector<Analysed> sequences;  // in sample order while planning, id order after
  std::vector<pattern::PatternLibrary> libraries = EmptyLibraries();
  // Per node, the sequences (positions in `sequences`) whose segments exact QT
  // clusters: the longest prefix of the sample order within qt_exact_limit.
  // Closed once clustered: captures caught up later join (CatchUp).
  std::array<std::vector<size_t>, kNodeCount> exact;
  bool exact_closed = false;
  std::array<size_t, kNodeCount> exact_segments{};
  std::array<bool, kNodeCount> exact_full{};  // the prefix has ended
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
  out->status = StoredBodyMap(row, out->motion.skeleton, &out->map);
  return Status::OK();
}

// SplitMix64's finaliser: consecutive ids land far apart.
uint64_t MixId(uint64_t x) {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The order captures are analysed and clustered in: the stored order permuted
// by a hash of each id. Exact QT takes a prefix of it when a node has more
// segments than qt_exact_limit, and a prefix of a hash order is a fair sample
// of the collection whatever order it was ingested in (files ingested by name
// are often sorted by content). It depends only on the ids, not on threads.
std::vector<size_t> SampleOrder(const std::vector<store::SequenceRow>& rows) {
  std::vector<std::pair<uint64_t, size_t>> keyed(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) keyed[i] = {MixId(rows[i].info.id), i};
  std::sort(keyed.begin(), keyed.end());
  std::vector<size_t> order(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) order[i] = keyed[i].second;
  return order;
}

// Features and segmentation of the captures rows[order[k]] for k in [first,
// first + count), on all cores, appended to the plan in that order.
Status AnalyseBatch(const store::Txn& txn, const std::vector<store::SequenceRow>& rows,
                    const std::vector<size_t>& order, size_t first, size_t count, const IndexParams& params,
                    Plan* plan, BuildReport* report, AnalysisTimings* timings) {
  segment::StageClock clock(true);
  std::vector<Loaded> loaded(count);
  for (size_t i = 0; i < count; ++i) MOTIONDB_RETURN_IF_ERROR(LoadOne(txn, rows[order[first + i]], &loaded[i]));
  clock.Lap(&report->decode_cpu_seconds);
  std::vector<SequenceAnalysis> analyses(count);
  std::atomic<size_t> next{0};
  const size_t threads = std::min<size_t>(static_cast<size_t>(pattern::internal::ThreadCount({})), count);
  std::vector<AnalysisTimings> spent(threads);
  auto work = [&](size_t worker) {
    for (size_t i; (i = next.fetch_add(1)) < count;) {
      if (loaded[i].status.ok()) {
        loaded[i].status =
            AnalyzeMotion(loaded[i].motion, loaded[i].map, params, AllNodes(), &analyses[i], &spent[worker]);
      }
    }
  };
  if (threads > 0) RunOnThreads(threads, work);
  for (const AnalysisTimings& t : spent) *timings += t;
  for (size_t i = 0; i < count; ++i) {
    if (!loaded[i].status.ok()) {
      report->skipped.push_back(loaded[i].name + ": " + loaded[i].status.message());
      continue;
    }
    Analysed a{loaded[i].id, order[first + i], loaded[i].map.landmarks,
               std::move(analyses[i].nodes), {}};
    const size_t position = plan->sequences.size();
    for (int n = 0; n < kNodeCount && !plan->exact_closed; ++n) {
      // A node's exact set is a prefix of the sample order: the first capture
      // that would pass the limit ends it (the first capture always joins).
      const size_t segments = a.nodes[n].size();
      if (plan->exact_full[n]) continue;
      if (!plan->exact[n].empty() && plan->exact_segments[n] + segments > params.qt_exact_limit) {
        plan->exact_full[n] = true;
        continue;
      }
      plan->exact[n].push_back(position);
      plan->exact_segments[n] += segments;
    }
    plan->sequences.push_back(std::move(a));
  }
  return Status::OK();
}

// Segments of one node that joined no pattern, waiting to be clustered by QT
// together: founding a pattern per leftover, as ingest does, would cut the
// collection into more and smaller patterns than QT (each joins only within
// half a diameter of a representative).
struct Pending {
  std::vector<float> values;                      // one row of dim floats per segment
  std::vector<std::pair<size_t, size_t>> where;  // (position in plan->sequences, segment)
};

// Queues segment `segment` of sequence `position`, with its descriptor.
void AddPending(const Eigen::VectorXf& descriptor, size_t position, size_t segment, Pending* pending) {
  pending->values.insert(pending->values.end(), descriptor.data(), descriptor.data() + descriptor.size());
  pending->where.emplace_back(position, segment);
}

// QT over a node's pending segments (in their arrival order); each cluster
// becomes a new pattern of the node's library.
Status FlushPending(const IndexParams& params, int n, Plan* plan, Pending* pending) {
  if (pending->where.empty()) return Status::OK();
  const Eigen::Index rows = static_cast<Eigen::Index>(pending->where.size());
  const Eigen::Index dim = static_cast<Eigen::Index>(pending->values.size()) / rows;
  const Eigen::MatrixXf points =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(pending->values.data(),
                                                                                              rows, dim);
  std::vector<pattern::Cluster> clusters;
  MOTIONDB_RETURN_IF_ERROR(pattern::QtPatterns(points, params.max_diameter[n], params.merge_diameter[n], &clusters));
  pattern::PatternLibrary& library = plan->libraries[n];
  const uint32_t first_id = library.size();
  MOTIONDB_RETURN_IF_ERROR(library.AddClusters(points, clusters));
  for (uint32_t c = 0; c < clusters.size(); ++c)
    for (uint32_t m : clusters[c].members) {
      const auto [position, segment] = pending->where[m];
      plan->sequences[position].patterns[n][segment] = first_id + c;
    }
  *pending = Pending();
  return Status::OK();
}

// Exact QT over each node's exact set, in stored order (so a collection within
// the limit is clustered exactly as a whole), and the library from it.
Status ClusterExact(const IndexParams& params, const BuildProgress& progress, Plan* plan) {
  for (int n = 0; n < kNodeCount; ++n) {
    std::vector<size_t> members = plan->exact[n];
    std::sort(members.begin(), members.end(),
              [&](size_t x, size_t y) { return plan->sequences[x].stored < plan->sequences[y].stored; });
    Pending exact;
    for (size_t m : members) {
      Analysed& a = plan->sequences[m];
      a.patterns[n].resize(a.nodes[n].size());
      const Eigen::MatrixXf& d = a.nodes[n].descriptors;
      for (Eigen::Index i = 0; i < d.rows(); ++i) AddPending(d.row(i).transpose(), m, size_t(i), &exact);
    }
    MOTIONDB_RETURN_IF_ERROR(FlushPending(params, n, plan, &exact));
    if (progress) progress(static_cast<size_t>(n + 1), kNodeCount, "cluster");
  }
  plan->exact_closed = true;
  return Status::OK();
}

// Segments outside the exact sets, in sample order: each joins its nearest
// pattern within the join distance, as at ingest, or waits for the next QT
// round of its node's leftovers (at most qt_exact_limit of them). The
// capture's descriptors are dropped once its segments are placed.
Status AssignRest(const IndexParams& params, size_t from, Plan* plan, std::array<Pending, kNodeCount>* pending,
                  BuildReport* report) {
  for (size_t k = from; k < plan->sequences.size(); ++k) {
    Analysed& a = plan->sequences[k];
    for (int n = 0; n < kNodeCount; ++n) {
      NodeSegments& segs = a.nodes[n];
      if (a.patterns[n].size() != segs.size()) {
        a.patterns[n].resize(segs.size());
        Eigen::VectorXf d(segs.descriptors.cols());  // one buffer for the node's rows
        for (Eigen::Index i = 0; i < segs.descriptors.rows(); ++i) {
          d = segs.descriptors.row(i).transpose();
          bool joined = false;
          if (plan->libraries[n].size() > 0)
            MOTIONDB_RETURN_IF_ERROR(plan->libraries[n].Join(d, params.join_distance[n],
                                                             &a.patterns[n][static_cast<size_t>(i)], &joined));
          if (joined) {
            ++report->joined_segments;
            continue;
          }
          Pending& p = (*pending)[n];
          AddPending(d, k, static_cast<size_t>(i), &p);
          if (p.where.size() >= params.qt_exact_limit) MOTIONDB_RETURN_IF_ERROR(FlushPending(params, n, plan, &p));
        }
      }
      segs.descriptors.resize(0, 0);
    }
  }
  return Status::OK();
}

// Analysis and pattern assignment of every stored capture. Captures are read
// from the snapshot in batches, so memory holds one batch of motions plus the
// descriptors of the exact sets, not the database's.
// Adds the CPU seconds of `timings` to the report's stage figures.
void ReportTimings(const AnalysisTimings& timings, BuildReport* report) {
  report->features_cpu_seconds = timings.features;
  report->neighbour_graph_cpu_seconds = timings.segment.neighbour_graph;
  report->geodesics_cpu_seconds = timings.segment.geodesics;
  report->eigen_solve_cpu_seconds = timings.segment.eigen_solve;
  report->cut_rule_cpu_seconds = timings.segment.cut_rule;
  report->descriptors_cpu_seconds = timings.descriptors;
}

Status PlanAll(store::Env& env, const IndexParams& params, const BuildProgress& progress, Plan* plan,
               BuildReport* report, AnalysisTimings* timings) {
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(env.BeginRead(&txn));
  std::vector<store::SequenceRow> rows;
  MOTIONDB_RETURN_IF_ERROR(store::ListSequences(*txn, &rows));
  for (const store::SequenceRow& row : rows) plan->ids.push_back(row.info.id);
  const std::vector<size_t> order = SampleOrder(rows);
  // 8 captures per thread keep every core busy to the end of a batch while a
  // batch of motions stays a few MB.
  const size_t batch = 8 * static_cast<size_t>(pattern::internal::ThreadCount({}));
  auto all_full = [&] { return std::all_of(plan->exact_full.begin(), plan->exact_full.end(), [](bool f) { return f; }); };
  size_t first = 0;
  auto t0 = Clock::now();
  double cpu0 = segment::ProcessCpuSeconds();
  for (; first < rows.size() && !all_full(); first += batch) {
    MOTIONDB_RETURN_IF_ERROR(
        AnalyseBatch(*txn, rows, order, first, std::min(batch, rows.size() - first), params, plan, report,
                     timings));
    if (progress) progress(std::min(first + batch, rows.size()), rows.size(), "analyse");
  }
  report->analysis_seconds += Since(t0);
  report->analysis_cpu_seconds += segment::ProcessCpuSeconds() - cpu0;
  t0 = Clock::now();
  cpu0 = segment::ProcessCpuSeconds();
  MOTIONDB_RETURN_IF_ERROR(ClusterExact(params, progress, plan));
  for (int n = 0; n < kNodeCount; ++n) report->exact_segments += plan->exact_segments[n];
  report->clustering_seconds += Since(t0);
  report->clustering_cpu_seconds += segment::ProcessCpuSeconds() - cpu0;
  std::array<Pending, kNodeCount> pending;
  auto assign = [&](size_t from) {
    t0 = Clock::now();
    cpu0 = segment::ProcessCpuSeconds();
    Status s = AssignRest(params, from, plan, &pending, report);
    report->assign_seconds += Since(t0);
    report->assign_cpu_seconds += segment::ProcessCpuSeconds() - cpu0;
    return s;
  };
  MOTIONDB_RETURN_IF_ERROR(assign(0));
  for (; first < rows.size(); first += batch) {
    t0 = Clock::now();
    cpu0 = segment::ProcessCpuSeconds();
    const size_t from = plan->sequences.size();
    MOTIONDB_RETURN_IF_ERROR(AnalyseBatch(*txn, rows, order, first, std::min(batch, rows.size() - first), params,
                                          plan, report, timings));
    report->analysis_seconds += Since(t0);
    report->analysis_cpu_seconds += segment::ProcessCpuSeconds() - cpu0;
    MOTIONDB_RETURN_IF_ERROR(assign(from));
    if (progress) progress(std::min(first + batch, rows.size()), rows.size(), "analyse");
  }
  t0 = Clock::now();
  cpu0 = segment::ProcessCpuSeconds();
  for (int n = 0; n < kNodeCount; ++n) MOTIONDB_RETURN_IF_ERROR(FlushPending(params, n, plan, &pending[n]));
  report->assign_seconds += Since(t0);
  report->assign_cpu_seconds += segment::ProcessCpuSeconds() - cpu0;
  std::sort(plan->sequences.begin(), plan->sequences.end(),
            [](const Analysed& x, const Analysed& y) { return x.id < y.id; });
  return Status::OK();
}

// Brings the plan up to the sequences stored as of `txn`: drops those removed
// since it was made (their patterns keep their counts, as after `rm`) and
// analyses those added, whose segments join the plan's patterns or are
// clustered by QT in rounds, as every segment outside the exact sets is
// (AssignRest). *added / *removed: how many.
Status CatchUp(const store::Txn& txn, const IndexParams& params, Plan* plan, BuildReport* report,
               AnalysisTimings* timings, size_t* added, size_t* removed) {
  std::vector<store::SequenceRow> rows;
  MOTIONDB_RETURN_IF_ERROR(store::ListSequences(txn, &rows));
  std::vector<uint64_t> now;
  for (const store::SequenceRow& row : rows) now.push_back(row.info.id);
  std::vector<uint64_t> gone;
  std::set_difference(plan->ids.begin(), plan->ids.end(), now.begin(), now.end(), std::back_inserter(gone));
  std::vector<size_t> arrived;  // positions in rows
  for (size_t i = 0; i < rows.size(); ++i)
    if (!std::binary_search(plan->ids.begin(), plan->ids.end(), now[i])) arrived.push_back(i);
  *added = arrived.size();
  *removed = gone.size();
  if (arrived.empty() && gone.empty()) return Status::OK();
  std::erase_if(plan->sequences,
                [&](const Analysed& a) { return std::binary_search(gone.begin(), gone.end(), a.id); });
  const auto t0 = Clock::now();
  const double cpu0 = segment::ProcessCpuSeconds();
  const size_t batch = 8 * static_cast<size_t>(pattern::internal::ThreadCount({}));
  std::array<Pending, kNodeCount> pending;
  for (size_t first = 0; first < arrived.size(); first += batch) {
    const size_t from = plan->sequences.size();
    MOTIONDB_RETURN_IF_ERROR(AnalyseBatch(txn, rows, arrived, first, std::min(batch, arrived.size() - first), params,
                                          plan, report, timings));
    MOTIONDB_RETURN_IF_ERROR(AssignRest(params, from, plan, &pending, report));
  }
  for (int n = 0; n < kNodeCount; ++n) MOTIONDB_RETURN_IF_ERROR(FlushPending(params, n, plan, &pending[n]));
  report->catch_up_seconds += Since(t0);
  report->catch_up_cpu_seconds += segment::ProcessCpuSeconds() - cpu0;
  report->caught_up += arrived.size();
  plan->ids = std::move(now);
  std::sort(plan->sequences.begin(), plan->sequences.end(),
            [](const Analysed& x, const Analysed& y) { return x.id < y.id; });
  return Status::OK();
}

Status ClearIndex(store::WriteTxn& txn) {
  for (Table t : {Table::kSegments, Table::kPatterns, Table::kPatternLists, Table::kPostings, Table::kSignatures})
    MOTIONDB_RETURN_IF_ERROR(txn.Clear(t));
  Status s = txn.Delete(Table::kMeta, format::kIndexMetaKey);
  return s.IsNotFound() ? Status::OK() : s;
}

// Replaces every index record by the plan's. REQUIRES: the plan describes
// the sequences stored as of `txn` (CatchUp).
Status WriteAll(store::WriteTxn& txn, const IndexParams& params, const Plan& plan) {
  IndexMeta old;
  bool had_index = false;
  MOTIONDB_RETURN_IF_ERROR(LoadIndexMeta(txn, &old, &had_index));
  MOTIONDB_RETURN_IF_ERROR(ClearIndex(txn));
  IndexMeta meta;
  meta.generation = (had_index ? old.generation : 0) + 1;
  meta.params = params;
  std::map<std::pair<int, uint32_t>, std::vector<PostingEntry>> postings;
  for (const Analysed& a : plan.sequences) {
    // The features again, for the record's coarse copy: keeping every
    // sequence's from the analysis would hold them all in memory at once.
    features::SequenceFeatures f;
    MOTIONDB_RETURN_IF_ERROR(ComputeStoredFeatures(txn, a.id, MapFromLandmarks(a.landmarks), 0, UINT32_MAX, &f));
    MOTIONDB_RETURN_IF_ERROR(WriteSequenceIndex(txn, a.id, a.landmarks, f));
    for (int n = 0; n < kNodeCount; ++n) {
      const NodeSegments& segs = a.nodes[n];
      PatternList list{a.id, static_cast<uint8_t>(n), {}, segs.begins, segs.ends, segs.cuts};
      for (size_t i = 0; i < segs.size(); ++i) {
        const uint32_t p = a.patterns[n][i];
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
  for (const auto& [np, entries] : postings)
    MOTIONDB_RETURN_IF_ERROR(WritePosting(txn, static_cast<Node>(np.first), np.second, entries));
  return txn.Put(Table::kMeta, format::kIndexMetaKey, EncodeIndexMeta(meta));
}

}  // namespace

Status BuildIndex(store::Env& env, const IndexParams& params, const BuildProgress& progress,
                  BuildReport* report) {
  const double build_cpu0 = segment::ProcessCpuSeconds();
  *report = BuildReport();
  AnalysisTimings timings;
  Plan plan;
  MOTIONDB_RETURN_IF_ERROR(PlanAll(env, params, progress, &plan, report, &timings));
  // Captures ingested or removed while the plan was made are caught up on a
  // fresh snapshot, round after round: each round has only what arrived
  // during the one before, so under a steady stream of ingests (slower than
  // the analysis) the rounds shrink. Whatever arrives during the last one is
  // caught up inside the write transaction, which holds the writer lock: the
  // build always finishes, and the committed index describes exactly the
  // sequences stored with it.
  constexpr int kCatchUpRounds = 8;
  for (int round = 0; round < kCatchUpRounds; ++round) {
    std::unique_ptr<store::ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(env.BeginRead(&txn));
    size_t added = 0, removed = 0;
    MOTIONDB_RETURN_IF_ERROR(CatchUp(*txn, params, &plan, report, &timings, &added, &removed));
    if (added + removed == 0) break;
    if (progress) progress(static_cast<size_t>(round + 1), kCatchUpRounds, "catch up");
  }
  auto t0 = Clock::now();
  const double cpu0 = segment::ProcessCpuSeconds();
  const double catch_up0 = report->catch_up_seconds, catch_up_cpu0 = report->catch_up_cpu_seconds;
  MOTIONDB_RETURN_IF_ERROR(env.Write([&](store::WriteTxn& txn) {
    size_t added = 0, removed = 0;
    MOTIONDB_RETURN_IF_ERROR(CatchUp(txn, params, &plan, report, &timings, &added, &removed));
    return WriteAll(txn, params, plan);
  }));
  // The write's own time, without a catch-up inside it (counted above).
  report->write_seconds = Since(t0) - (report->catch_up_seconds - catch_up0);
  report->write_cpu_seconds = segment::ProcessCpuSeconds() - cpu0 - (report->catch_up_cpu_seconds - catch_up_cpu0);
  ReportTimings(timings, report);
  report->sequences = plan.sequences.size();
  for (const Analysed& a : plan.sequences)
    for (int n = 0; n < kNodeCount; ++n) report->segments += a.nodes[n].size();
  for (int n = 0; n < kNodeCount; ++n) report->patterns += plan.libraries[n].size();
  report->cpu_seconds = segment::ProcessCpuSeconds() - build_cpu0;
  if (progress) progress(1, 1, "write");
  return Status::OK();
}

}  // namespace motiondb::index
