// NeighborGraph: the symmetric k-nearest-neighbour graph that ISOMAP walks on,
// and shortest paths over it: from one source (Dijkstra, for landmark ISOMAP)
// and between all pairs (Floyd-Warshall, for full ISOMAP).
//
// The graph has one node per frame. Frames i and j are joined when either is
// among the other's k nearest frames (Euclidean; a frame is not its own
// neighbour), with the Euclidean distance as the edge weight. These are the
// semantics of scikit-learn's Isomap (kneighbors_graph + an undirected
// shortest_path), so the two can be compared number for number.
//
// A k-NN graph can fall apart into several components (a held pose whose frames
// are each other's nearest neighbours, two motions that never come close). The
// builder then joins every pair of components by the shortest edge between them
// (again what scikit-learn does), so every geodesic distance is finite and the
// embedding never sees an infinity.
//
// Neighbour ties are broken by the lower frame index, so the graph (and
// everything built on it) is a deterministic function of the input.
//
// Cost: the neighbour search is brute force, O(n^2 * dim) time in tiles of
// dot products, O(n * dim) memory; Dijkstra is O(E log n) per source and
// Floyd-Warshall O(n^3) for all of them.
//
// Thread safety: plain values and pure functions.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace motiondb::segment {

// An undirected weighted graph in compressed sparse row form: the neighbours of
// node v are targets[offsets[v] .. offsets[v+1]), in increasing index order,
// each edge stored once per direction.
struct NeighborGraph {
  std::vector<uint32_t> offsets;  // node_count() + 1 entries
  std::vector<uint32_t> targets;
  std::vector<double> weights;    // Euclidean length of each edge

  uint32_t node_count() const {
    return offsets.empty() ? 0 : static_cast<uint32_t>(offsets.size() - 1);
  }
};

// One edge of the graph, u < v. The edge lists below may hold an edge twice
// (found from both of its ends), with the same weight bit for bit.
struct NeighborEdge {
  uint32_t u, v;
  double weight;  // Euclidean length
};

// Builds the graph over the columns of `points` (dim x n: one frame per column).
// The effective k is min(neighbors, n - 1). Returns the number of connected
// components the k-NN graph had before they were joined (1 when connected).
// REQUIRES: neighbors >= 1; every value finite.
int BuildNeighborGraph(const Eigen::Ref<const Eigen::MatrixXd>& points, int neighbors, NeighborGraph* graph);
// The same graph as an edge list (the k-NN edges, then the bridges), for
// callers that need no adjacency lists: full ISOMAP's Floyd-Warshall starts
// from the edges alone, and sorting them into lists cost as much as a tenth
// of its segmentation (docs/experiments.md, "ISOMAP's CPU per node").
int BuildNeighborEdges(const Eigen::Ref<const Eigen::MatrixXd>& points, int neighbors,
                       std::vector<NeighborEdge>* edges);

// Shortest-path lengths from `source` to every node, into *distances (resized
// to node_count()). Unreachable nodes would get +infinity, but graphs from
// BuildNeighborGraph are connected.
void ShortestPaths(const NeighborGraph& graph, uint32_t source, std::vector<double>* distances);

// Every shortest-path length at once (n x n, exactly symmetric: the edge
// weights are, and Floyd-Warshall's sums then are too, so only one triangle
// is computed), by Floyd-Warshall: n^3 / 2 min-plus steps, each inner loop a
// contiguous column that the compiler vectorises, against n Dijkstras' heap
// operations with scattered reads. For the graphs full ISOMAP walks (n <= SegmentOptions'
// landmark_threshold, 300) it is several times faster (segment_bench). Sums
// are taken in another order than Dijkstra's, so lengths may differ from
// ShortestPaths' in the last bits. REQUIRES: each edge has the same weight in
// both directions (BuildNeighborGraph's graphs do).
Eigen::MatrixXd AllPairsShortestPaths(const NeighborGraph& graph);
// The same into `out`: n x n doubles, column-major, whatever they held before.
void AllPairsShortestPaths(const NeighborGraph& graph, double* out);
// The squares of those lengths (what classical MDS takes), from the edges of
// a graph of `nodes` nodes (BuildNeighborEdges): the same numbers as squaring
// AllPairsShortestPaths' of the same graph, bit for bit, with the mirroring
// and the squaring in one pass.
void AllPairsSquaredShortestPaths(uint32_t nodes, const std::vector<NeighborEdge>& edges, double* out);

}  // namespace motiondb::segment
