// Graded similarity of two pattern lists through the distances between their
// patterns' representatives: the "near, not equal" evidence that exact symbol
// matching (similarity.h, KMP) cannot see. Definition in README.md, section
// "Soft alignment".
//
// Two segments of one pattern lie within the node's QT diameter D of each
// other, so a pattern id is a quantisation of a segment with cell size ~D. Two
// takes of one motion, or one motion in two styles, often fall into
// neighbouring cells: KMP sees different symbols, while their representatives
// are barely more than D apart. SoftAligner scores how well the query's
// symbols, in order, find close stored symbols:
//
//   affinity(p, r) = exp(-(d(p, r) / D)^2)      d = representative distance
//   score = max over monotone assignments a(0) <= a(1) <= ... of stored
//           positions to query symbols of  sum_i w_i affinity(q_i, s_a(i)) / W
//
// w_i = frames of query segment i, W = their sum. Monotone: the query's order
// must be kept; equal positions are allowed so a segmenter that cut one
// stored stretch where the query has two cuts costs nothing. A stored
// string that contains the query's patterns in order scores 1; unrelated
// patterns score ~0. Computed by dynamic programming in O(|Q| |S|).
//
// PatternAffinity caches affinities between the query's patterns and library
// patterns, computing each pair once on first use (a query touches few of a
// large library's patterns). Not thread-safe: one per query.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/pattern/pattern_library.h"
#include "engine/query/similarity.h"

namespace motiondb::query {

class PatternAffinity {
 public:
  // `library` must outlive this object; `diameter` > 0 is the node's QT diameter.
  PatternAffinity(const pattern::PatternLibrary& library, float diameter,
                  std::span<const Symbol> query_symbols);

  // Affinity of query symbol number `q` (an index into the query string) to
  // stored pattern `stored`; 0 for an id outside the library.
  float Of(size_t q, Symbol stored);
  uint32_t library_size() const { return library_.size(); }

 private:
  const pattern::PatternLibrary& library_;
  float inverse_squared_diameter_;
  std::vector<Symbol> query_;
  std::vector<uint32_t> distinct_of_;          // query position -> row of cache_
  std::vector<std::vector<float>> cache_;      // per distinct query symbol; < 0: not yet computed
};

class SoftAligner {
 public:
  explicit SoftAligner(PatternListView query);

  // Score in [0, 1] of `stored` (0 when either string is empty).
  float Score(PatternListView stored, PatternAffinity& affinity);

 private:
  std::vector<float> weight_;  // frames of each query symbol
  float total_weight_ = 0.0f;
  std::vector<float> row_;     // DP scratch
};

}  // namespace motiondb::query
