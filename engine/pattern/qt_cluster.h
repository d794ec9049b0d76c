// Quality-threshold (QT) clustering of segment descriptors (docs/design.md#motion-patterns).
//
// The rule, made exact so that two implementations can agree bit for bit:
//   * The diameter of a set is the largest pairwise distance in it (Euclidean,
//     through the canonical distance of point_set.h).
//   * The candidate cluster of seed p starts as {p}; the other remaining points
//     are offered in order of their distance to p (ties: lowest index), each
//     added while the diameter stays <= max_diameter; the first that would
//     exceed it ends the candidate. This is the paper's "add the closest point,
//     the next closest, and so on until the diameter" exceeds the threshold, as
//     QT is usually stated. (Heyer et al. instead add, at every step, the point
//     that least increases the diameter; that growth is cubic where segments
//     crowd within about one diameter, which the README's history records.)
//   * The largest candidate wins (ties: lowest seed index); its points leave the
//     pool; repeat until every point is in a cluster (singletons included).
// Clusters come out in the order they were taken, members sorted ascending.
//
// QtClusterBruteForce is that rule written plainly (O(n^2) memory; for tests and
// small inputs). QtCluster returns exactly the same clusters, fast: radius
// neighbourhoods from a ball tree, kept nearest first; candidates in a lazy
// max-heap keyed by an upper bound on their size, tightened by a cheap probe
// before a seed is built in full; a built candidate kept until a point it read
// leaves the pool; and a new point compared only with the members the triangle
// inequality cannot place within the diameter, by adjacency bits where their
// memory allows. See qt_fast.cc.
//
// Cost: a candidate reads its seed's neighbours up to the first that does not
// fit, so building one costs about its seed's degree plus the comparisons the
// triangle inequality leaves; a round rebuilds only the candidates whose reach
// held a taken point and whose bound can still win. The threshold graph itself
// usually costs most (at 100k points 16.6 of 19.9 s), and its memory grows as
// the square of a crowded region's size. Figures: qt_bench's table, the README.
//
// Each cluster's representative is its medoid in the minimax sense: the member
// whose largest distance to the other members is smallest (ties: lowest index),
// so `radius` — that largest distance — is the smallest radius any member could
// give. Errors: InvalidArgument for a non-finite or negative diameter or a
// non-finite coordinate; the output is left untouched then.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "motiondb/status.h"

namespace motiondb::pattern {

struct Cluster {
  std::vector<uint32_t> members;  // row indices into the points, ascending
  uint32_t representative = 0;    // the minimax medoid (a member)
  float radius = 0.0f;            // max distance of a member to the representative
};

// What the fast implementation did, for benchmarks and tuning.
struct QtStats {
  uint64_t edges = 0;             // directed pairs within max_diameter
  uint64_t probes = 0;            // seeds bounded by a probe (qt_fast.cc)
  uint64_t evaluations = 0;       // candidates built in full while proving winners
  uint64_t invalidations = 0;     // built candidates reset because a point they read was taken
  uint64_t checks = 0;            // member distances compared while building
  double graph_seconds = 0.0;     // building the threshold graph
  double cluster_seconds = 0.0;   // the heap loop and medoids
};

struct QtOptions {
  // Worker threads for the parallel phases (0: the hardware's count). The result
  // does not depend on it.
  int threads = 0;
  // When set, QtCluster fills it (not thread-safe across concurrent calls).
  QtStats* stats = nullptr;
  // Memory the threshold graph's adjacency bits may take, in bits per edge
  // (its lists take 64); when they would take more, or at 0, candidates compare
  // distances instead. The result does not depend on it.
  uint32_t adjacency_bits_per_edge = 64;
};

// Plain QT over the rows of `points`.
Status QtClusterBruteForce(const Eigen::MatrixXf& points, float max_diameter,
                           std::vector<Cluster>* clusters);

// Fast QT; the same clusters as QtClusterBruteForce, in the same order.
Status QtCluster(const Eigen::MatrixXf& points, float max_diameter,
                 std::vector<Cluster>* clusters, const QtOptions& options = {});

// The paper's second pass: QT over the clusters' representatives with
// `merge_diameter`; clusters whose representatives fall in one QT group are
// united (members merged, medoid and radius recomputed). Output sorted by
// member count, largest first, ties by lowest member index.
// DefaultMergeDiameter explains the usual choice.
Status MergeClusters(const Eigen::MatrixXf& points, std::vector<Cluster> clusters,
                     float merge_diameter, std::vector<Cluster>* merged,
                     const QtOptions& options = {});

// QT, then the merge pass: the clusters that become motion patterns.
Status QtPatterns(const Eigen::MatrixXf& points, float max_diameter, float merge_diameter,
                  std::vector<Cluster>* patterns, const QtOptions& options = {});

}  // namespace motiondb::pattern
