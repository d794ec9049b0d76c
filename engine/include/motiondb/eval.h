// Retrieval evaluation (`motiondb eval`): leave-one-out retrieval over a
// labelled database, scored per class as in the paper's Table 2 plus the
// standard ranking measures, for motiondb's own retrieval and for the
// brute-force DTW baseline it is compared against.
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
//
// Each query ranks the whole database (top_k = all; every indexed sequence a
// candidate unless max_candidates says otherwise). Evaluate also runs each
// query as a default query would (the best stage_top_k, QueryOptions'
// candidate cap) and reports what each of its stages did (EvalReport::stages):
// how many it considered and passed on, its time, and its recall: the share
// of the whole ranking's first stage_top_k, and of all relevant items, that
// the stage passed on.
//
// Thread safety: each call reads the database through its own snapshots and
// may run beside other readers and writers; results are plain values.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "motiondb/database.h"
#include "motiondb/ingest.h"
#include "motiondb/motion.h"
#include "motiondb/query.h"
#include "motiondb/status.h"

namespace motiondb::eval {

struct EvalOptions {
  std::string column = "content";
  std::string exclude_column;  // empty: none
  QueryOptions query;          // node, alpha, exact, where; the default query's max_candidates
  // Query only every `every`-th labelled sequence (in id order, starting with
  // the first; 1 = all): a fixed sample for a database too large to query
  // whole (at 100,000 captures a leave-one-out pass is ~7 hours). Every
  // labelled sequence still competes and counts as relevant.
  uint32_t every = 1;
  // Rank at most this many candidates per query (QueryOptions::max_candidates);
  // relevant items left out count as ranked last. 0: every indexed sequence
  // is a candidate, so AP sees the whole ranking. Not used by the baseline.
  size_t max_candidates = 0;
  // The k of the default query whose stages are reported.
  size_t stage_top_k = 10;
};

// One stage of the default query, averaged over the queries (see above).
struct StageReport {
  std::string name;               // "index", "bound", "exact"
  double considered = 0, passed = 0;
  double median_ms = 0;
  double recall_top = 0;          // of the whole ranking's first stage_top_k
  double recall_relevant = 0;     // of all relevant items
};

// With QueryOptions::exact = false (the index's own ranking), what a
// candidate stage cut at `candidates` from that ranking would keep, averaged
// over the queries: the share of the exact stage's best stage_top_k (the
// default query's hits) and of all relevant items within its first
// `candidates`.
struct CutReport {
  size_t candidates = 0;
  double recall_top = 0;
  double recall_relevant = 0;
};
// The cuts reported: the few hundred candidates an exact stage could afford
// to visit at 100,000 captures, and a thousand.
inline constexpr size_t kIndexCuts[] = {100, 300, 1000};

struct Measures {
  size_t queries = 0;
  double p_at_1 = 0, p_at_10 = 0, recall_at_10 = 0, r_precision = 0, map = 0;
};

// The precision-recall curve: 11-point interpolated precision (at recall 0,
// 0.1, ..., 1: the best precision at that recall or beyond), averaged over the
// queries. A recall the ranking never reaches has precision 0, as AP counts it.
inline constexpr int kRecallPoints = 11;

struct EvalReport {
  std::map<std::string, Measures> classes;
  Measures overall;
  std::array<double, kRecallPoints> interpolated_precision{};
  double latency_median_ms = 0, latency_p99_ms = 0;
  size_t unlabelled = 0;  // stored sequences without a label (not queried, never relevant)
  // Evaluate only: the default query's stages and latency (see above).
  std::vector<StageReport> stages;
  double default_latency_median_ms = 0, default_latency_p99_ms = 0;
  // Evaluate of the index's own ranking only (query.exact = false): one per
  // kIndexCuts.
  std::vector<CutReport> index_cuts;
};

// Evaluates motiondb's own retrieval (QueryStored with options.query).
Status Evaluate(const Database& db, const ingest::LabelTable& labels, const EvalOptions& options,
                EvalReport* report);

// ---- The baseline: brute-force k-NN by multivariate DTW on heading-normalised
// joint positions at kBaselineFps (the features and the distance are defined
// in engine/eval/dtw_baseline.h) ----

// 10 fps keeps the 0.5-3 Hz band of everyday movement (gait at ~1 stride/s,
// waving at 2-3 Hz) below the 5 Hz Nyquist limit, and makes full DTW 9x
// cheaper than at the 30 fps of most captures. The reference figures
// were measured at this rate.
inline constexpr double kBaselineFps = 10.0;

struct BaselineOptions {
  Node node = Node::kBody;   // whose points are compared (all points for kBody)
  bool root_motion = false;  // append the root-motion columns
  float band = 1.0f;         // Sakoe-Chiba band as in query::DtwOptions; >= 1: full DTW
};

// What EvaluateDtwBaseline did besides the report.
struct BaselineRun {
  size_t sequences = 0;               // featurised
  double feature_seconds = 0;         // computing every sequence's features
  std::vector<std::string> skipped;   // as DtwBaseline::skipped()
};

// The protocol and measures above (`options`; its query field is not used)
// with the baseline of `baseline` as the method: the features of every stored
// sequence, then one brute-force k-NN query per labelled sequence. Latency is
// the k-NN search alone (the distances to every other sequence and the sort):
// a stored query's features are computed beforehand, like an index.
Status EvaluateDtwBaseline(const Database& db, const ingest::LabelTable& labels, const EvalOptions& options,
                           const BaselineOptions& baseline, EvalReport* report, BaselineRun* run);

}  // namespace motiondb::eval
