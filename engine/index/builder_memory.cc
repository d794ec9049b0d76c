#include "engine/index/builder_memory.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>

#include "engine/features/features.h"
#include "engine/index/analysis.h"
#include "engine/index/builder.h"
#include "engine/index/index_records.h"
#include "engine/store/catalog.h"

namespace motiondb::index {

namespace {

constexpr uint64_t kFloat = sizeof(float);
// LMDB keeps a write transaction's dirty pages in memory until it commits, up
// to MDB_IDL_UM_MAX (2^17) pages of 4 KB; past that it spills them to the file.
constexpr uint64_t kLmdbDirtyMaxBytes = (uint64_t{1} << 17) * 4096;
// A B-tree page is half to wholly full, so records take up to twice their bytes.
constexpr uint64_t kPageFill = 2;
// A capture's signature record takes about one page (`motiondb stat` of bandai
// dataset-2: 4.1 KB per capture).
constexpr uint64_t kSignatureBytes = 4096;
// std::vector's growth by doubling: an appended vector holds up to twice its size.
constexpr uint64_t kGrowth = 2;

// What the estimate needs of one stored capture.
struct Capture {
  uint64_t values = 0;          // stored floats (frames x channels)
  uint64_t analysis_frames = 0;  // at the analysis rate
  uint64_t segments = 0;         // per node, at most
};

Capture Describe(const store::SequenceRow& row, const IndexParams& params) {
  const SequenceInfo& info = row.info;
  Capture c;
  c.values = uint64_t{info.frame_count} * info.channel_count;
  const double seconds = info.frame_count * (info.frame_time > 0 ? info.frame_time : 1.0 / 30);
  c.analysis_frames = info.frame_count == 0 ? 0 : static_cast<uint64_t>(std::ceil(seconds * params.segment.fps)) + 1;
  // Every clip lasts at least min_clip_seconds unless the capture is shorter.
  c.segments = info.frame_count == 0 ? 0 : static_cast<uint64_t>(seconds / params.segment.min_clip_seconds) + 1;
  return c;
}

// ISOMAP's working set on a node of `n` analysis frames (segment/isomap.cc):
// the k-NN graph both ways (index and distance), the landmarks' geodesic rows
// in doubles, the embedding and curve analysis; all-pairs geodesics in
// doubles (and their MDS copy) below the landmark threshold.
uint64_t IsomapBytes(uint64_t n, const segment::SegmentOptions& o) {
  const uint64_t full = std::min<uint64_t>(n, o.landmark_threshold);
  return n * (2 * uint64_t(o.neighbors) * 8 + uint64_t(o.landmarks) * 8 + uint64_t(o.dims) * 12 + 64) +
         2 * full * full * 8;
}

// One exact-QT run over `p` segments of descriptor width `dim`
// (Builder's FlushPending): the pending rows, their matrix and the padded
// point set; the threshold graph (neighbor_graph.h: 8 bytes per directed
// edge, 52 per point, adjacency bits of at most one bit per pair) with every
// pair within the diameter; the clusters' members.
uint64_t QtGraphBytes(uint64_t p) { return p * (p - (p > 0)) * 8 + p * 52 + p * p / 8 + p * 24; }
uint64_t QtRunBytes(uint64_t p, uint64_t dim) { return 3 * p * (dim + 16) * kFloat + QtGraphBytes(p) + p * 8; }

// The process's own memory: its anonymous resident pages and its program's
// code (statm: resident - shared file pages + text), leaving out the
// database's pages already mapped, which mapped_bytes counts.
uint64_t ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  uint64_t size = 0, resident = 0, shared = 0, text = 0;
  if (!(statm >> size >> resident >> shared >> text)) return 0;
  return (resident - std::min(resident, shared) + text) * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
}

// The first number in file `path`, or 0 when it has none ("max", absent).
uint64_t ReadNumber(const char* path) {
  std::ifstream in(path);
  uint64_t v = 0;
  return (in >> v) ? v : 0;
}

}  // namespace

Status EstimateBuildMemory(const store::Txn& txn, const IndexParams& params, int threads, IndexBuildEstimate* out) {
  std::vector<store::SequenceRow> rows;
  MOTIONDB_RETURN_IF_ERROR(store::ListSequences(txn, &rows));
  const uint64_t limit = out->limit_bytes;
  *out = IndexBuildEstimate();
  out->limit_bytes = limit;
  out->resident_bytes = ResidentBytes();
  // The sequence and skeleton records are all read as the build starts; the
  // frames a stretch of kDropMappedEvery captures at a time (builder.h), and
  // twice over (the analysis, and the write's coarse features) at most.
  uint64_t frame_pages = 0;
  for (store::Table t : {store::Table::kSequences, store::Table::kSkeletons, store::Table::kFrames}) {
    MDB_stat st;
    MOTIONDB_RETURN_IF_ERROR(txn.TableStat(t, &st));
    const uint64_t bytes = uint64_t{st.ms_psize} * (st.ms_branch_pages + st.ms_leaf_pages + st.ms_overflow_pages);
    if (t == store::Table::kFrames) frame_pages = bytes;
    else out->mapped_bytes += bytes;
  }
  if (!rows.empty())
    out->mapped_bytes += std::min<uint64_t>(frame_pages, 2 * frame_pages * kDropMappedEvery / rows.size() + 1);
  // Emptying a slot (the build's claim, and the old index's once the new one
  // is published) reads its tables through the map one at a time
  // (builder.cc, ClearSlot): the largest of either slot, at another time.
  uint64_t largest_table = 0;
  for (int slot = 0; slot < store::kIndexSlots; ++slot)
    for (store::Table t : store::kIndexTables) {
      MDB_stat st;
      MOTIONDB_RETURN_IF_ERROR(txn.TableStatIn(t, slot, &st));
      largest_table = std::max<uint64_t>(
          largest_table, uint64_t{st.ms_psize} * (st.ms_branch_pages + st.ms_leaf_pages + st.ms_overflow_pages));
    }
  out->mapped_bytes = std::max(out->mapped_bytes, largest_table);

  std::vector<Capture> captures;
  captures.reserve(rows.size());
  uint64_t per_node = 0, largest = 0, analysis_frames = 0;
  for (const store::SequenceRow& row : rows) {
    captures.push_back(Describe(row, params));
    per_node += captures.back().segments;
    largest = std::max(largest, captures.back().segments);
    analysis_frames += captures.back().analysis_frames;
  }
  out->segments = per_node * kNodeCount;
  // A node's exact set is a prefix of captures within qt_exact_limit (the
  // first one always joins), so a run has at most this many segments; the
  // QT rounds of the leftovers have at most qt_exact_limit.
  const uint64_t sample = std::min(per_node, std::max<uint64_t>(params.qt_exact_limit, largest));
  out->qt_sample_segments = sample;
  out->qt_graph_bytes = QtGraphBytes(sample);

  uint64_t descriptor_floats = 0;  // one segment's descriptors over all nodes
  uint64_t largest_run = 0;
  for (int n = 0; n < kNodeCount; ++n) {
    const uint64_t dim = static_cast<uint64_t>(NodeDescriptorDim(static_cast<Node>(n)));
    descriptor_floats += dim;
    largest_run = std::max(largest_run, QtRunBytes(sample, dim));
  }
  // The exact samples' descriptors, or later the leftovers pending a QT round
  // (at most as many per node), and each node's library: at most one pattern
  // per segment of its sample, a representative in the library and its point set.
  const uint64_t held = sample * descriptor_floats * kFloat * 3;

  // A batch of captures, the largest ones: decoded frames, features (leaves,
  // and a node's copy on each of a capture's two threads), descriptors and
  // ISOMAP's working set on every thread at once.
  const size_t batch = std::min(rows.size(), 8 * static_cast<size_t>(std::max(threads, 1)));
  std::vector<Capture> big = captures;
  std::partial_sort(big.begin(), big.begin() + static_cast<std::ptrdiff_t>(batch), big.end(),
                    [](const Capture& a, const Capture& b) { return a.analysis_frames > b.analysis_frames; });
  uint64_t leaf_dims = 0;
  for (int d : features::kLeafDims) leaf_dims += static_cast<uint64_t>(d);
  uint64_t batch_bytes = 0;
  for (size_t i = 0; i < batch; ++i)
    batch_bytes += big[i].values * kFloat + big[i].analysis_frames * (leaf_dims + 2 * leaf_dims) * kFloat +
                   big[i].segments * descriptor_floats * kFloat;
  const uint64_t isomap = batch == 0 ? 0 : uint64_t(std::max(threads, 1)) * 2 * IsomapBytes(big[0].analysis_frames, params.segment);
  out->analysis_bytes = batch_bytes + isomap + held;
  out->clustering_bytes = held + largest_run;

  // Every capture's 18 lists of cuts, ranges and patterns (appended: up to
  // twice their size) and the bookkeeping around them.
  const uint64_t per_capture = kNodeCount * (sizeof(NodeSegments) + sizeof(std::vector<uint32_t>)) + 128;
  out->plan_bytes = rows.size() * per_capture + out->segments * 4 * sizeof(uint32_t) * kGrowth;

  // The write: one node's posting entries and, in LMDB's dirty pages, the
  // index records: a coarse copy of the features and a signature
  // per capture, a pattern list per capture and node, a posting entry per
  // segment and a representative per pattern.
  const uint64_t coarse = (analysis_frames / features::kCoarseStep + rows.size()) * leaf_dims * 2;
  // The sequence index records the analysis keeps for the write, up to a bound.
  out->plan_bytes += std::min<uint64_t>(kHeldRecordsBytes, coarse + rows.size() * kSignatureBytes);
  const uint64_t patterns = kNodeCount * sample;  // of the exact samples, at most
  const uint64_t records = coarse + rows.size() * (kSignatureBytes + kNodeCount * 96) + out->segments * 20 +
                           patterns * (descriptor_floats / kNodeCount + 16) * kFloat;
  // Its transactions hold a batch of captures' records each, or a batch of
  // postings (builder.h), or every pattern: the largest of them.
  const uint64_t captures_batch = records * kPageFill * std::min<uint64_t>(kWriteBatchSequences, rows.size()) /
                                  std::max<uint64_t>(rows.size(), 1);
  const uint64_t postings_batch = std::min<uint64_t>(kWriteBatchPostings, out->segments) * 20 * kPageFill;
  const uint64_t patterns_txn = patterns * (descriptor_floats / kNodeCount + 16) * kFloat * kPageFill;
  // The postings are gathered a node at a time (builder.cc, NodePostings):
  // one entry per segment of the node (appended), a list per pattern.
  // A batch's records are encoded before its transaction (builder.cc,
  // PrepareBatch) and held beside its dirty pages.
  const uint64_t prepared = captures_batch / kPageFill;
  out->write_bytes = per_node * sizeof(PostingEntry) * kGrowth + sample * sizeof(std::vector<PostingEntry>) +
                     std::min(kLmdbDirtyMaxBytes, std::max({captures_batch, postings_batch, patterns_txn})) +
                     prepared;

  out->heap_bytes = out->plan_bytes + std::max({out->analysis_bytes, out->clustering_bytes, out->write_bytes});
  return Status::OK();
}

uint64_t UsableMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  uint64_t bytes = pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) : 0;
  for (const char* cgroup : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    const uint64_t v = ReadNumber(cgroup);
    if (v > 0 && (bytes == 0 || v < bytes)) bytes = v;
  }
  return bytes;
}

uint64_t DefaultMemoryLimitBytes() {
  return static_cast<uint64_t>(static_cast<double>(UsableMemoryBytes()) * kDefaultMemoryLimitFraction);
}

std::string FormatBytes(uint64_t bytes) {
  const char* units[] = {"bytes", "KB", "MB", "GB", "TB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1000 && u < 4) v /= 1000, ++u;
  char text[32];
  std::snprintf(text, sizeof text, u == 0 ? "%.0f %s" : (v < 10 ? "%.1f %s" : "%.0f %s"), v, units[u]);
  return text;
}

Status CheckMemoryLimit(const IndexBuildEstimate& e, uint32_t qt_exact_limit) {
  if (e.heap_bytes <= e.limit_bytes) return Status::OK();
  std::string advice = "raise the memory limit (--memory-limit)";
  if (e.clustering_bytes >= e.analysis_bytes && e.clustering_bytes >= e.write_bytes)
    advice += " or lower the exact-QT limit (--exact-limit, now " + std::to_string(qt_exact_limit) +
              "; its QT graph takes up to " + FormatBytes(e.qt_graph_bytes) + ")";
  return Status::ResourceLimit("estimated peak memory " + FormatBytes(e.heap_bytes) +
                               " allocated is above the limit of " + FormatBytes(e.limit_bytes) +
                               "; nothing was written; " + advice);
}

}  // namespace motiondb::index
