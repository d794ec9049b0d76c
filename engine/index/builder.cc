#include "engine/index/builder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <iterator>
#include <map>
#include <mutex>
#include <thread>

#include "engine/body/body_map.h"
#include "engine/core/parallel.h"
#include "engine/index/analysis.h"
#include "engine/index/index_records.h"
#include "engine/index/index_store.h"
#include "engine/pattern/qt_cluster.h"
#include "engine/pattern/qt_internal.h"
#include "engine/store/catalog.h"
#include "engine/store/records.h"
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
  // Its sequence index records from the analysis, within kHeldRecordsBytes
  // (null: the write recomputes them).
  std::unique_ptr<SequenceIndexRecords> records;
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
  size_t held_bytes = 0;  // of the records held (Analysed::records)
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

// One capture between the analysis workers and the consumer: loaded and
// analysed by a worker, then handed over in order (AnalyseInOrder).
struct Slot {
  Loaded loaded;
  std::array<NodeSegments, kNodeCount> nodes;
  std::unique_ptr<SequenceIndexRecords> records;  // null if they could not be made
  bool done = false;
};

// The captures of a batch, on all cores, at most this many per thread ahead of
// the consumer: enough that the workers keep analysing while the consumer
// clusters or joins, few enough that the analysed captures held stay small
// (descriptors only: a capture's frames and features are dropped once it is
// analysed; builder_memory.cc counts the window).
constexpr size_t kWindowPerThread = 8;


// Loads capture rows[order[first + k]] into *slot and analyses it (features,
// segmentation, descriptors); `txn_mutex` serialises the loads, which share
// one transaction. Errors of the store end the build; a capture that cannot
// be mapped or analysed is only marked skipped (slot->loaded.status).
// `node_threads`: AnalyzeMotion's threads.
Status LoadAndAnalyse(const store::Txn& txn, std::mutex* txn_mutex, const store::SequenceRow& row,
                      const IndexParams& params, size_t node_threads, Slot* slot, double* decode_cpu,
                      AnalysisTimings* timings) {
  segment::StageClock clock(true);
  {
    std::lock_guard<std::mutex> lock(*txn_mutex);
    MOTIONDB_RETURN_IF_ERROR(LoadOne(txn, row, &slot->loaded));
  }
  clock.Lap(decode_cpu);
  if (slot->loaded.status.ok()) {
    SequenceAnalysis a;
    slot->loaded.status =
        AnalyzeMotion(slot->loaded.motion, slot->loaded.map, params, AllNodes(), &a, timings, node_threads);
    slot->nodes = std::move(a.nodes);
    // The write's records from these features (the write's own
    // ComputeStoredFeatures gives the same); a failure is the write's to
    // report, when it computes them again.
    segment::StageClock records_clock(timings != nullptr);
    auto records = std::make_unique<SequenceIndexRecords>();
    if (slot->loaded.status.ok() &&
        PrepareSequenceIndex(slot->loaded.id, slot->loaded.map.landmarks, a.features, records.get()).ok())
      slot->records = std::move(records);
    if (timings) records_clock.Lap(&timings->features);  // the coarse copy and the signature
  }
  slot->loaded.motion = Motion();  // its frames are not needed past the analysis
  return Status::OK();
}

// Called on AnalyseInOrder's calling thread with each capture's position k,
// in increasing order; a non-OK status stops the analysis and is returned.
using Consume = std::function<Status(size_t k, Slot& slot)>;

// Loads and analyses the captures rows[order[first + k]] for k in [0, count)
// and hands each to `consume`, in the order of k, on the calling thread.
// `workers` threads (0: none) load and analyse while the calling thread
// consumes, so decoding, the analysis of different captures and the
// consumer's serial work (exact QT, joins) overlap, and no batch waits for
// its slowest capture. The loads share `txn` one at a time: any thread may use
// a read snapshot (MDB_NOTLS), but only its own thread a write transaction,
// so one is analysed with no workers, on the calling thread alone.
// The result does not depend on the thread count: consume sees the same
// captures in the same order.
Status AnalyseInOrder(const store::Txn& txn, const std::vector<store::SequenceRow>& rows,
                      const std::vector<size_t>& order, size_t first, size_t count, const IndexParams& params,
                      size_t workers, BuildReport* report, AnalysisTimings* timings, const Consume& consume) {
  std::mutex txn_mutex;
  workers = std::min(workers, count);
  if (workers == 0) {
    for (size_t k = 0; k < count; ++k) {
      Slot slot;
      MOTIONDB_RETURN_IF_ERROR(LoadAndAnalyse(txn, &txn_mutex, rows[order[first + k]], params, 2, &slot,
                                              &report->decode_cpu_seconds, timings));
      MOTIONDB_RETURN_IF_ERROR(consume(k, slot));
    }
    return Status::OK();
  }
  const size_t window = kWindowPerThread * workers;
  // Two or more workers keep the cores busy with a capture each: a worker
  // then segments its capture's nodes alone, so it spawns no thread per
  // capture and its scratch arrays (segment/scratch.h) stay its own from one
  // capture to the next. One worker still uses two threads per capture.
  const size_t node_threads = workers >= 2 ? 1 : 2;
  std::vector<Slot> slots(window);  // capture k in slots[k % window]
  std::vector<double> decode(workers + 1, 0.0);
  std::vector<AnalysisTimings> spent(workers + 1);
  std::mutex mutex;  // guards the four below and every slot's `done`
  std::condition_variable changed;
  size_t next = 0, consumed = 0;
  bool stop = false;
  Status failure;  // the first worker's error
  auto halt = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    stop = true;
    changed.notify_all();
  };
  // A worker takes the next capture within the window, loads and analyses it.
  auto work = [&](size_t worker) {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      changed.wait(lock, [&] { return stop || next == count || next < consumed + window; });
      if (stop || next == count) return;
      const size_t k = next++;
      lock.unlock();
      Status s;
      try {
        s = LoadAndAnalyse(txn, &txn_mutex, rows[order[first + k]], params, node_threads, &slots[k % window],
                           &decode[worker], &spent[worker]);
      } catch (...) {
        halt();  // the consumer must not wait for a capture that never comes
        throw;
      }
      lock.lock();
      if (!s.ok() && failure.ok()) failure = s;
      if (!s.ok()) stop = true;
      slots[k % window].done = s.ok();
      changed.notify_all();
    }
  };
  // The calling thread takes the captures in order as they are done.
  auto take_all = [&]() -> Status {
    for (size_t k = 0; k < count; ++k) {
      Slot& slot = slots[k % window];
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return stop || slot.done; });
        if (!slot.done) return failure;
      }
      // No worker touches the slot until `consumed` passes k.
      MOTIONDB_RETURN_IF_ERROR(consume(k, slot));
      slot = Slot();
      std::lock_guard<std::mutex> lock(mutex);
      ++consumed;
      changed.notify_all();
    }
    return Status::OK();
  };
  Status result;
  RunOnThreads(workers + 1, [&](size_t t) {
    if (t > 0) return work(t);
    try {
      result = take_all();
    } catch (...) {
      halt();
      throw;
    }
    if (!result.ok()) halt();
  });
  for (size_t w = 0; w <= workers; ++w) report->decode_cpu_seconds += decode[w], *timings += spent[w];
  return result;
}

// What a capture's held records take in memory.
size_t RecordsBytes(const SequenceIndexRecords& r) {
  return sizeof(r) + r.key.capacity() + r.index.capacity() + r.signature.capacity();
}

// Adds an analysed capture to the plan (or, when it could not be analysed, to
// the report's skipped list; *added = false) and, until the exact sets are
// clustered, to the exact set of every node whose prefix it still fits.
void Admit(Slot& slot, size_t stored, const IndexParams& params, Plan* plan, BuildReport* report, bool* added) {
  *added = slot.loaded.status.ok();
  if (!*added) {
    report->skipped.push_back(slot.loaded.name + ": " + slot.loaded.status.message());
    return;
  }
  Analysed a{slot.loaded.id, stored, slot.loaded.map.landmarks, std::move(slot.nodes), {}, nullptr};
  if (slot.records) {
    const size_t bytes = RecordsBytes(*slot.records);
    if (plan->held_bytes + bytes <= kHeldRecordsBytes) {
      plan->held_bytes += bytes;
      a.records = std::move(slot.records);
    }
  }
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

// Adds the CPU seconds of `timings` to the report's stage figures.
void ReportTimings(const AnalysisTimings& timings, BuildReport* report) {
  report->features_cpu_seconds = timings.features;
  report->neighbour_graph_cpu_seconds = timings.segment.neighbour_graph;
  report->geodesics_cpu_seconds = timings.segment.geodesics;
  report->eigen_solve_cpu_seconds = timings.segment.eigen_solve;
  report->cut_rule_cpu_seconds = timings.segment.cut_rule;
  report->descriptors_cpu_seconds = timings.descriptors;
  report->analysis_cpu_seconds = report->decode_cpu_seconds + timings.features + timings.segment.neighbour_graph +
                                 timings.segment.geodesics + timings.segment.eigen_solve +
                                 timings.segment.cut_rule + timings.descriptors;
}

// Wall and CPU seconds of the calling thread spent in f(), added to *wall and
// *cpu: the consumer's stages, which run beside the analysis workers (so
// process CPU would count theirs too).
template <class F>
Status Timed(double* wall, double* cpu, F&& f) {
  const auto t0 = Clock::now();
  const double cpu0 = segment::ThreadCpuSeconds();
  Status s = f();
  *wall += Since(t0);
  *cpu += segment::ThreadCpuSeconds() - cpu0;
  return s;
}

// Analysis and pattern assignment of every stored capture, in sample order.
// Captures are analysed on all cores a window ahead of the calling thread,
// which admits each to the plan, clusters the exact sets as soon as every
// node's is complete and from then on places each capture's segments (joins,
// QT rounds of the leftovers) while the next ones are analysed. Memory holds
// the window and the descriptors of the exact sets, not the database's.
Status PlanAll(store::Env& env, const IndexParams& params, size_t workers, const BuildProgress& progress,
               Plan* plan, BuildReport* report, AnalysisTimings* timings) {
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(env.BeginRead(&txn));
  std::vector<store::SequenceRow> rows;
  MOTIONDB_RETURN_IF_ERROR(store::ListSequences(*txn, &rows));
  for (const store::SequenceRow& row : rows) plan->ids.push_back(row.info.id);
  const std::vector<size_t> order = SampleOrder(rows);
  auto all_full = [&] { return std::all_of(plan->exact_full.begin(), plan->exact_full.end(), [](bool f) { return f; }); };
  std::array<Pending, kNodeCount> pending;
  auto cluster_then_assign = [&]() -> Status {
    MOTIONDB_RETURN_IF_ERROR(Timed(&report->clustering_seconds, &report->clustering_cpu_seconds,
                                   [&] { return ClusterExact(params, progress, plan); }));
    for (int n = 0; n < kNodeCount; ++n) report->exact_segments += plan->exact_segments[n];
    return Timed(&report->assign_seconds, &report->assign_cpu_seconds,
                 [&] { return AssignRest(params, 0, plan, &pending, report); });
  };
  const auto t0 = Clock::now();
  MOTIONDB_RETURN_IF_ERROR(AnalyseInOrder(
      *txn, rows, order, 0, rows.size(), params, workers, report, timings,
      [&](size_t k, Slot& slot) -> Status {
        bool added = false;
        Admit(slot, order[k], params, plan, report, &added);
        if (progress) progress(k + 1, rows.size(), "analyse");
        if ((k + 1) % kDropMappedEvery == 0) env.DropMappedPages();
        if (!plan->exact_closed) return all_full() ? cluster_then_assign() : Status::OK();
        if (!added) return Status::OK();
        return Timed(&report->assign_seconds, &report->assign_cpu_seconds,
                     [&] { return AssignRest(params, plan->sequences.size() - 1, plan, &pending, report); });
      }));
  report->analysis_seconds += Since(t0);
  if (!plan->exact_closed) MOTIONDB_RETURN_IF_ERROR(cluster_then_assign());
  MOTIONDB_RETURN_IF_ERROR(Timed(&report->assign_seconds, &report->assign_cpu_seconds, [&]() -> Status {
    for (int n = 0; n < kNodeCount; ++n) MOTIONDB_RETURN_IF_ERROR(FlushPending(params, n, plan, &pending[n]));
    return Status::OK();
  }));
  std::sort(plan->sequences.begin(), plan->sequences.end(),
            [](const Analysed& x, const Analysed& y) { return x.id < y.id; });
  return Status::OK();
}

// Brings the plan up to the sequences stored as of `txn`: drops those removed
// since it was made (their patterns keep their counts, as after `rm`) and
// analyses those added, whose segments join the plan's patterns or are
// clustered by QT in rounds, as every segment outside the exact sets is
// (AssignRest). `workers`: as AnalyseInOrder's (0 for a write transaction).
// *added / *removed: how many.
Status CatchUp(const store::Txn& txn, const IndexParams& params, size_t workers, Plan* plan, BuildReport* report,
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
  std::array<Pending, kNodeCount> pending;
  MOTIONDB_RETURN_IF_ERROR(AnalyseInOrder(txn, rows, arrived, 0, arrived.size(), params, workers, report, timings,
                                          [&](size_t k, Slot& slot) -> Status {
                                            bool in = false;
                                            Admit(slot, arrived[k], params, plan, report, &in);
                                            if (!in) return Status::OK();
                                            return AssignRest(params, plan->sequences.size() - 1, plan, &pending,
                                                              report);
                                          }));
  for (int n = 0; n < kNodeCount; ++n) MOTIONDB_RETURN_IF_ERROR(FlushPending(params, n, plan, &pending[n]));
  report->catch_up_seconds += Since(t0);
  report->catch_up_cpu_seconds += segment::ProcessCpuSeconds() - cpu0;
  report->caught_up += arrived.size();
  plan->ids = std::move(now);
  std::sort(plan->sequences.begin(), plan->sequences.end(),
            [](const Analysed& x, const Analysed& y) { return x.id < y.id; });
  return Status::OK();
}

// The write. The plan goes into the slot of the index tables that readers do
// not use (store::InIndexSlot), in transactions of a bounded size, under a
// claim (meta/index_build) that a later build takes over; the last
// transaction catches up what was ingested or removed meanwhile and points
// meta/index_slot and the index meta record at the slot, so readers, and a
// build that dies anywhere before it, see the old index whole. The slot left
// behind is emptied in a transaction of its own, or, after a crash, by the
// next build's claim (FORMAT.md, "Index slots").

// Where a build writes: the slot and the claim that make its transactions one
// build's.
struct Target {
  int slot = 0;
  uint64_t claim = 0;
};

// Opens `txn` on the build's slot; Aborted when another build has claimed the
// slot since (its own claim replaced this one's and emptied the slot).
Status Resume(store::WriteTxn& txn, const Target& target) {
  std::string_view value;
  Status s = txn.Get(Table::kMeta, format::kIndexBuildKey, &value);
  uint64_t claim = 0;
  if (s.ok()) s = store::DecodeIdRef(format::RecordType::kIndexBuild, format::kIndexBuildKey, value, &claim);
  if (s.IsNotFound() || (s.ok() && claim != target.claim))
    return Status::IOError("another index build started and took over; this one stopped, writing nothing more");
  MOTIONDB_RETURN_IF_ERROR(s);
  txn.UseIndexSlot(target.slot);
  return Status::OK();
}

// How often the pages a slot's drop read are unmapped (ClearSlot): the drop
// mapped ~2.7 GB/s of the file at 100,000 synthetic captures, so 10 ms would
// hold ~30 MB of it (under load the thread runs late: 773 MB were mapped at
// once at load ~12), and an madvise of a map little of which is mapped costs
// microseconds.
constexpr auto kDropInterval = std::chrono::milliseconds(10);

// Empties the index tables of the slot `txn` uses. LMDB's drop reads every
// leaf and the first page of every overflow record through the map, and the
// kernel maps the 64 KB around each page it faults in (fault-around): one
// table's drop mapped 1.9 GB of the 4.4 GB file at 100,000 synthetic
// captures, a peak of 2.5 GB (docs/experiments.md). So a helper thread
// unmaps the pages read every kDropInterval until the drops are done; they
// stay in the page cache. (madvise beside LMDB's reads is safe: a page
// unmapped is faulted in again from the cache.)
Status ClearSlot(store::Env& env, store::WriteTxn& txn) {
  std::mutex mutex;
  std::condition_variable changed;
  bool done = false;
  std::thread dropper([&] {
    std::unique_lock<std::mutex> lock(mutex);
    while (!changed.wait_for(lock, kDropInterval, [&] { return done; })) env.DropMappedPages();
  });
  struct Stop {  // however the drops end
    std::mutex& mutex;
    std::condition_variable& changed;
    bool& done;
    std::thread& dropper;
    ~Stop() {
      {
        std::lock_guard<std::mutex> lock(mutex);
        done = true;
      }
      changed.notify_all();
      dropper.join();
    }
  } stop{mutex, changed, done, dropper};
  env.DropMappedPages();
  for (Table t : store::kIndexTables) MOTIONDB_RETURN_IF_ERROR(txn.Clear(t));
  env.DropMappedPages();
  return Status::OK();
}

// The slot not in use, emptied, and this build's claim on it.
Status Claim(store::Env& env, store::WriteTxn& txn, Target* target) {
  target->slot = 1 - txn.index_slot();
  target->claim = txn.id();
  txn.UseIndexSlot(target->slot);
  MOTIONDB_RETURN_IF_ERROR(ClearSlot(env, txn));
  return txn.Put(Table::kMeta, format::kIndexBuildKey,
                 store::EncodeIdRef(format::RecordType::kIndexBuild, target->claim, format::kIndexBuildKey));
}

// A capture's pattern lists, one per node.
Status WritePatternLists(store::WriteTxn& txn, const Analysed& a) {
  for (int n = 0; n < kNodeCount; ++n) {
    const NodeSegments& segs = a.nodes[n];
    PatternList list{a.id, static_cast<uint8_t>(n), a.patterns[n], segs.begins, segs.ends, segs.cuts};
    const std::string list_key = format::PatternListKey(a.id, list.node);
    MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kPatternLists, list_key, EncodePatternList(list, list_key)));
  }
  return Status::OK();
}

// The records of one capture caught up inside the publishing transaction:
// its sequence index (features recomputed for the coarse copy), signature,
// summary row and pattern lists.
Status WriteSequence(store::WriteTxn& txn, const Analysed& a) {
  features::SequenceFeatures f;
  MOTIONDB_RETURN_IF_ERROR(ComputeStoredFeatures(txn, a.id, MapFromLandmarks(a.landmarks), 0, UINT32_MAX, &f));
  MOTIONDB_RETURN_IF_ERROR(WriteSequenceIndex(txn, a.id, a.landmarks, f));
  return WritePatternLists(txn, a);
}

// WriteSequence's sequence index records of plan.sequences[begin, end), in
// that order, computed before their transaction on `threads` threads, each
// on a read snapshot of its own (the frames are decoded and the features
// recomputed, 90 % of the write's CPU at 10,000 synthetic captures, which a
// transaction's thread would do alone while the other cores idle). A
// capture's frames never change while it is stored, so the records are the
// ones its transaction would compute; one removed meanwhile is unindexed by
// Publish. The error is that of the first failing capture in plan order.
Status PrepareBatch(store::Env& env, const Plan& plan, size_t begin, size_t end, size_t threads,
                    std::vector<SequenceIndexRecords>* out) {
  out->assign(end - begin, SequenceIndexRecords());
  threads = std::max<size_t>(1, std::min(threads, end - begin));
  std::atomic<size_t> next{begin};
  std::vector<Status> status(threads);
  std::vector<size_t> failed(threads, end);
  RunOnThreads(threads, [&](size_t t) {
    std::unique_ptr<store::ReadTxn> txn;
    status[t] = env.BeginRead(&txn);
    if (!status[t].ok()) {
      failed[t] = begin;
      return;
    }
    for (size_t k; (k = next++) < end;) {
      const Analysed& a = plan.sequences[k];
      if (a.records) continue;  // held from the analysis
      features::SequenceFeatures f;
      Status s = ComputeStoredFeatures(*txn, a.id, MapFromLandmarks(a.landmarks), 0, UINT32_MAX, &f);
      if (s.ok()) s = PrepareSequenceIndex(a.id, a.landmarks, f, &(*out)[k - begin]);
      if (!s.ok()) {
        status[t] = s, failed[t] = k;
        return;
      }
    }
  });
  const size_t first = std::min_element(failed.begin(), failed.end()) - failed.begin();
  return status[first];
}

Status WritePatterns(store::WriteTxn& txn, const Plan& plan) {
  for (int n = 0; n < kNodeCount; ++n) {
    const pattern::PatternLibrary& lib = plan.libraries[n];
    for (uint32_t id = 0; id < lib.size(); ++id) {
      PatternRow row{static_cast<uint8_t>(n), id, lib.pattern(id).count, lib.pattern(id).radius,
                     lib.pattern(id).representative};
      const std::string key = format::PatternKey(row.node, id);
      MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kPatterns, key, EncodePattern(row, key)));
    }
  }
  return Status::OK();
}

// One node's postings: each pattern's entries (sequence id, segment), in id
// order as plan.sequences is; empty for a pattern no segment took. Built a
// node at a time, so the write holds 1/18 of the index's entries at once.
std::vector<std::vector<PostingEntry>> NodePostings(const Plan& plan, int n) {
  std::vector<std::vector<PostingEntry>> postings(plan.libraries[n].size());
  for (const Analysed& a : plan.sequences)
    for (size_t i = 0; i < a.patterns[n].size(); ++i) {
      const uint32_t p = a.patterns[n][i];
      if (p >= postings.size()) postings.resize(size_t{p} + 1);
      postings[p].push_back({a.id, static_cast<uint32_t>(i)});
    }
  return postings;
}

// The plan into the target slot, batch after batch; `progress` after each
// batch of captures ("write"), after the patterns and after each node's
// postings ("postings"). Each transaction's function depends only on the
// plan, as Env::Write's retries need. *written: the ids written.
Status WriteBatches(store::Env& env, const Target& target, const Plan& plan, const BuildProgress& progress,
                    size_t batch, size_t threads, std::vector<uint64_t>* written) {
  for (const Analysed& a : plan.sequences) written->push_back(a.id);
  const size_t total = plan.sequences.size();
  std::vector<SequenceIndexRecords> records;
  for (size_t begin = 0; begin < total; begin += batch) {
    const size_t end = std::min(total, begin + batch);
    MOTIONDB_RETURN_IF_ERROR(PrepareBatch(env, plan, begin, end, threads, &records));
    MOTIONDB_RETURN_IF_ERROR(env.Write([&](store::WriteTxn& txn) -> Status {
      MOTIONDB_RETURN_IF_ERROR(Resume(txn, target));
      for (size_t k = begin; k < end; ++k) {
        const Analysed& a = plan.sequences[k];
        MOTIONDB_RETURN_IF_ERROR(PutSequenceIndex(txn, a.records ? *a.records : records[k - begin]));
        MOTIONDB_RETURN_IF_ERROR(WritePatternLists(txn, a));
      }
      return Status::OK();
    }));
    env.DropMappedPages();  // the frames read again for the coarse features
    if (progress) progress(end, total, "write");
  }
  MOTIONDB_RETURN_IF_ERROR(env.Write([&](store::WriteTxn& txn) -> Status {
    MOTIONDB_RETURN_IF_ERROR(Resume(txn, target));
    return WritePatterns(txn, plan);
  }));
  if (progress) progress(0, kNodeCount, "postings");
  for (int n = 0; n < kNodeCount; ++n) {
    const std::vector<std::vector<PostingEntry>> postings = NodePostings(plan, n);
    for (uint32_t from = 0; from < postings.size();) {
      uint32_t to = from;
      for (size_t entries = 0; to < postings.size() && entries < kWriteBatchPostings; ++to)
        entries += postings[to].size();
      MOTIONDB_RETURN_IF_ERROR(env.Write([&](store::WriteTxn& txn) -> Status {
        MOTIONDB_RETURN_IF_ERROR(Resume(txn, target));
        for (uint32_t p = from; p < to; ++p)
          if (!postings[p].empty()) MOTIONDB_RETURN_IF_ERROR(WritePosting(txn, static_cast<Node>(n), p, postings[p]));
        return Status::OK();
      }));
      from = to;
    }
    if (progress) progress(static_cast<size_t>(n + 1), kNodeCount, "postings");
  }
  return Status::OK();
}

// The last transaction: brings the target slot up to the sequences stored as
// of `txn` — the plan caught up (CatchUp), the captures removed since the
// batches unindexed, those added written, every pattern rewritten if any
// was — and makes it the index. REQUIRES: `plan` caught up as of `txn`;
// `written` sorted.
Status Publish(store::WriteTxn& txn, const Target& target, const IndexParams& params, const Plan& plan,
               const std::vector<uint64_t>& written) {
  MOTIONDB_RETURN_IF_ERROR(Resume(txn, target));
  IndexMeta old;
  bool had_index = false;
  MOTIONDB_RETURN_IF_ERROR(LoadIndexMeta(txn, &old, &had_index));
  std::vector<uint64_t> now;
  for (const Analysed& a : plan.sequences) now.push_back(a.id);
  std::vector<uint64_t> gone;
  std::set_difference(written.begin(), written.end(), now.begin(), now.end(), std::back_inserter(gone));
  for (uint64_t id : gone) MOTIONDB_RETURN_IF_ERROR(UnindexSequence(txn, id));
  bool added = false;
  for (const Analysed& a : plan.sequences) {
    if (std::binary_search(written.begin(), written.end(), a.id)) continue;
    added = true;
    MOTIONDB_RETURN_IF_ERROR(WriteSequence(txn, a));
    for (int n = 0; n < kNodeCount; ++n) {
      std::map<uint32_t, std::vector<uint32_t>> positions;
      for (uint32_t i = 0; i < a.patterns[n].size(); ++i) positions[a.patterns[n][i]].push_back(i);
      for (const auto& [p, where] : positions)
        MOTIONDB_RETURN_IF_ERROR(AddToPosting(txn, static_cast<Node>(n), p, a.id, where));
    }
  }
  if (added) MOTIONDB_RETURN_IF_ERROR(WritePatterns(txn, plan));
  IndexMeta meta;
  // Above the old index's, which ingests since the claim may have raised.
  meta.generation = (had_index ? old.generation : 0) + 1;
  meta.params = params;
  for (int n = 0; n < kNodeCount; ++n) meta.pattern_count[n] = plan.libraries[n].size();
  MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kMeta, format::kIndexMetaKey, EncodeIndexMeta(meta)));
  MOTIONDB_RETURN_IF_ERROR(
      txn.Put(Table::kMeta, format::kIndexSlotKey,
              store::EncodeIdRef(format::RecordType::kIndexSlot, static_cast<uint64_t>(target.slot),
                                 format::kIndexSlotKey)));
  return txn.Delete(Table::kMeta, format::kIndexBuildKey);
}

// Empties what a failed build wrote and withdraws its claim, unless another
// build has taken the slot over.
Status Abandon(store::Env& env, store::WriteTxn& txn, const Target& target) {
  if (!Resume(txn, target).ok()) return Status::OK();
  MOTIONDB_RETURN_IF_ERROR(ClearSlot(env, txn));
  return txn.Delete(Table::kMeta, format::kIndexBuildKey);
}

// Empties the slot the index left, unless a build has claimed it since.
Status Reclaim(store::Env& env, store::WriteTxn& txn, int slot) {
  std::string_view claim;
  Status s = txn.Get(Table::kMeta, format::kIndexBuildKey, &claim);
  if (s.ok()) return Status::OK();
  if (!s.IsNotFound()) return s;
  txn.UseIndexSlot(slot);
  return ClearSlot(env, txn);
}

}  // namespace

Status BuildIndex(store::Env& env, const IndexParams& params, const BuildProgress& progress,
                  BuildReport* report, int threads, size_t write_batch) {
  const size_t workers = static_cast<size_t>(threads > 0 ? threads : pattern::internal::ThreadCount({}));
  const auto build_t0 = Clock::now();
  const double build_cpu0 = segment::ProcessCpuSeconds();
  *report = BuildReport();
  AnalysisTimings timings;
  Plan plan;
  MOTIONDB_RETURN_IF_ERROR(PlanAll(env, params, workers, progress, &plan, report, &timings));
  // Captures ingested or removed while the plan was made are caught up on a
  // fresh snapshot, round after round: each round has only what arrived
  // during the one before, so under a steady stream of ingests (slower than
  // the analysis) the rounds shrink. Whatever arrives during the last one, or
  // during the write, is caught up inside the publishing transaction, which
  // holds the writer lock: the build always finishes, and the published index
  // describes exactly the sequences stored with it.
  constexpr int kCatchUpRounds = 8;
  for (int round = 0; round < kCatchUpRounds; ++round) {
    std::unique_ptr<store::ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(env.BeginRead(&txn));
    size_t added = 0, removed = 0;
    MOTIONDB_RETURN_IF_ERROR(CatchUp(*txn, params, workers, &plan, report, &timings, &added, &removed));
    if (added + removed == 0) break;
    if (progress) progress(static_cast<size_t>(round + 1), kCatchUpRounds, "catch up");
  }
  auto t0 = Clock::now();
  const double cpu0 = segment::ProcessCpuSeconds();
  const double catch_up0 = report->catch_up_seconds, catch_up_cpu0 = report->catch_up_cpu_seconds;
  Target target;
  MOTIONDB_RETURN_IF_ERROR(env.Write([&](store::WriteTxn& txn) { return Claim(env, txn, &target); }));
  std::vector<uint64_t> written;
  Status s = WriteBatches(env, target, plan, progress, write_batch > 0 ? write_batch : kWriteBatchSequences,
                          workers, &written);
  if (s.ok())
    s = env.Write([&](store::WriteTxn& txn) {
      size_t added = 0, removed = 0;
      MOTIONDB_RETURN_IF_ERROR(CatchUp(txn, params, /*workers=*/0, &plan, report, &timings, &added, &removed));
      return Publish(txn, target, params, plan, written);
    });
  if (!s.ok()) {
    // What this build wrote goes now, not only at the next build's claim;
    // best effort (the failure may be the store's), the error is the build's.
    (void)env.Write([&](store::WriteTxn& txn) { return Abandon(env, txn, target); });
    return s;
  }
  MOTIONDB_RETURN_IF_ERROR(env.Write([&](store::WriteTxn& txn) { return Reclaim(env, txn, 1 - target.slot); }));
  // The write's own time, without a catch-up inside it (counted above).
  report->write_seconds = Since(t0) - (report->catch_up_seconds - catch_up0);
  report->write_cpu_seconds = segment::ProcessCpuSeconds() - cpu0 - (report->catch_up_cpu_seconds - catch_up_cpu0);
  ReportTimings(timings, report);
  report->sequences = plan.sequences.size();
  for (const Analysed& a : plan.sequences)
    for (int n = 0; n < kNodeCount; ++n) report->segments += a.nodes[n].size();
  for (int n = 0; n < kNodeCount; ++n) report->patterns += plan.libraries[n].size();
  report->cpu_seconds = segment::ProcessCpuSeconds() - build_cpu0;
  report->seconds = Since(build_t0);
  if (progress) progress(1, 1, "write");
  return Status::OK();
}

}  // namespace motiondb::index
