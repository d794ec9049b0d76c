// VisitQueue hands out candidates in exactly the order a heap of all of them
// does, whatever the first share, with bounds tied and candidates pushed
// back at higher bounds as the exact stage does.
#include "engine/query/visit_queue.h"

#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

namespace motiondb::query {
namespace {

struct Later {
  bool operator()(const VisitEntry& a, const VisitEntry& b) const {
    return a.bound > b.bound || (a.bound == b.bound && a.row > b.row);
  }
};

// Pops every candidate (each pushed back once at a higher bound, as a
// refined one is) from both and compares the orders.
void ExpectHeapOrder(const std::vector<VisitEntry>& entries, size_t first_share, std::mt19937& rng) {
  std::priority_queue<VisitEntry, std::vector<VisitEntry>, Later> reference(Later{}, entries);
  VisitQueue queue(std::vector<VisitEntry>(entries), first_share);
  std::uniform_real_distribution<float> rise(0.0f, 2.0f);
  std::vector<bool> pushed(entries.size(), false);
  size_t handed = 0;
  while (!reference.empty()) {
    ASSERT_FALSE(queue.empty());
    const VisitEntry want = reference.top(), got = queue.top();
    ASSERT_EQ(want.row, got.row) << "after " << handed << " entries";
    ASSERT_EQ(want.bound, got.bound);
    reference.pop();
    queue.pop();
    ++handed;
    if (!pushed[want.row]) {
      pushed[want.row] = true;
      const VisitEntry back{want.bound + rise(rng), want.row, 1};
      reference.push(back);
      queue.push(back);
    }
  }
  EXPECT_TRUE(queue.empty());
  EXPECT_EQ(handed, 2 * entries.size());
}

std::vector<VisitEntry> RandomEntries(size_t n, bool ties, std::mt19937& rng) {
  std::uniform_real_distribution<float> bound(0.0f, 10.0f);
  std::vector<VisitEntry> out;
  for (size_t i = 0; i < n; ++i) {
    float b = bound(rng);
    if (ties) b = std::floor(b);  // ten distinct bounds: every share boundary falls on a tie
    out.push_back({b, static_cast<uint32_t>(i), kUnreached});
  }
  return out;
}

TEST(VisitQueue, HandsOutTheOrderOfAHeapOfAll) {
  std::mt19937 rng(11);
  for (size_t n : {0, 1, 7, 100, 5000})
    for (size_t share : {1, 3, 64, 4096})
      for (bool ties : {false, true}) ExpectHeapOrder(RandomEntries(n, ties, rng), share, rng);
}

TEST(VisitQueue, MovesInOnlyWhatTheVisitReaches) {
  std::mt19937 rng(12);
  VisitQueue queue(RandomEntries(100000, false, rng), 1000);
  EXPECT_LT(queue.moved(), 2000u);  // a quantile of a sample of 1,024: about the share asked for
  EXPECT_GT(queue.moved(), 500u);
  // The least 3,000 bounds, none pushed back: the shares double (1,000,
  // 2,000 more, 6,000 more), so under 10,000 of the 100,000 ever move in.
  for (int i = 0; i < 3000; ++i) {
    queue.top();
    queue.pop();
  }
  EXPECT_GE(queue.moved(), 3000u);
  EXPECT_LT(queue.moved(), 10000u);
}

}  // namespace
}  // namespace motiondb::query
