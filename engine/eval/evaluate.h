// Built-in evaluation (`motiondb eval`): leave-one-out retrieval over a
// labelled database, scored per class as in the paper's Table 2 plus the
// standard ranking measures.
//
// Every labelled sequence (or every `every`-th, EvalOptions) is a query
// (QueryStored over all its frames, itself left out). The relevant items are
// the other sequences with the same label.
// With `exclude_column` set (e.g. "style"), items sharing the query's value in
// that column are left out of both the ranking and the relevant set — the
// cross-style protocol, which hides near-duplicate takes.
//
// Measures per query, averaged per class and overall:
//   P@1, P@10       share of relevant items among the first 1 / 10 hits
//   recall@10       share of the relevant items found in the first 10
//   R-precision     share of relevant items among the first R (R = relevant count)
//   AP              average precision over the whole ranking (items never
//                   retrieved count as ranked last); mAP is its mean
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "engine/ingest/labels.h"
#include "motiondb/database.h"

namespace motiondb::eval {

struct EvalOptions {
  std::string column = "content";
  std::string exclude_column;  // empty: none
  QueryOptions query;          // node, alpha, rerank; top_k and max_candidates are set below
  // Query only every `every`-th labelled sequence (in id order, starting with
  // the first; 1 = all): a fixed sample for a database too large to query
  // whole (at 100,000 captures a leave-one-out pass is ~7 hours). Every
  // labelled sequence still competes and counts as relevant.
  uint32_t every = 1;
  // Score at most this many candidates per query, as a plain query does
  // (QueryOptions::max_candidates); relevant items left unscored count as
  // ranked last. 0: every stored sequence is scored, so AP sees the whole
  // ranking. Not used by EvaluateRanker's other methods.
  size_t max_candidates = 0;
};

struct Measures {
  size_t queries = 0;
  double p_at_1 = 0, p_at_10 = 0, recall_at_10 = 0, r_precision = 0, map = 0;
};

struct EvalReport {
  std::map<std::string, Measures> classes;
  Measures overall;
  double latency_median_ms = 0, latency_p99_ms = 0;
  size_t unlabelled = 0;  // stored sequences without a label (not queried, never relevant)
};

// Evaluates motiondb's own retrieval (QueryStored with options.query).
Status Evaluate(const Database& db, const ingest::LabelTable& labels, const EvalOptions& options,
                EvalReport* report);

// A retrieval method under evaluation: for stored query `id`, the stored
// sequences best first (the query itself and unlabelled ids are ignored; a
// relevant item missing from the ranking counts as ranked last) and the
// seconds the query took (its latency).
using Ranker = std::function<Status(uint64_t id, std::vector<uint64_t>* ranked, double* seconds)>;

// The same protocol and measures for any method (options.query is not used):
// the DTW baseline and Evaluate both go through it. A ranker error stops the
// evaluation and is returned.
Status EvaluateRanker(const Database& db, const ingest::LabelTable& labels, const EvalOptions& options,
                      const Ranker& rank, EvalReport* report);

}  // namespace motiondb::eval
