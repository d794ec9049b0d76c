#include "engine/segment/neighbor_graph.h"

#include "engine/segment/scratch.h"
#include "engine/segment/simd.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cstring>
#include <iterator>
#include <limits>
#include <utility>

namespace motiondb::segment {

namespace {

// Scratch arrays of this file (scratch.h), one per use.
struct TransposedPoints;

using Edge = NeighborEdge;

// Exact Euclidean distance between two columns, always in (lower, higher)
// order so both directions of an edge get bit-identical weights.
double ColumnDistance(const Eigen::Ref<const Eigen::MatrixXd>& points, uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (points.col(a) - points.col(b)).norm();
}

// Four doubles: one AVX2 register in the AVX2 clone, two SSE2 ones in the
// baseline (GCC's generic vectors).
typedef double Double4 __attribute__((vector_size(32)));
// Eight: one AVX-512 register, two AVX2 ones, four SSE2 ones.
typedef double Double8 __attribute__((vector_size(64)));

// x_i . y for every point i and W points y at once: out[w * n + i] for the
// w-th of them (columns w of `y`, leading dimension ldy). `transposed` is
// the points as n x dim, column-major. Each sum runs over the coordinates in
// order from 0, with separate products and additions (no clone fuses them:
// simd.h), which are the sums Eigen's matrix product takes, bit for bit, for
// every width tested (1-300; docs/experiments.md, "ISOMAP's CPU per
// node"). Tiles of 8 points x W columns keep their sums in registers over
// all coordinates; at the widths of body nodes (6-59) this is twice as fast
// as Eigen's product, compiled for the x86-64 baseline. `V` is the vector
// the tile's 8 points are held in: one Double8 where AVX-512 has 8-double
// registers, two Double4 elsewhere. (GCC lowers a Double8 for AVX2 through
// the stack and general registers: with the one-Double8 loop in the AVX2
// clone the neighbour graph took twice the CPU, docs/experiments.md, "Index
// build on a core without AVX-512".) Every lane computes its own sum either
// way, so both give the same bits.
template <class V, int W>
inline __attribute__((always_inline)) void DotTiles(const double* __restrict transposed, Eigen::Index n,
                                                    Eigen::Index dim, const double* __restrict y, Eigen::Index ldy,
                                                    double* __restrict out) {
  constexpr int kPer = static_cast<int>(sizeof(V) / sizeof(double));  // doubles of one V
  constexpr int kParts = 8 / kPer;                                     // V of a tile's 8 points
  Eigen::Index i = 0;
  for (; i + 8 <= n; i += 8) {
    V sum[W * kParts];
    for (int j = 0; j < W * kParts; ++j) sum[j] = V{};
    const double* x = transposed + i;
    for (Eigen::Index k = 0; k < dim; ++k, x += n) {
      V part[kParts];
      for (int p = 0; p < kParts; ++p) std::memcpy(&part[p], x + p * kPer, sizeof(V));
      for (int w = 0; w < W; ++w) {
        const double s = y[w * ldy + k];
        V broadcast;
        for (int l = 0; l < kPer; ++l) broadcast[l] = s;
        for (int p = 0; p < kParts; ++p) sum[w * kParts + p] += part[p] * broadcast;
      }
    }
    for (int w = 0; w < W; ++w)
      for (int p = 0; p < kParts; ++p) {
        const V v = sum[w * kParts + p];
        std::memcpy(out + w * n + i + p * kPer, &v, sizeof v);
      }
  }
  for (; i < n; ++i) {
    for (int w = 0; w < W; ++w) {
      double sum = 0.0;
      for (Eigen::Index k = 0; k < dim; ++k) sum += transposed[k * n + i] * y[w * ldy + k];
      out[w * n + i] = sum;
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
template <int W>
__attribute__((target("avx512f"))) void DotColumnsAvx512(const double* __restrict transposed, Eigen::Index n,
                                                        Eigen::Index dim, const double* __restrict y,
                                                        Eigen::Index ldy, double* __restrict out) {
  DotTiles<Double8, W>(transposed, n, dim, y, ldy, out);
}
#endif

template <int W>
MOTIONDB_AVX2_CLONE void DotColumnsAvx2(const double* __restrict transposed, Eigen::Index n, Eigen::Index dim,
                                        const double* __restrict y, Eigen::Index ldy, double* __restrict out) {
  DotTiles<Double4, W>(transposed, n, dim, y, ldy, out);
}

template <int W>
void DotColumns(const double* __restrict transposed, Eigen::Index n, Eigen::Index dim, const double* __restrict y,
                Eigen::Index ldy, double* __restrict out) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512) return DotColumnsAvx512<W>(transposed, n, dim, y, ldy, out);
#endif
  DotColumnsAvx2<W>(transposed, n, dim, y, ldy, out);
}

// |x_i|^2 + |y|^2 - 2 x_i.y for one column of dot products: (-2 dot +
// |x_i|^2) + |y|^2, floored at 0, the steps (and the order) of the Gram
// form the neighbour search has always ranked by.
MOTIONDB_AVX2_CLONE
void FinishColumn(const double* __restrict dot, const double* __restrict norms, double own, Eigen::Index n,
                  double* __restrict out) {
  for (Eigen::Index i = 0; i < n; ++i) {
    const double d2 = (-2.0 * dot[i] + norms[i]) + own;
    out[i] = d2 < 0.0 ? 0.0 : d2;
  }
}

// Calls visit(self, d2) for every point in index order, where d2[i] is the
// squared distance between point i and point self. The Gram-matrix form
// (|x|^2 + |y|^2 - 2 x.y) turns the quadratic search into dot products; it
// loses precision for near-equal points, so it only *ranks* candidates and the
// edge weights are recomputed exactly. Memory: the points once more, and
// kDotColumns + 1 columns of n doubles.
constexpr int kDotColumns = 4;
template <class Visit>
void ForEachDistanceColumn(const Eigen::Ref<const Eigen::MatrixXd>& points, Visit visit) {
  const Eigen::Index n = points.cols(), dim = points.rows();
  const Eigen::VectorXd norms = points.colwise().squaredNorm().transpose();
  ScratchLease<TransposedPoints> transposed_lease(static_cast<size_t>(n * dim));
  Eigen::Map<Eigen::MatrixXd> transposed(transposed_lease.data(), n, dim);
  transposed = points.transpose();
  std::vector<double> dots(static_cast<size_t>(kDotColumns * n)), column(static_cast<size_t>(n));
  Eigen::Index first = 0;
  auto finish = [&](int width) {
    for (int w = 0; w < width; ++w) {
      FinishColumn(dots.data() + w * n, norms.data(), norms(first + w), n, column.data());
      visit(static_cast<uint32_t>(first + w), static_cast<const double*>(column.data()));
    }
    first += width;
  };
  while (first + kDotColumns <= n) {
    DotColumns<kDotColumns>(transposed.data(), n, dim, points.col(first).data(), dim, dots.data());
    finish(kDotColumns);
  }
  while (first < n) {
    DotColumns<1>(transposed.data(), n, dim, points.col(first).data(), dim, dots.data());
    finish(1);
  }
}

// The first i in [begin, end) with column[i] <= limit, or end: eight
// distances a step, compared as two vectors and passed over with one branch
// when none is small enough (most are, once the k-th best is a near frame).
MOTIONDB_AVX2_CLONE
uint32_t FirstAtMost(const double* __restrict column, uint32_t begin, uint32_t end, double limit) {
  const Double4 bound = {limit, limit, limit, limit};
  uint32_t i = begin;
  for (; i + 8 <= end; i += 8) {
    Double4 a, b;
    std::memcpy(&a, column + i, sizeof a);
    std::memcpy(&b, column + i + 4, sizeof b);
    const auto hit = (a <= bound) | (b <= bound);  // lanes of all ones where either is
    uint64_t lanes[4];
    std::memcpy(lanes, &hit, sizeof lanes);
    if ((lanes[0] | lanes[1] | lanes[2] | lanes[3]) != 0) break;
  }
  for (; i < end; ++i) {
    if (column[i] <= limit) return i;
  }
  return end;
}

// The k nearest neighbours of every point, as edges (u < v), ties to the lower index.
std::vector<Edge> NearestNeighborEdges(const Eigen::Ref<const Eigen::MatrixXd>& points, int k) {
  const uint32_t n = static_cast<uint32_t>(points.cols());
  std::vector<Edge> edges;
  edges.reserve(static_cast<size_t>(n) * k);
  // The k best so far, kept sorted by (distance, index): the k nearest are the
  // k smallest pairs in that order, whatever order the candidates come in.
  // The frames of a motion are a time series, so the nearest ones are mostly
  // the frames beside `self` in time: those are offered first, which makes the
  // k-th best good at once, and most of the others then cost one comparison
  // with it (offered in index order, frames closing in on `self` would each
  // displace the k-th and shift the list).
  std::vector<std::pair<double, uint32_t>> best(static_cast<size_t>(k));
  ForEachDistanceColumn(points, [&](uint32_t self, const double* column) {
    int count = 0;
    auto offer = [&](uint32_t i) {
      const double d = column[i];
      const auto before = [&](const std::pair<double, uint32_t>& b) {
        return d < b.first || (d == b.first && i < b.second);
      };
      if (count == k && !before(best[k - 1])) return;
      int at = count < k ? count++ : k - 1;
      for (; at > 0 && before(best[at - 1]); --at) best[at] = best[at - 1];
      best[at] = {d, i};
    };
    // The rest: only distances at most the k-th best's (after the seeding
    // below there always are k) can enter, and FirstAtMost skips to them.
    auto offer_range = [&](uint32_t begin, uint32_t end) {
      for (uint32_t i = begin; (i = FirstAtMost(column, i, end, best[k - 1].first)) < end; ++i) offer(i);
    };
    // Nearest in time first: distances then mostly grow, and each new entry
    // lands at the end of the list instead of shifting it.
    for (uint32_t o = 1; o <= static_cast<uint32_t>(k); ++o) {
      if (o <= self) offer(self - o);
      if (self + o < n) offer(self + o);
    }
    const uint32_t near_first = self - std::min<uint32_t>(self, k);
    const uint32_t near_last = std::min<uint32_t>(n - 1, self + k);  // inclusive
    offer_range(0, near_first);
    offer_range(near_last + 1, n);
    for (const auto& [d, other] : best) {
      edges.push_back({std::min(self, other), std::max(self, other), ColumnDistance(points, self, other)});
    }
  });
  return edges;
}

// Stores `edges` in both directions, each adjacency list sorted by target
// and free of duplicates (an edge found from both of its ends carries the
// same weight from both: ColumnDistance). Each list is sorted on its own, a
// few dozen entries, instead of sorting every edge of the graph at once.
void BuildCsr(uint32_t n, const std::vector<Edge>& edges, NeighborGraph* graph) {
  std::vector<uint32_t> start(n + 1, 0);
  for (const Edge& e : edges) ++start[e.u + 1], ++start[e.v + 1];
  for (uint32_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<std::pair<uint32_t, double>> slots(start[n]);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (const Edge& e : edges) {
    slots[fill[e.u]++] = {e.v, e.weight};
    slots[fill[e.v]++] = {e.u, e.weight};
  }
  graph->offsets.assign(n + 1, 0);
  graph->targets.clear();
  graph->weights.clear();
  graph->targets.reserve(slots.size());
  graph->weights.reserve(slots.size());
  for (uint32_t v = 0; v < n; ++v) {
    const auto first = slots.begin() + start[v], last = slots.begin() + start[v + 1];
    std::sort(first, last, [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto it = first; it != last; ++it) {
      if (it != first && it->first == std::prev(it)->first) continue;
      graph->targets.push_back(it->first);
      graph->weights.push_back(it->second);
    }
    graph->offsets[v + 1] = static_cast<uint32_t>(graph->targets.size());
  }
}

// Labels connected components 0, 1, ... in order of their lowest node, by
// union-find over the edges (path halving; the root is the lower node).
int LabelComponents(uint32_t n, const std::vector<Edge>& edges, std::vector<int>* labels) {
  std::vector<uint32_t> parent(n);
  for (uint32_t v = 0; v < n; ++v) parent[v] = v;
  auto find = [&](uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const Edge& e : edges) {
    const uint32_t a = find(e.u), b = find(e.v);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  labels->assign(n, -1);
  int count = 0;
  for (uint32_t v = 0; v < n; ++v) {
    const uint32_t root = find(v);  // <= v: labelled already unless root == v
    (*labels)[v] = root == v ? count++ : (*labels)[root];
  }
  return count;
}

// The shortest edge between every pair of components (scikit-learn's
// _fix_connected_components): one extra pass of the distance blocks.
std::vector<Edge> BridgeEdges(const Eigen::Ref<const Eigen::MatrixXd>& points, const std::vector<int>& labels,
                              int components) {
  struct Best {
    double d2 = std::numeric_limits<double>::infinity();
    uint32_t u = 0, v = 0;
  };
  std::vector<Best> best(static_cast<size_t>(components) * components);
  ForEachDistanceColumn(points, [&](uint32_t v, const double* d2) {
    for (uint32_t u = 0; u < v; ++u) {
      if (labels[u] == labels[v]) continue;
      const int lo = std::min(labels[u], labels[v]), hi = std::max(labels[u], labels[v]);
      Best& b = best[static_cast<size_t>(lo) * components + hi];
      // Strictly smaller only: the first pair in (v, u) scan order wins ties.
      if (d2[u] < b.d2) b = {d2[u], u, v};
    }
  });
  std::vector<Edge> bridges;
  for (int lo = 0; lo < components; ++lo) {
    for (int hi = lo + 1; hi < components; ++hi) {
      const Best& b = best[static_cast<size_t>(lo) * components + hi];
      bridges.push_back({b.u, b.v, ColumnDistance(points, b.u, b.v)});
    }
  }
  return bridges;
}

}  // namespace

int BuildNeighborEdges(const Eigen::Ref<const Eigen::MatrixXd>& points, int neighbors,
                       std::vector<NeighborEdge>* edges) {
  const uint32_t n = static_cast<uint32_t>(points.cols());
  const int k = static_cast<int>(std::min<int64_t>(neighbors, int64_t{n} - 1));
  edges->clear();
  if (k > 0) *edges = NearestNeighborEdges(points, k);
  std::vector<int> labels;
  const int components = LabelComponents(n, *edges, &labels);
  if (components > 1) {
    const std::vector<Edge> bridges = BridgeEdges(points, labels, components);
    edges->insert(edges->end(), bridges.begin(), bridges.end());
  }
  return components;
}

int BuildNeighborGraph(const Eigen::Ref<const Eigen::MatrixXd>& points, int neighbors, NeighborGraph* graph) {
  std::vector<Edge> edges;
  const int components = BuildNeighborEdges(points, neighbors, &edges);
  BuildCsr(static_cast<uint32_t>(points.cols()), edges, graph);
  return components;
}

namespace {

// Rounds of Floyd-Warshall taken in one pass over the matrix. Each pass reads
// and writes every column once, whatever the number of rounds in it, so the
// loop stops being bound by memory traffic; the vias of the rounds (4 columns
// of n doubles, 9.6 KB at n = 300) stay in L1. 4 was the fastest of 1, 2, 4
// and 8 rounds on k-NN graphs of 150-300 frames (docs/experiments.md,
// "ISOMAP's CPU per node").
constexpr Eigen::Index kFusedRounds = 4;

// d(i, j) of the upper triangle (the one the rounds keep current).
inline double Upper(const Eigen::Map<Eigen::MatrixXd>& d, Eigen::Index i, Eigen::Index j) {
  return i <= j ? d(i, j) : d(j, i);
}

// Rounds first .. first + R - 1 over the upper triangle of d. via[r] gets
// column first + r as round first + r reads it: its values after the rounds
// before it, computed as those rounds compute them. Then every column is
// updated by all R rounds in turn, each element going through the same
// min(d, via_i + via_j) steps in the same order as R single rounds would
// take it, so the result is the same bit for bit.
template <int R>
MOTIONDB_AVX512_CLONE void FloydWarshallRounds(Eigen::Map<Eigen::MatrixXd>* matrix, Eigen::Index first,
                                               std::vector<double>* scratch) {
  Eigen::Map<Eigen::MatrixXd>& d = *matrix;
  const Eigen::Index n = d.rows();
  double* via[R];
  for (int r = 0; r < R; ++r) via[r] = scratch->data() + r * n;
  for (int r = 0; r < R; ++r) {
    const Eigen::Index k = first + r;
    double* out = via[r];
    for (Eigen::Index i = 0; i < n; ++i) out[i] = Upper(d, i, k);
    for (int q = 0; q < r; ++q) {
      const double* __restrict earlier = via[q];
      const double at = earlier[k];
      for (Eigen::Index i = 0; i < n; ++i) out[i] = std::min(out[i], earlier[i] + at);
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 1; j < n; ++j) {
    double at[R];
    bool any = false;
    for (int r = 0; r < R; ++r) at[r] = via[r][j], any |= at[r] != inf;
    if (!any) continue;  // every step would be min(d, inf)
    double* __restrict column = d.col(j).data();
    for (Eigen::Index i = 0; i < j; ++i) {
      double x = column[i];
      for (int r = 0; r < R; ++r) x = std::min(x, via[r][i] + at[r]);
      column[i] = x;
    }
  }
}


// Floyd-Warshall over the upper triangle of `d`, which holds the edge
// weights (+inf elsewhere, 0 on the diagonal); the lower triangle is left as
// it was.
//
// Round k: d(i, j) = min(d(i, j), d(i, k) + d(k, j)) for every pair. Row
// and column k do not change in round k (d(k, k) = 0), so a round reads
// only values of the round before. The edge weights are symmetric bit for
// bit, and addition commutes, so d(i, k) + d(k, j) and d(j, k) + d(k, i)
// are the same number and d stays exactly symmetric: only the upper
// triangle is computed (half of the min-plus steps) and mirrored by the
// callers. Steps through an infinite via leave d as it is, and d(k, k) = 0
// makes row and column k's own steps leave them as they are, so the passes
// need not skip them to give the textbook's numbers.
void FloydWarshallUpper(Eigen::Map<Eigen::MatrixXd>* d) {
  const Eigen::Index n = d->rows();
  std::vector<double> scratch(static_cast<size_t>(kFusedRounds * n));
  Eigen::Index k = 0;
  for (; k + kFusedRounds <= n; k += kFusedRounds) FloydWarshallRounds<kFusedRounds>(d, k, &scratch);
  for (; k < n; ++k) FloydWarshallRounds<1>(d, k, &scratch);
}

// The upper triangle of an n x n matrix: +inf, 0 on the diagonal.
void ClearUpper(Eigen::Map<Eigen::MatrixXd>* d) {
  const Eigen::Index n = d->rows();
  const double inf = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < n; ++j) {
    double* column = d->col(j).data();
    std::fill(column, column + j, inf);
    column[j] = 0.0;
  }
}

}  // namespace

Eigen::MatrixXd AllPairsShortestPaths(const NeighborGraph& graph) {
  Eigen::MatrixXd d(graph.node_count(), graph.node_count());
  AllPairsShortestPaths(graph, d.data());
  return d;
}

void AllPairsShortestPaths(const NeighborGraph& graph, double* out) {
  const Eigen::Index n = graph.node_count();
  Eigen::Map<Eigen::MatrixXd> d(out, n, n);
  ClearUpper(&d);
  for (Eigen::Index v = 0; v < n; ++v) {
    for (uint32_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
      if (graph.targets[e] < v) d(graph.targets[e], v) = graph.weights[e];
    }
  }
  FloydWarshallUpper(&d);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i) d(i, j) = d(j, i);
}

void AllPairsSquaredShortestPaths(uint32_t nodes, const std::vector<NeighborEdge>& edges, double* out) {
  const Eigen::Index n = nodes;
  Eigen::Map<Eigen::MatrixXd> d(out, n, n);
  ClearUpper(&d);
  for (const NeighborEdge& e : edges) d(e.u, e.v) = e.weight;  // an edge met twice has one weight
  FloydWarshallUpper(&d);
  for (Eigen::Index j = 0; j < n; ++j) {
    double* column = d.col(j).data();
    for (Eigen::Index i = 0; i < j; ++i) {
      const double square = column[i] * column[i];
      column[i] = square;
      d(j, i) = square;
    }
    column[j] = 0.0;
  }
}

namespace {

// Dijkstra's queue: the frames reached but not settled, in a 4-ary heap
// ordered by their tentative distance, each frame in it at most once (a
// shorter path moves it up in place: no stale entries, a shallow heap).
class FrameHeap {
 public:
  static constexpr uint32_t kAbsent = ~uint32_t{0};
  FrameHeap(const std::vector<double>& key, std::vector<uint32_t>* heap, std::vector<uint32_t>* where)
      : key_(key), heap_(*heap), where_(*where) {
    heap_.clear();
    where_.assign(key.size(), kAbsent);
  }
  bool empty() const { return heap_.empty(); }
  // Queues v, or moves it up after its key fell.
  void Decreased(uint32_t v) {
    uint32_t at = where_[v];
    if (at == kAbsent) {
      at = static_cast<uint32_t>(heap_.size());
      heap_.push_back(v);
    }
    SiftUp(at, v);
  }
  uint32_t Pop() {
    const uint32_t top = heap_[0];
    const uint32_t last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) SiftDown(last);
    return top;
  }

 private:
  void SiftUp(uint32_t at, uint32_t v) {
    const double k = key_[v];
    while (at > 0) {
      const uint32_t parent = (at - 1) / 4;
      if (!(k < key_[heap_[parent]])) break;
      Place(at, heap_[parent]);
      at = parent;
    }
    Place(at, v);
  }
  // Puts v at the root, then down to where it belongs.
  void SiftDown(uint32_t v) {
    const double k = key_[v];
    const uint32_t size = static_cast<uint32_t>(heap_.size());
    uint32_t at = 0;
    for (;;) {
      const uint32_t first = 4 * at + 1;
      if (first >= size) break;
      uint32_t best = first;
      for (uint32_t c = first + 1; c < std::min(first + 4, size); ++c) {
        if (key_[heap_[c]] < key_[heap_[best]]) best = c;
      }
      if (!(key_[heap_[best]] < k)) break;
      Place(at, heap_[best]);
      at = best;
    }
    Place(at, v);
  }
  void Place(uint32_t at, uint32_t v) { heap_[at] = v, where_[v] = at; }

  const std::vector<double>& key_;
  std::vector<uint32_t>& heap_;
  std::vector<uint32_t>& where_;
};

}  // namespace

// Every settled distance is final and no settled frame's can fall again
// (a + w >= a for w >= 0, rounding included), so each distance is the least
// left-to-right float sum of the weights along any path, whatever order
// frames of equal distance settle in: the heap's ties cannot change a bit.
void ShortestPaths(const NeighborGraph& graph, uint32_t source, std::vector<double>* distances) {
  const uint32_t n = graph.node_count();
  std::vector<double>& dist = *distances;
  dist.assign(n, std::numeric_limits<double>::infinity());
  thread_local std::vector<uint32_t> heap_storage, where_storage;
  FrameHeap queue(dist, &heap_storage, &where_storage);
  dist[source] = 0.0;
  queue.Decreased(source);
  while (!queue.empty()) {
    const uint32_t v = queue.Pop();
    const double d = dist[v];
    for (uint32_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
      const double candidate = d + graph.weights[e];
      const uint32_t t = graph.targets[e];
      if (candidate < dist[t]) {
        dist[t] = candidate;
        queue.Decreased(t);
      }
    }
  }
}

}  // namespace motiondb::segment
