// Similarity of a query pattern list to a stored one, computed with KMP
// (docs/design.md#queries; the exact definition is in engine/query/README.md,
// section "Similarity").
//
// Both strings are pattern lists of one body node: pattern ids, each tied to the
// frame range [begin, end) of the segment it stands for. In short: the query is
// cut greedily, left to right, into the longest pieces that KMP finds in the
// stored string ("runs"); the score is the mean of
//   coverage  the share of the query's frames inside runs, and
//   order     the share of the query's transitions (adjacent symbol pairs,
//             weighted by the frames they join) inside a single run,
// so a contiguous match counts more than the same symbols scattered. The stored
// string is used as a dictionary: a short stored cycle may cover several query
// cycles, and a long stored sequence containing the whole query scores 1 (query
// by example looks for the query *inside* longer captures). The matching frame
// range is the stored span of the heaviest chain of runs that follow each other
// in both strings.
//
// Score is in [0, 1]: 1 when the stored string contains the query contiguously,
// 0 when they share no symbol, and 0 when either string is empty (no evidence).
// Cost per stored string: O(|S| log |Q| + R * |S|) for R runs, bounded by
// O(|Q| * |S|); the query's KMP tables are built once in the QueryScorer.
//
// Optional soft equality: SimilarityOptions::symbol_class maps each pattern id to
// a class id (e.g. the merged cluster of QT's second pass) and symbols match when
// their classes are equal. It must be a function (an equivalence), because KMP's
// failure table relies on equality being transitive; a pairwise "near" relation
// is not, so it is deliberately not offered.
//
// REQUIRES: symbols.size() == ranges.size() in every PatternListView (extra
// entries of the longer span are ignored). A symbol whose range is empty or
// inverted weighs one frame: a segment is at least one frame long, so this only
// keeps malformed input from dividing by zero.
//
// Thread safety: a QueryScorer keeps scratch buffers, so Score() needs exclusive
// access; use one scorer per thread (copying one is cheap). The free functions
// are pure.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "engine/query/kmp.h"

namespace motiondb::query {

// Frames [begin, end) of a sequence.
struct FrameRange {
  uint32_t begin = 0;
  uint32_t end = 0;
  bool empty() const { return end <= begin; }
  uint32_t size() const { return empty() ? 0 : end - begin; }
  friend bool operator==(const FrameRange&, const FrameRange&) = default;
};

// A view of one node's pattern list. The caller owns the memory.
struct PatternListView {
  std::span<const Symbol> symbols;
  std::span<const FrameRange> ranges;  // ranges[i] is the segment of symbols[i]
  size_t size() const { return std::min(symbols.size(), ranges.size()); }
};

struct SimilarityOptions {
  // Optional: symbols match when their classes are equal (see above). Empty:
  // exact pattern ids.
  std::function<Symbol(Symbol)> symbol_class;
};

struct SimilarityResult {
  float score = 0.0f;     // (coverage + order) / 2, in [0, 1]
  float coverage = 0.0f;  // share of query frames matched
  float order = 0.0f;     // share of query transition weight matched contiguously
  // The best-matching part of the stored string: its symbols [symbol_begin,
  // symbol_end) and their frames. Empty (all zero) when score == 0.
  uint32_t symbol_begin = 0;
  uint32_t symbol_end = 0;
  FrameRange range;
};

// Scores many stored strings against one query; the query's per-suffix KMP
// tables and frame weights are built once here.
class QueryScorer {
 public:
  explicit QueryScorer(PatternListView query, SimilarityOptions options = {});

  SimilarityResult Score(PatternListView stored);

 private:
  // A maximal piece of the query found in the stored string, with every stored
  // position where it occurs (a slice of occurrence_ below).
  struct Run {
    uint32_t query_begin = 0;
    uint32_t length = 0;
    float weight = 0.0f;  // query frames covered
    uint32_t first_occurrence = 0;
    uint32_t end_occurrence = 0;
  };
  // One placement of a run in the stored string, and the best chain ending in it.
  struct Occurrence {
    uint32_t start = 0;        // stored symbol index of the run's first symbol
    uint32_t chain_start = 0;  // stored symbol index where the chain begins
    float chain_weight = 0.0f;
  };

  // Index into distinct_ of `s`, or -1: an open-addressing lookup, since it
  // runs once per stored symbol.
  int64_t DistinctIndex(Symbol s) const;
  bool FindRuns(std::span<const Symbol> stored);
  void ChainRuns();
  SimilarityResult Summarise(PatternListView stored) const;

  SimilarityOptions options_;
  std::vector<Symbol> query_;            // class-mapped when options_.symbol_class
  std::vector<float> weight_;            // frames of each query symbol
  std::vector<std::vector<uint32_t>> suffix_table_;  // KmpTable(query_[i..])
  std::vector<Symbol> distinct_;         // sorted distinct query symbols
  std::vector<uint32_t> distinct_index_;  // query_[i] == distinct_[distinct_index_[i]]
  std::vector<uint32_t> slot_;            // hash slots: 1 + index into distinct_, 0 = empty
  uint32_t slot_shift_ = 32;
  float total_weight_ = 0.0f;
  float total_transition_weight_ = 0.0f;

  // Scratch reused across Score() calls.
  std::vector<Symbol> mapped_stored_;
  std::vector<uint32_t> first_position_;  // per distinct_ entry: first stored index, or kAbsent
  std::vector<uint32_t> last_position_;   // per distinct_ entry: last stored index
  std::vector<Run> runs_;
  std::vector<Occurrence> occurrence_;
  std::vector<size_t> starts_;
};

// One-off form of QueryScorer(query, options).Score(stored).
SimilarityResult PatternSimilarity(PatternListView query, PatternListView stored,
                                   const SimilarityOptions& options = {});

// The smaller of the two directed scores: ~1 only when each string contains the
// other (near-duplicates), for deduplication rather than query by example.
float MutualSimilarity(PatternListView a, PatternListView b,
                       const SimilarityOptions& options = {});

}  // namespace motiondb::query
