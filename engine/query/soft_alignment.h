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
//   affinity(p, r) = exp(-(d(p, r) / D)^2)  for d <= 2D, else 0
//   score = max over monotone assignments a(0) <= a(1) <= ... of stored
//           positions to query symbols of  sum_i w_i affinity(q_i, s_a(i)) / W
//
// d = distance of the representatives, w_i = frames of query segment i, W =
// their sum. Beyond two diameters (affinity < e^-4 = 0.018) two patterns
// cannot hold segments of one motion within QT's bound, so they count as
// unrelated; this also keeps the work per query pattern to its neighbourhood
// in the library, found by the library's ball tree. Monotone: the query's
// order must be kept; equal positions are allowed so a segmenter that cut one
// stored stretch where the query has two cuts costs nothing. A stored string
// that contains the query's patterns in order scores 1; unrelated patterns
// score 0. Computed by dynamic programming in O(|Q| |S|): affinities are looked
// up in a table built once per query (distinct query patterns x the library
// patterns near any of them), through a by-pattern column index.
//
// A pattern's neighbourhood is a property of its library, not of a query:
// Neighbourhoods finds each one once, on first use, and every later query of
// that library reads it (the ball-tree searches were a quarter of a query's
// time when every query repeated them for its own patterns).
//
// Thread safety: Neighbourhoods may be shared by any number of threads; one
// PatternAffinity and one SoftAligner per query.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <utility>
#include <vector>

#include "engine/pattern/pattern_library.h"
#include "engine/query/similarity.h"

namespace motiondb::query {

// Representatives farther apart than this many diameters have affinity 0.
inline constexpr float kNeighbourDiameters = 2.0f;

// Every pattern of one library with its neighbours: the library patterns
// within kNeighbourDiameters diameters, as (id, affinity), ascending id.
class Neighbourhoods {
 public:
  // `diameter` > 0 is the node's QT diameter; the library must not change
  // while this object is used.
  Neighbourhoods(std::shared_ptr<const pattern::PatternLibrary> library, float diameter);

  uint32_t library_size() const { return library_->size(); }
  const pattern::PatternLibrary* library() const { return library_.get(); }
  // The neighbours of pattern `p`; empty for an id outside the library. The
  // span stays valid as long as this object.
  std::span<const std::pair<Symbol, float>> Of(Symbol p) const;

 private:
  using List = std::vector<std::pair<Symbol, float>>;
  std::shared_ptr<const pattern::PatternLibrary> library_;
  float diameter_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<const List>> found_;  // per pattern, once found
};

class PatternAffinity {
 public:
  // The neighbourhoods of the query's patterns.
  PatternAffinity(const Neighbourhoods& neighbourhoods, std::span<const Symbol> query_symbols);
  // The same, searching `library` (which need not outlive this object) for
  // them; `diameter` > 0 is the node's QT diameter.
  PatternAffinity(const pattern::PatternLibrary& library, float diameter,
                  std::span<const Symbol> query_symbols);

  // Affinity of query symbol number `q` (an index into the query string) to
  // stored pattern `stored`; 0 outside its neighbourhood or the library.
  float Of(size_t q, Symbol stored) const;

  // The query's distinct patterns' neighbourhoods merged: each library
  // pattern near any of them with its best affinity, ascending id.
  std::vector<std::pair<Symbol, float>> Neighbourhood() const;

 private:
  static constexpr uint32_t kNoColumn = UINT32_MAX;
  void Tabulate(uint32_t library_size);
  // Per distinct query pattern: (library pattern, affinity), ascending id.
  std::vector<std::vector<std::pair<Symbol, float>>> near_;
  std::vector<uint32_t> distinct_of_;  // query position -> index into near_
  // The same affinities as a dense table, for the DP's inner loop: a row per
  // distinct query pattern, a column per library pattern in any neighbourhood
  // (column_of_: library pattern -> column or kNoColumn; one entry per
  // pattern, 4 bytes each, so its size follows the library, not the query).
  std::vector<uint32_t> column_of_;
  std::vector<float> table_;
  size_t columns_ = 0;
};

class SoftAligner {
 public:
  explicit SoftAligner(PatternListView query);

  // Score in [0, 1] of `stored` (0 when either string is empty).
  float Score(PatternListView stored, const PatternAffinity& affinity);
  // The same in the other direction: how well the stored symbols, in order
  // and weighted by their frames, find the query's (the affinity is
  // symmetric, so the query's table serves).
  float ScoreReverse(PatternListView stored, const PatternAffinity& affinity);

 private:
  std::vector<float> weight_;  // frames of each query symbol
  float total_weight_ = 0.0f;
  std::vector<float> row_;     // DP scratch
};

}  // namespace motiondb::query
