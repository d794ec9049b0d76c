#include "engine/pattern/neighbor_graph.h"

#include <algorithm>
#include <atomic>
#include <cstdint>

#include "engine/core/parallel.h"
#include "engine/pattern/ball_tree.h"

namespace motiondb::pattern {
namespace {

// Points handed to a worker at a time: large enough to amortise the atomic
// counter, small enough to balance dense and sparse regions between workers.
constexpr uint32_t kChunk = 256;

}  // namespace

NeighborGraph::NeighborGraph(const PointSet& points, float radius2, int threads)
    : neighbor_(points.size()), distance2_(points.size()) {
  const uint32_t n = points.size();
  const BallTree tree(points, n);
  std::atomic<uint32_t> next{0};
  std::atomic<uint64_t> edges{0};
  auto work = [&] {
    std::vector<std::pair<uint32_t, float>> found;  // one search result, reused
    uint64_t mine = 0;
    for (;;) {
      const uint32_t begin = next.fetch_add(kChunk);
      if (begin >= n) break;
      const uint32_t end = std::min(n, begin + kChunk);
      for (uint32_t p = begin; p < end; ++p) {
        found.clear();
        tree.RadiusSearch(points.row(p), radius2, p, &found);
        // Nearest first, ties by index: the order in which QT offers them.
        std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
          return a.second != b.second ? a.second < b.second : a.first < b.first;
        });
        // Sized exactly once: no growth slack in the lists that stay.
        neighbor_[p].resize(found.size());
        distance2_[p].resize(found.size());
        for (size_t i = 0; i < found.size(); ++i) neighbor_[p][i] = found[i].first, distance2_[p][i] = found[i].second;
        mine += found.size();
      }
    }
    edges += mine;
  };
  RunOnThreads(static_cast<size_t>(std::max(threads, 1)), [&](size_t) { work(); });
  edges_ = edges;
  locality_order_ = tree.order();
}

AdjacencyBits::AdjacencyBits(const NeighborGraph& graph, uint64_t max_bytes)
    : position_(graph.size()), spans_(graph.size()) {
  const std::vector<uint32_t>& order = graph.locality_order();
  for (uint32_t i = 0; i < order.size(); ++i) position_[order[i]] = i;
  uint64_t words = 0;
  for (uint32_t p = 0; p < graph.size(); ++p) {
    Span& span = spans_[p];
    if (graph.neighbors(p).empty()) continue;
    span.first = UINT32_MAX;
    for (uint32_t q : graph.neighbors(p)) {
      span.first = std::min(span.first, position_[q]);
      span.end = std::max(span.end, position_[q] + 1);
    }
    span.offset = words;
    words += (span.end - span.first + 63) / 64;
  }
  if (words * sizeof(uint64_t) > max_bytes) {
    // Not built: the lookups are of no use without the bits.
    std::vector<uint32_t>().swap(position_);
    std::vector<Span>().swap(spans_);
    return;
  }
  words_.assign(words, 0);
  for (uint32_t p = 0; p < graph.size(); ++p) {
    const Span& span = spans_[p];
    for (uint32_t q : graph.neighbors(p)) {
      const uint32_t bit = position_[q] - span.first;
      words_[span.offset + bit / 64] |= uint64_t{1} << (bit % 64);
    }
  }
  available_ = true;
}

std::vector<uint32_t> CoreNumbers(const NeighborGraph& graph) {
  const uint32_t n = graph.size();
  std::vector<uint32_t> degree(n);
  uint32_t max_degree = 0;
  for (uint32_t p = 0; p < n; ++p) {
    degree[p] = static_cast<uint32_t>(graph.neighbors(p).size());
    max_degree = std::max(max_degree, degree[p]);
  }
  // Vertices sorted by degree (bucket sort); start[d] is where degree d begins.
  std::vector<uint32_t> start(size_t{max_degree} + 2, 0);
  for (uint32_t p = 0; p < n; ++p) ++start[degree[p] + 1];
  for (uint32_t d = 0; d <= max_degree; ++d) start[d + 1] += start[d];
  std::vector<uint32_t> order(n), position(n);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (uint32_t p = 0; p < n; ++p) {
      position[p] = fill[degree[p]]++;
      order[position[p]] = p;
    }
  }
  // Peel in order of current degree; a neighbour of higher degree moves down
  // one bucket by swapping with the first vertex of its bucket.
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t p = order[i];
    for (uint32_t q : graph.neighbors(p)) {
      if (degree[q] <= degree[p]) continue;
      const uint32_t dq = degree[q];
      const uint32_t first = order[start[dq]];
      if (first != q) {
        std::swap(order[position[q]], order[start[dq]]);
        std::swap(position[q], position[first]);
      }
      ++start[dq];
      --degree[q];
    }
  }
  return degree;  // peeled degrees are the core numbers
}

}  // namespace motiondb::pattern
