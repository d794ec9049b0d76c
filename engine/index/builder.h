// Building the whole index from the stored captures (`motiondb index build`).
//
// The heavy work (features, ISOMAP, QT) runs on a read snapshot; then the
// index is written into the slot of the index tables readers do not use, in
// transactions of bounded size, and a last transaction makes it the index
// (builder.cc, "The write"). Captures ingested or removed in between are
// caught up: on later snapshots while the writer lock is free, and finally
// inside the last transaction, so the build finishes under a steady stream
// of ingests and the published index always describes exactly the sequences
// stored with it. A capture caught up joins the patterns as
// the segments outside the exact sets do (below), so only a quiescent
// database gives the build's deterministic result.
//
// Captures are analysed in a hash order of their ids. Each node's patterns come
// from exact QT over the segments of the longest prefix of that order within
// params.qt_exact_limit (all of them for most collections). Every segment
// outside it then joins its nearest pattern within the join distance, as at
// ingest, or waits with the other leftovers of its node for a QT round of at
// most qt_exact_limit segments that adds their patterns. So the cost beyond
// the limit is linear in the captures, and no pattern is looser than QT's.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/index/params.h"
#include "engine/store/lmdb_env.h"
#include "motiondb/database.h"
#include "motiondb/status.h"

namespace motiondb::index {

// How many captures' records (segments, signature, summary, 18 pattern
// lists) one write transaction holds: 1,024 at 100,000 synthetic captures is
// ~15 MB of dirty pages, far below LMDB's 512 MB before it spills, and ~100
// commits of a few ms each.
inline constexpr size_t kWriteBatchSequences = 1024;
// Posting entries per write transaction: 2^20 of them are 2-4 MB of varints
// in the records, the size of a few batches of captures.
inline constexpr size_t kWriteBatchPostings = size_t{1} << 20;

// The build reads every capture's frames once, through the map: every this
// many captures it unmaps the pages read (Env::DropMappedPages), so its
// resident set holds ~13 MB of them at 100,000 synthetic captures (1.3 GB of
// frame pages) instead of the whole file; the pages stay in the page cache.
inline constexpr size_t kDropMappedEvery = 1024;

// The analysis keeps the sequence index records of the captures it analyses
// first (in sample order) up to this many bytes, so the write need not
// decode their frames and compute their features again (that was 90 % of the
// write's CPU at 10,000 synthetic captures); the rest are recomputed before
// their write transaction, on every core. 192 MB holds ~12,800 captures of
// `motiondb synth`'s ~220 frames (~15 KB of records each: 10.8 KB of coarse
// features, a 4 KB signature) and keeps a build of 100,000 of them (1.67 GB
// estimated before) below 2 GB.
inline constexpr size_t kHeldRecordsBytes = size_t{192} << 20;

// What a build did: the public report (motiondb/database.h), filled here.
using BuildReport = IndexBuildReport;

// (done, total, stage) where stage is "analyse", "cluster", "catch up",
// "write" (called after each write transaction of the captures' records) or
// "postings" (0 after the patterns' transaction, then n after node n's
// postings).
using BuildProgress = std::function<void(size_t, size_t, const char*)>;

// `threads`: the analysis workers (0: one per core); the result does not
// depend on it. `write_batch`: captures per write transaction (0:
// kWriteBatchSequences); neither changes the index written.
Status BuildIndex(store::Env& env, const IndexParams& params, const BuildProgress& progress,
                  BuildReport* report, int threads = 0, size_t write_batch = 0);

}  // namespace motiondb::index
