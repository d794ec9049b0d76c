// The exact stage's visit order (query_engine.cc): candidates by increasing
// lower bound, ties by hot index row, a candidate going back in at its new
// bound once the visit has refined it.
//
// A heap of every candidate missed the cache at most of its 17 levels at
// 100,000 candidates, and its pops and pushes were most of the exact stage's
// own time there, while a query reaches a few thousand of them. So the heap
// holds the candidates up to a limit, the others wait unsorted above it, and
// when the heap's least bound passes the limit the next share of the waiting
// moves in, twice as many as have moved in so far. The order handed out is
// the one a heap of all of them gives: every waiting bound lies above the
// limit, and no bound above the limit is handed out while any waits.
//
// Thread safety: none; one per query.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace motiondb::query {

// A candidate in the visit: its bound, its hot index row, and its state (the
// exact stage's index of what it knows of the candidate, or kUnreached
// before the visit reached it: the pass over every candidate writes these 12
// bytes and nothing else).
struct VisitEntry {
  float bound = 0;
  uint32_t row = 0;
  uint32_t state = 0;
};
inline constexpr uint32_t kUnreached = UINT32_MAX;

class VisitQueue {
 public:
  // The first share: every candidate of a collection of a few thousand (then
  // none waits), about half of what a whole-body query at 100,000 synthetic
  // captures reaches at the median (docs/experiments.md, "A visit that
  // holds what it reaches").
  static constexpr size_t kFirstShare = 4096;

  explicit VisitQueue(std::vector<VisitEntry>&& entries, size_t first_share = kFirstShare);
  bool empty() const { return heap_.empty() && waiting_.empty(); }
  // The least bound (ties: the lower row). REQUIRES: !empty().
  const VisitEntry& top();
  void pop();
  void push(const VisitEntry& e);
  // Candidates that have moved from waiting into the heap, all told.
  size_t moved() const { return moved_; }

 private:
  // Moves about `count` of the least waiting candidates into the heap: all
  // up to the limit that a sample of their bounds places there (at least one).
  void MoveIn(size_t count);

  std::vector<VisitEntry> heap_, waiting_;
  std::vector<float> sample_;
  float limit_ = 0;  // every waiting bound is above it
  size_t moved_ = 0;
};

}  // namespace motiondb::query
