#include "engine/pattern/neighbor_graph.h"

#include <algorithm>
#include <atomic>
#include <thread>

#include "engine/pattern/ball_tree.h"

namespace motiondb::pattern {
namespace {

// Points handed to a worker at a time: large enough to amortise the atomic
// counter, small enough to balance dense and sparse regions between workers.
constexpr uint32_t kChunk = 256;

}  // namespace

NeighborGraph::NeighborGraph(const PointSet& points, float radius2, int threads) {
  const uint32_t n = points.size();
  const BallTree tree(points, n);
  std::vector<std::vector<std::pair<uint32_t, float>>> lists(n);
  std::atomic<uint32_t> next{0};
  auto work = [&] {
    for (;;) {
      const uint32_t begin = next.fetch_add(kChunk);
      if (begin >= n) return;
      const uint32_t end = std::min(n, begin + kChunk);
      for (uint32_t p = begin; p < end; ++p) {
        tree.RadiusSearch(points.row(p), radius2, p, &lists[p]);
        std::sort(lists[p].begin(), lists[p].end());
      }
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();

  offset_.assign(size_t{n} + 1, 0);
  for (uint32_t p = 0; p < n; ++p) offset_[p + 1] = offset_[p] + lists[p].size();
  neighbor_.resize(offset_[n]);
  distance2_.resize(offset_[n]);
  for (uint32_t p = 0; p < n; ++p) {
    uint64_t at = offset_[p];
    for (const auto& [q, d2] : lists[p]) neighbor_[at] = q, distance2_[at++] = d2;
    std::vector<std::pair<uint32_t, float>>().swap(lists[p]);  // free as we go
  }
}

}  // namespace motiondb::pattern
