// EvaluateRanker: the leave-one-out protocol and measures of motiondb/eval.h
// for any retrieval method, so motiondb's own retrieval (Evaluate) and the DTW
// baseline (EvaluateDtwBaseline) are scored by one implementation.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "motiondb/database.h"
#include "motiondb/eval.h"
#include "motiondb/ingest.h"

namespace motiondb::eval {

// A retrieval method under evaluation: for stored query `id`, the stored
// sequences best first (the query itself and unlabelled ids are ignored; a
// relevant item missing from the ranking counts as ranked last) and the
// seconds the query took (its latency).
using Ranker = std::function<Status(uint64_t id, std::vector<uint64_t>* ranked, double* seconds)>;

// Called after each query with its ranking and which items are relevant to
// it (eligible and of its label), so a method can measure more of itself.
using Probe = std::function<Status(uint64_t id, const std::vector<uint64_t>& ranked,
                                   const std::function<bool(uint64_t)>& relevant, size_t relevant_count)>;

// The same protocol and measures for any method (options.query is not used):
// the DTW baseline and Evaluate both go through it. A ranker or probe error
// stops the evaluation and is returned.
Status EvaluateRanker(const Database& db, const ingest::LabelTable& labels, const EvalOptions& options,
                      const Ranker& rank, EvalReport* report, const Probe& probe = nullptr);

}  // namespace motiondb::eval
