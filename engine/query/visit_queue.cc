#include "engine/query/visit_queue.h"

#include <algorithm>
#include <limits>

namespace motiondb::query {

namespace {

// Waiting bounds sampled to place the next limit: the share it moves in is
// then about the one asked for (a third off at worst for a share of 1 %),
// which is all the doubling needs.
constexpr size_t kSample = 1024;

bool Later(const VisitEntry& a, const VisitEntry& b) {
  return a.bound > b.bound || (a.bound == b.bound && a.row > b.row);
}

}  // namespace

VisitQueue::VisitQueue(std::vector<VisitEntry>&& entries, size_t first_share) : waiting_(std::move(entries)) {
  MoveIn(std::max<size_t>(first_share, 1));
}

const VisitEntry& VisitQueue::top() {
  while (!waiting_.empty() && (heap_.empty() || !(heap_.front().bound <= limit_))) MoveIn(2 * moved_);
  return heap_.front();
}

void VisitQueue::pop() {
  std::pop_heap(heap_.begin(), heap_.end(), Later);
  heap_.pop_back();
}

void VisitQueue::push(const VisitEntry& e) {
  heap_.push_back(e);
  std::push_heap(heap_.begin(), heap_.end(), Later);
}

void VisitQueue::MoveIn(size_t count) {
  auto first_moved = waiting_.begin();
  if (count >= waiting_.size()) {
    limit_ = std::numeric_limits<float>::infinity();
  } else {
    sample_.clear();
    const size_t step = waiting_.size() / kSample + 1;
    for (size_t i = 0; i < waiting_.size(); i += step) sample_.push_back(waiting_[i].bound);
    const size_t at = std::min(sample_.size() - 1, sample_.size() * count / waiting_.size());
    std::nth_element(sample_.begin(), sample_.begin() + static_cast<std::ptrdiff_t>(at), sample_.end());
    limit_ = sample_[at];
    // A NaN bound moves in with the first share, as the heap would hand it out.
    first_moved = std::partition(waiting_.begin(), waiting_.end(), [&](const VisitEntry& e) { return e.bound > limit_; });
  }
  moved_ += static_cast<size_t>(waiting_.end() - first_moved);
  heap_.insert(heap_.end(), first_moved, waiting_.end());
  waiting_.erase(first_moved, waiting_.end());
  std::make_heap(heap_.begin(), heap_.end(), Later);
}

}  // namespace motiondb::query
