#include "engine/query/similarity.h"

#include <algorithm>

namespace motiondb::query {

namespace {

// A segment is at least one frame long; see the header for why an empty or
// inverted range still weighs one frame.
float FrameWeight(const FrameRange& r) { return static_cast<float>(std::max<uint32_t>(r.size(), 1)); }

// Stored symbols may follow the previous run's occurrence after at most this
// many more symbols than the query skipped between the two runs: a segmenter
// disagreement at a join adds or removes one cut, i.e. one symbol.
constexpr int64_t kExtraGapSymbols = 1;

}  // namespace

QueryScorer::QueryScorer(PatternListView query, SimilarityOptions options)
    : options_(std::move(options)) {
  const size_t m = query.size();
  query_.resize(m);
  weight_.resize(m);
  for (size_t i = 0; i < m; ++i) {
    query_[i] = options_.symbol_class ? options_.symbol_class(query.symbols[i]) : query.symbols[i];
    weight_[i] = FrameWeight(query.ranges[i]);
    total_weight_ += weight_[i];
    if (i > 0) total_transition_weight_ += weight_[i - 1] + weight_[i];
  }
  // Every run starts at some query position and matches a prefix of the suffix
  // there, so one table per suffix serves every stored string.
  suffix_table_.reserve(m);
  for (size_t i = 0; i < m; ++i) suffix_table_.push_back(KmpTable(std::span(query_).subspan(i)));
  distinct_ = query_;
  std::sort(distinct_.begin(), distinct_.end());
  distinct_.erase(std::unique(distinct_.begin(), distinct_.end()), distinct_.end());
  distinct_index_.resize(m);
  for (size_t i = 0; i < m; ++i) {
    distinct_index_[i] = static_cast<uint32_t>(
        std::lower_bound(distinct_.begin(), distinct_.end(), query_[i]) - distinct_.begin());
  }
}

SimilarityResult QueryScorer::Score(PatternListView stored) {
  if (query_.empty() || stored.size() == 0) return {};
  std::span<const Symbol> text = stored.symbols.first(stored.size());
  if (options_.symbol_class) {
    mapped_stored_.resize(text.size());
    for (size_t j = 0; j < text.size(); ++j) mapped_stored_[j] = options_.symbol_class(text[j]);
    text = mapped_stored_;
  }
  if (!FindRuns(text)) return {};
  ChainRuns();
  return Summarise(stored);
}

bool QueryScorer::FindRuns(std::span<const Symbol> stored) {
  // Which query symbols occur at all: a query position whose symbol is absent
  // cannot start a run, and skipping it saves a scan of the stored string.
  present_.assign(distinct_.size(), 0);
  for (Symbol s : stored) {
    auto it = std::lower_bound(distinct_.begin(), distinct_.end(), s);
    if (it != distinct_.end() && *it == s) present_[it - distinct_.begin()] = 1;
  }
  runs_.clear();
  occurrence_.clear();
  const std::span<const Symbol> query(query_);
  for (size_t i = 0; i < query.size();) {
    if (!present_[distinct_index_[i]]) {
      ++i;
      continue;
    }
    const std::span<const uint32_t> table(suffix_table_[i]);
    const PrefixMatch longest = KmpLongestPrefix(stored, query.subspan(i), table);
    Run run;
    run.query_begin = static_cast<uint32_t>(i);
    run.length = static_cast<uint32_t>(longest.length);
    for (size_t k = i; k < i + longest.length; ++k) run.weight += weight_[k];
    // Every placement of the run, for the chaining below. None lies before the
    // leftmost one KmpLongestPrefix found.
    starts_.clear();
    KmpFindAll(stored.subspan(longest.start), query.subspan(i, longest.length),
               table.first(longest.length), &starts_);
    run.first_occurrence = static_cast<uint32_t>(occurrence_.size());
    for (size_t s : starts_) {
      Occurrence o;
      o.start = static_cast<uint32_t>(longest.start + s);
      occurrence_.push_back(o);
    }
    run.end_occurrence = static_cast<uint32_t>(occurrence_.size());
    runs_.push_back(run);
    i += longest.length;
  }
  return !runs_.empty();
}

// Dynamic programme over placements: a chain links runs that are consecutive in
// the query and placed in order in the stored string, with a stored gap at most
// kExtraGapSymbols longer than the query's gap. A placement's chain weight is
// its run's weight plus the best compatible chain ending in the previous run.
void QueryScorer::ChainRuns() {
  for (size_t k = 0; k < runs_.size(); ++k) {
    const Run& run = runs_[k];
    for (uint32_t o = run.first_occurrence; o < run.end_occurrence; ++o) {
      Occurrence& here = occurrence_[o];
      here.chain_start = here.start;
      here.chain_weight = run.weight;
      if (k == 0) continue;
      const Run& prev = runs_[k - 1];
      const int64_t query_gap = run.query_begin - (prev.query_begin + prev.length);
      // Compatible previous starts p: p + prev.length <= here.start and
      // here.start - (p + prev.length) <= query_gap + kExtraGapSymbols.
      const int64_t hi = static_cast<int64_t>(here.start) - prev.length;
      const int64_t lo = hi - query_gap - kExtraGapSymbols;
      if (hi < 0) continue;
      auto first = std::lower_bound(
          occurrence_.begin() + prev.first_occurrence, occurrence_.begin() + prev.end_occurrence, lo,
          [](const Occurrence& a, int64_t v) { return static_cast<int64_t>(a.start) < v; });
      const Occurrence* best = nullptr;
      for (auto it = first; it != occurrence_.begin() + prev.end_occurrence && it->start <= hi; ++it) {
        if (best == nullptr || it->chain_weight > best->chain_weight) best = &*it;
      }
      if (best != nullptr) {
        here.chain_weight += best->chain_weight;
        here.chain_start = best->chain_start;
      }
    }
  }
}

SimilarityResult QueryScorer::Summarise(PatternListView stored) const {
  SimilarityResult result;
  float covered = 0.0f;
  float transitions = 0.0f;
  const Occurrence* best = nullptr;
  uint32_t best_end = 0;
  for (const Run& run : runs_) {
    covered += run.weight;
    for (uint32_t i = run.query_begin + 1; i < run.query_begin + run.length; ++i) {
      transitions += weight_[i - 1] + weight_[i];
    }
    // Heaviest chain; ties go to the earliest start, then the earliest end,
    // so the result does not depend on the order of the scan.
    for (uint32_t o = run.first_occurrence; o < run.end_occurrence; ++o) {
      const Occurrence& c = occurrence_[o];
      const uint32_t end = c.start + run.length;
      const bool better = best == nullptr || c.chain_weight > best->chain_weight ||
                          (c.chain_weight == best->chain_weight &&
                           (c.chain_start < best->chain_start ||
                            (c.chain_start == best->chain_start && end < best_end)));
      if (better) {
        best = &c;
        best_end = end;
      }
    }
  }
  result.coverage = std::min(1.0f, covered / total_weight_);
  // A one-symbol query has no transitions; its presence is all there is to check.
  result.order = total_transition_weight_ > 0
                     ? std::min(1.0f, transitions / total_transition_weight_)
                     : result.coverage;
  result.score = 0.5f * (result.coverage + result.order);
  result.symbol_begin = best->chain_start;
  result.symbol_end = best_end;
  // Span of the chain's frames; min/max rather than first/last so that ranges out
  // of order in a malformed list still give a valid range.
  result.range = stored.ranges[result.symbol_begin];
  for (uint32_t j = result.symbol_begin; j < result.symbol_end; ++j) {
    result.range.begin = std::min(result.range.begin, stored.ranges[j].begin);
    result.range.end = std::max(result.range.end, stored.ranges[j].end);
  }
  result.range.end = std::max(result.range.end, result.range.begin);
  return result;
}

SimilarityResult PatternSimilarity(PatternListView query, PatternListView stored,
                                   const SimilarityOptions& options) {
  return QueryScorer(query, options).Score(stored);
}

float MutualSimilarity(PatternListView a, PatternListView b, const SimilarityOptions& options) {
  return std::min(PatternSimilarity(a, b, options).score, PatternSimilarity(b, a, options).score);
}

}  // namespace motiondb::query
