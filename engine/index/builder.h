// Building the whole index from the stored captures (`motiondb index build`).
//
// The heavy work (features, ISOMAP, QT) runs on a read snapshot; then one write
// transaction replaces every index record. Captures ingested or removed in
// between are caught up: on later snapshots while the writer lock is free,
// and finally inside the write transaction, so the build finishes under a
// steady stream of ingests and the committed index always describes exactly
// the sequences stored with it. A capture caught up joins the patterns as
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

// What a build did: the public report (motiondb/database.h), filled here.
using BuildReport = IndexBuildReport;

// (done, total, stage) where stage is "analyse", "cluster", "catch up" or "write".
using BuildProgress = std::function<void(size_t, size_t, const char*)>;

// `threads`: the analysis workers (0: one per core); the result does not
// depend on it.
Status BuildIndex(store::Env& env, const IndexParams& params, const BuildProgress& progress,
                  BuildReport* report, int threads = 0);

}  // namespace motiondb::index
