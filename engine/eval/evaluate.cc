#include "engine/eval/evaluate.h"

#include <algorithm>
#include <unordered_map>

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

}  // namespace

Status EvaluateRanker(const Database& db, const ingest::LabelTable& labels, const EvalOptions& options,
                      const Ranker& rank, EvalReport* report) {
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
    Add(&report->classes[q->second.label], m);
    Add(&report->overall, m);
    AddPrecisionRecall(relevant_at, relevant, &report->interpolated_precision);
  }
  if (report->overall.queries)
    for (double& p : report->interpolated_precision) p /= static_cast<double>(report->overall.queries);
  for (auto& [label, m] : report->classes) Average(&m);
  Average(&report->overall);
  std::sort(latencies.begin(), latencies.end());
  if (!latencies.empty()) {
    report->latency_median_ms = latencies[latencies.size() / 2];
    report->latency_p99_ms = latencies[std::min(latencies.size() - 1, latencies.size() * 99 / 100)];
  }
  return Status::OK();
}

Status Evaluate(const Database& db, const ingest::LabelTable& labels, const EvalOptions& options,
                EvalReport* report) {
  std::vector<SequenceInfo> list;
  MOTIONDB_RETURN_IF_ERROR(db.List(&list));
  QueryOptions qo = options.query;
  qo.exclude_self = true;
  // Every scored sequence is ranked, so AP sees the whole list.
  qo.top_k = list.size();
  qo.max_candidates = options.max_candidates ? options.max_candidates : std::max<size_t>(list.size(), 1);
  auto rank = [&](uint64_t id, std::vector<uint64_t>* ranked, double* seconds) {
    std::vector<QueryHit> hits;
    QueryStats stats;
    MOTIONDB_RETURN_IF_ERROR(db.QueryStored(id, 0, UINT32_MAX, qo, &hits, &stats));
    *seconds = stats.seconds;
    for (const QueryHit& h : hits) ranked->push_back(h.id);
    return Status::OK();
  };
  return EvaluateRanker(db, labels, options, rank, report);
}

}  // namespace motiondb::eval
