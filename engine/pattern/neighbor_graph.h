// NeighborGraph: for every point, the other points within a radius, with their
// squared distances — the threshold graph QT clustering works on.
//
// A QT candidate seeded at p only ever contains points within max_diameter of
// p, and every pair in a candidate is within max_diameter, so QT needs no other
// distances than these edges. Built with a ball tree (ball_tree.h), queries spread over worker
// threads; each list is sorted by point index, so the graph is deterministic.
//
// Memory: 8 bytes per directed edge (the caller chooses the radius; the edge
// count is the sum of the neighbourhood sizes) plus 48 bytes per point. Each
// point's lists are kept as they are found, not copied into one array at the
// end, so building needs no second copy of the edges: the peak is the graph
// plus one search result per worker (a dense region's graph is the largest
// allocation of an index build).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/pattern/point_set.h"

namespace motiondb::pattern {

class NeighborGraph {
 public:
  // Edges between distinct points with squared distance <= radius2.
  NeighborGraph(const PointSet& points, float radius2, int threads);

  uint32_t size() const { return static_cast<uint32_t>(neighbor_.size()); }
  uint64_t edge_count() const { return edges_; }
  std::span<const uint32_t> neighbors(uint32_t p) const { return neighbor_[p]; }
  std::span<const float> squared_distances(uint32_t p) const { return distance2_[p]; }

 private:
  std::vector<std::vector<uint32_t>> neighbor_;  // per point, ascending
  std::vector<std::vector<float>> distance2_;    // aligned with neighbor_
  uint64_t edges_ = 0;
};

// The core number of every vertex (the largest k such that the vertex lies in
// a subgraph where every vertex has >= k neighbours), by Batagelj and
// Zaversnik's O(V + E) peeling. A clique through p lies in such a subgraph with
// k = its size - 1, so core + 1 bounds the clique; and a subgraph's core numbers
// never exceed the graph's, so the bound holds as points are removed.
std::vector<uint32_t> CoreNumbers(const NeighborGraph& graph);

}  // namespace motiondb::pattern
