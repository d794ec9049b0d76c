#include "engine/eval/evaluate.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace motiondb::eval {

namespace {

struct Item {
  uint64_t id;
  std::string label, group;  // group: the exclude column's value
};

void Add(Measures* m, const Measures& q) {
  ++m->queries;
  m->p_at_1 += q.p_at_1;
  m->p_at_10 += q.p_at_10;
  m->recall_at_10 += q.recall_at_10;
  m->r_precision += q.r_precision;
  m->map += q.map;
}

void Average(Measures* m) {
  if (!m->queries) return;
  const double n = static_cast<double>(m->queries);
  m->p_at_1 /= n, m->p_at_10 /= n, m->recall_at_10 /= n, m->r_precision /= n, m->map /= n;
}

// The measures of one ranking (ids of eligible items, best first) given the
// relevant count.
Measures Score(const std::vector<bool>& relevant_at, size_t relevant) {
  Measures m;
  m.queries = 1;
  size_t hits = 0;
  double ap = 0;
  for (size_t r = 0; r < relevant_at.size(); ++r) {
    if (relevant_at[r]) {
      ++hits;
      ap += double(hits) / double(r + 1);
    }
    if (r == 0) m.p_at_1 = hits;
    if (r + 1 == 10) m.p_at_10 = hits / 10.0, m.recall_at_10 = relevant ? double(hits) / relevant : 0;
    if (r + 1 == relevant) m.r_precision = double(hits) / relevant;
  }
  if (relevant_at.size() < 10) {
    m.p_at_10 = hits / 10.0;
    m.recall_at_10 = relevant ? double(hits) / relevant : 0;
  }
  if (relevant_at.size() < relevant) m.r_precision = relevant ? double(hits) / relevant : 0;
  m.map = relevant ? ap / relevant : 0;
  return m;
}

// Adds one ranking's interpolated precision at each of kRecallPoints recalls.
void AddPrecisionRecall(const std::vector<bool>& relevant_at, size_t relevant, std::array<double, kRecallPoints>* sum) {
  std::array<double, kRecallPoints> best{};
  size_t hits = 0;
  for (size_t r = 0; r < relevant_at.size(); ++r) {
    if (!relevant_at[r]) continue;
    ++hits;
    const double precision = double(hits) / double(r + 1);
    // Recall hits / relevant reaches every point at or below it.
    for (int i = 0; i < kRecallPoints && i * relevant <= hits * (kRecallPoints - 1); ++i)
      best[i] = std::max(best[i], precision);
  }
  for (int i = 0; i < kRecallPoints; ++i) (*sum)[i] += best[i];
}


// The median and the 99th percentile of `values` (0 when empty).
void Percentiles(std::vector<double> values, double* median, double* p99) {
  std::sort(values.begin(), values.end());
  if (values.empty()) return;
  *median = values[values.size() / 2];
  *p99 = values[std::min(values.size() - 1, values.size() * 99 / 100)];
}

// What the default query's stages did, summed over the queries.
class StageTally {
 public:
  void Add(const QueryStats& stats, const std::vector<uint64_t>& hits, const std::vector<uint64_t>& truth,
           const std::function<bool(uint64_t)>& relevant, size_t relevant_count) {
    const QueryStage* stage[3] = {&stats.index, &stats.bound, &stats.exact};
    const std::vector<uint64_t>* ids[3] = {&stats.index_ids, &stats.bound_ids, &hits};
    for (int s = 0; s < 3; ++s) {
      const std::unordered_set<uint64_t> passed(ids[s]->begin(), ids[s]->end());
      size_t top = 0, rel = 0;
      for (uint64_t id : truth) top += passed.count(id);
      for (uint64_t id : passed) rel += relevant(id);
      sums_[s].considered += static_cast<double>(stage[s]->considered);
      sums_[s].passed += static_cast<double>(stage[s]->passed);
      sums_[s].recall_top += truth.empty() ? 1.0 : double(top) / double(truth.size());
      sums_[s].recall_relevant += relevant_count ? double(rel) / double(relevant_count) : 1.0;
      ms_[s].push_back(stage[s]->seconds * 1e3);
    }
    latency_ms_.push_back(stats.seconds * 1e3);
  }

  void Report(EvalReport* report) const {
    static constexpr const char* kNames[3] = {"index", "bound", "exact"};
    const double n = static_cast<double>(std::max<size_t>(latency_ms_.size(), 1));
    for (int s = 0; s < 3; ++s) {
      StageReport r = sums_[s];
      r.name = kNames[s];
      r.considered /= n, r.passed /= n, r.recall_top /= n, r.recall_relevant /= n;
      double p99 = 0;
      Percentiles(ms_[s], &r.median_ms, &p99);
      report->stages.push_back(r);
    }
    Percentiles(latency_ms_, &report->default_latency_median_ms, &report->default_latency_p99_ms);
  }

 private:
  StageReport sums_[3];
  std::vector<double> ms_[3];
  std::vector<double> latency_ms_;
};

}  // namespace

Status EvaluateRanker(const Database& db, const ingest::LabelTable& labels, const EvalOptions& options,
                      const Ranker& rank, EvalReport* report, const Probe& probe) {
  *report = EvalReport();
  std::vector<SequenceInfo> list;
  MOTIONDB_RETURN_IF_ERROR(db.List(&list));
  std::unordered_map<uint64_t, Item> items;
  for (const SequenceInfo& info : list) {
    const Tags* tags = labels.find(info.name);
    std::string label, group;
    if (tags)
      for (const auto& [k, v] : *tags) {
        if (k == options.column) label = v;
        if (k == options.exclude_column) group = v;
      }
    if (label.empty()) {
      ++report->unlabelled;
      continue;
    }
    items[info.id] = {info.id, label, group};
  }
  if (items.empty()) return Status::InvalidArgument("no stored sequence has a '" + options.column + "' label");
  if (options.every == 0) return Status::InvalidArgument("every must be at least 1");
  std::vector<double> latencies;
  size_t labelled = 0;  // labelled sequences met so far, queried or not
  for (const SequenceInfo& info : list) {
    auto q = items.find(info.id);
    if (q == items.end() || labelled++ % options.every != 0) continue;
    auto eligible = [&](const Item& it) {
      return it.id != q->second.id && (options.exclude_column.empty() || it.group != q->second.group);
    };
    size_t relevant = 0;
    for (const auto& [id, it] : items) relevant += eligible(it) && it.label == q->second.label;
    if (relevant == 0) continue;  // nothing to find: the query says nothing
    std::vector<uint64_t> ranked;
    double seconds = 0;
    MOTIONDB_RETURN_IF_ERROR(rank(info.id, &ranked, &seconds));
    latencies.push_back(seconds * 1e3);
    std::vector<bool> relevant_at;
    for (uint64_t id : ranked) {
      auto it = items.find(id);
      if (it == items.end() || !eligible(it->second)) continue;
      relevant_at.push_back(it->second.label == q->second.label);
    }
    const Measures m = Score(relevant_at, relevant);
    if (probe) {
      auto is_relevant = [&](uint64_t id) {
        auto it = items.find(id);
        return it != items.end() && eligible(it->second) && it->second.label == q->second.label;
      };
      MOTIONDB_RETURN_IF_ERROR(probe(info.id, ranked, is_relevant, relevant));
    }
    Add(&report->classes[q->second.label], m);
    Add(&report->overall, m);
    AddPrecisionRecall(relevant_at, relevant, &report->interpolated_precision);
  }
  if (report->overall.queries)
    for (double& p : report->interpolated_precision) p /= static_cast<double>(report->overall.queries);
  for (auto& [label, m] : report->classes) Average(&m);
  Average(&report->overall);
  Percentiles(latencies, &report->latency_median_ms, &report->latency_p99_ms);
  return Status::OK();
}

Status Evaluate(const Database& db, const ingest::LabelTable& labels, const EvalOptions& options,
                EvalReport* report) {
  std::vector<SequenceInfo> list;
  MOTIONDB_RETURN_IF_ERROR(db.List(&list));
  if (options.stage_top_k == 0) return Status::InvalidArgument("stage_top_k must be at least 1");
  QueryOptions qo = options.query;
  qo.exclude_self = true;
  // Every candidate is ranked, so AP sees the whole list.
  qo.top_k = std::max<size_t>(list.size(), 1);
  qo.max_candidates = options.max_candidates;
  auto rank = [&](uint64_t id, std::vector<uint64_t>* ranked, double* seconds) {
    std::vector<QueryHit> hits;
    QueryStats stats;
    MOTIONDB_RETURN_IF_ERROR(db.QueryStored(id, 0, UINT32_MAX, qo, &hits, &stats));
    *seconds = stats.seconds;
    for (const QueryHit& h : hits) ranked->push_back(h.id);
    return Status::OK();
  };
  // The same query as a default one: the best stage_top_k, the default cap.
  QueryOptions dq = options.query;
  dq.exclude_self = true;
  dq.top_k = options.stage_top_k;
  dq.trace = true;
  StageTally tally;
  // The index's own ranking is also cut at kIndexCuts against the default
  // (exact) query's hits.
  QueryOptions eq = dq;
  eq.exact = true;
  eq.trace = false;
  const bool cuts = !options.query.exact;
  std::vector<CutReport> index_cuts;  // summed over the queries (EvaluateRanker starts *report afresh)
  if (cuts)
    for (size_t n : kIndexCuts) index_cuts.push_back({.candidates = n});
  size_t cut_queries = 0;
  auto probe = [&](uint64_t id, const std::vector<uint64_t>& ranked, const std::function<bool(uint64_t)>& relevant,
                   size_t relevant_count) {
    std::vector<QueryHit> hits;
    QueryStats stats;
    MOTIONDB_RETURN_IF_ERROR(db.QueryStored(id, 0, UINT32_MAX, dq, &hits, &stats));
    std::vector<uint64_t> ids;
    for (const QueryHit& h : hits) ids.push_back(h.id);
    const std::vector<uint64_t> truth(ranked.begin(), ranked.begin() + std::min(ranked.size(), dq.top_k));
    tally.Add(stats, ids, truth, relevant, relevant_count);
    if (!cuts) return Status::OK();
    MOTIONDB_RETURN_IF_ERROR(db.QueryStored(id, 0, UINT32_MAX, eq, &hits, &stats));
    std::unordered_set<uint64_t> exact;
    for (const QueryHit& h : hits) exact.insert(h.id);
    for (CutReport& c : index_cuts) {
      size_t top = 0, rel = 0;
      for (size_t r = 0; r < std::min(c.candidates, ranked.size()); ++r)
        top += exact.count(ranked[r]), rel += relevant(ranked[r]);
      c.recall_top += exact.empty() ? 1.0 : double(top) / double(exact.size());
      c.recall_relevant += relevant_count ? double(rel) / double(relevant_count) : 1.0;
    }
    ++cut_queries;
    return Status::OK();
  };
  MOTIONDB_RETURN_IF_ERROR(EvaluateRanker(db, labels, options, rank, report, probe));
  tally.Report(report);
  for (CutReport& c : index_cuts) {
    c.recall_top /= double(std::max<size_t>(cut_queries, 1));
    c.recall_relevant /= double(std::max<size_t>(cut_queries, 1));
  }
  report->index_cuts = std::move(index_cuts);
  return Status::OK();
}

}  // namespace motiondb::eval
