// The peak memory of an index build, estimated before it starts, and the
// limit it is held to (`index build --memory-limit`, IndexBuildOptions).
//
// The estimate follows what the build (builder.h) holds at each of its
// phases, from what drives it:
//   * segments: a node's clips last at least min_clip_seconds (segment.h), so
//     a capture of d seconds has at most d / min_clip_seconds of them per
//     node; the stored frame counts and frame times bound them all;
//   * analysis: one batch of captures (8 per thread) decoded, their features
//     and ISOMAP's working set, while the exact samples' descriptors (one
//     row of the node's descriptor width per segment) accumulate;
//   * clustering: those descriptors and the largest exact-QT run, whose
//     threshold graph is taken with every pair of its qt_exact_limit
//     segments within the diameter (its worst case, a node that holds still);
//   * every segment's cuts, ranges and pattern, held until the write;
//   * the write: one node's postings at a time, and LMDB's dirty pages of
//     its largest transaction (a batch of captures' records, of postings, or
//     every pattern; builder.h), which stay in memory until it commits;
//   * the database file: the build reads every sequence and skeleton record
//     through the map, and the frames of kDropMappedEvery captures at a time
//     before it unmaps them (builder.h), so those pages count in the
//     resident set (they are page cache, not allocations); or, emptying a
//     slot, one index table at a time (the largest counts).
// Each part is an upper bound of the same allocation in the build; the
// limit applies to the allocations (heap_bytes), since the mapped pages are
// reclaimable. docs/experiments.md compares the estimate with measured RSS.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/index/params.h"
#include "engine/store/lmdb_env.h"
#include "motiondb/database.h"
#include "motiondb/status.h"

namespace motiondb::index {

// The estimate for building an index of the sequences stored as of `txn` with
// `params` on `threads` worker threads; out->limit_bytes is left as it was.
Status EstimateBuildMemory(const store::Txn& txn, const IndexParams& params, int threads, IndexBuildEstimate* out);

// The memory this process may use: physical memory, or its cgroup's limit
// (v2 memory.max, v1 memory.limit_in_bytes) when that is lower.
uint64_t UsableMemoryBytes();

// kDefaultMemoryLimitFraction of UsableMemoryBytes().
uint64_t DefaultMemoryLimitBytes();

// OK, or ResourceLimit naming the estimate, the limit and what to do, when
// the estimate's heap_bytes is above its limit_bytes.
Status CheckMemoryLimit(const IndexBuildEstimate& estimate, uint32_t qt_exact_limit);

// "1.5 GB", "310 MB", "12 KB": a byte count for people.
std::string FormatBytes(uint64_t bytes);

}  // namespace motiondb::index
