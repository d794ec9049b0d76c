#include "engine/query/similarity.h"

#include <algorithm>
#include <cstdint>

namespace motiondb::query {

namespace {

// A segment is at least one frame long; see the header for why an empty or
// inverted range still weighs one frame.
float FrameWeight(const FrameRange& r) { return static_cast<float>(std::max<uint32_t>(r.size(), 1)); }

// Stored symbols may follow the previous run's occurrence after at most this
// many more symbols than the query skipped between the two runs: a segmenter
// disagreement at a join adds or removes one cut, i.e. one symbol.
constexpr int64_t kExtraGapSymbols = 1;

// Fibonacci hashing: the top bits of s·2^32/φ spread consecutive ids evenly.
size_t HashSlot(Symbol s, uint32_t shift) { return (s * 0x9E3779B1u) >> shift; }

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
  // At most half the slots used: linear probing then averages under two probes.
  uint32_t bits = 3;
  while ((size_t{1} << bits) < 2 * distinct_.size()) ++bits;
  slot_.assign(size_t{1} << bits, 0);
  slot_shift_ = 32 - bits;
  for (size_t d = 0; d < distinct_.size(); ++d) {
    size_t h = HashSlot(distinct_[d], slot_shift_);
    while (slot_[h] != 0) h = (h + 1) & (slot_.size() - 1);
    slot_[h] = static_cast<uint32_t>(d + 1);
  }
}

int64_t QueryScorer::DistinctIndex(Symbol s) const {
  for (size_t h = HashSlot(s, slot_shift_);; h = (h + 1) & (slot_.size() - 1)) {
    if (slot_[h] == 0) return -1;
    if (distinct_[slot_[h] - 1] == s) return slot_[h] - 1;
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
  // Where each query symbol first and last occurs: a query position whose
  // symbol is absent cannot start a run (no scan at all), and a run starting
  // with it lies between its first occurrence and its last occurrence plus the
  // rest of the query (the scan covers only that).
  constexpr uint32_t kAbsent = UINT32_MAX;
  first_position_.assign(distinct_.size(), kAbsent);
  last_position_.assign(distinct_.size(), 0);
  for (size_t j = 0; j < stored.size(); ++j) {
    const int64_t d = DistinctIndex(stored[j]);
    if (d < 0) continue;
    if (first_position_[d] == kAbsent) first_position_[d] = static_cast<uint32_t>(j);
    last_position_[d] = static_cast<uint32_t>(j);
  }
  runs_.clear();
  occurrence_.clear();
  const std::span<const Symbol> query(query_);
  for (size_t i = 0; i < query.size();) {
    const uint32_t from = first_position_[distinct_index_[i]];
    if (from == kAbsent) {
      ++i;
      continue;
    }
    const size_t to = std::min(stored.size(), last_position_[distinct_index_[i]] + query.size() - i);
    // The longest piece of the query from i, and every placement of it (for
    // the chaining below), in one KMP scan.
    const size_t length = KmpLongestPrefixOccurrences(stored.subspan(from, to - from), query.subspan(i),
                                                      suffix_table_[i], &starts_);
    Run run;
    run.query_begin = static_cast<uint32_t>(i);
    run.length = static_cast<uint32_t>(length);
    for (size_t k = i; k < i + length; ++k) run.weight += weight_[k];
    run.first_occurrence = static_cast<uint32_t>(occurrence_.size());
    for (size_t s : starts_) {
      Occurrence o;
      o.start = static_cast<uint32_t>(from + s);
      occurrence_.push_back(o);
    }
    run.end_occurrence = static_cast<uint32_t>(occurrence_.size());
    runs_.push_back(run);
    i += length;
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
