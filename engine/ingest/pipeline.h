// The ingest pipeline behind IngestFiles, for any source of captures (files,
// or the generated corpora of the benchmarks): captures are prepared
// (Database::Prepare: parse, body map, hash, compression, analysis) on every
// core and stored in order by one writer, every capture ready when the
// previous commit ended in one transaction (motiondb/ingest.h says what that
// means for a crash).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "motiondb/database.h"
#include "motiondb/ingest.h"
#include "motiondb/status.h"

namespace motiondb::ingest {

// One capture on its way through: its outcome so far and, when that is OK,
// what the writer stores.
struct PipelineItem {
  FileOutcome outcome;
  PreparedCapture prepared;
};

// Runs jobs 0 .. count-1. `prepare(i, items)`, called on a worker thread (or
// the calling one), appends job i's captures to *items, each with its outcome
// and, when the outcome is OK, its prepared capture. The calling thread
// stores them in job order, at most kMaxGroupCaptures / kMaxGroupBytes per
// transaction, fills each outcome's result and status, and calls
// `report(item, i)` for every item of job i once its transaction committed
// (or failed), in order. Workers run at most a few groups ahead of the
// writer, so memory holds that many captures. The database failing stops the
// pipeline: a capture whose preparation set outcome.stops (it found the
// database damaged or failing), or the first capture whose transaction
// failed (stops is set on it; a failed group is stored again one capture per
// transaction first), is reported last; the captures after it are neither
// stored nor reported. Returns that capture's status (OK when
// nothing stopped the run).
Status RunIngestPipeline(Database& db, size_t count,
                         const std::function<void(size_t, std::vector<PipelineItem>*)>& prepare,
                         const std::function<void(const PipelineItem&, size_t)>& report);

}  // namespace motiondb::ingest
