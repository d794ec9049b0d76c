// Quality-threshold (QT) clustering of segment descriptors (DESIGN.md step 4).
//
// The rule, made exact so that two implementations can agree bit for bit:
//   * The diameter of a set is the largest pairwise distance in it (Euclidean,
//     through the canonical distance of point_set.h).
//   * A candidate cluster grows from its seed p: while some remaining point can
//     join with the diameter staying <= max_diameter, add the point whose
//     farthest distance to the current members is smallest — the point that
//     least increases the diameter, and among equals the one that leaves most
//     room — with ties broken by the lowest point index.
//   * The largest candidate wins (ties: lowest seed index); its points leave the
//     pool; repeat until every point is in a cluster (singletons included).
// Clusters come out in the order they were taken, members sorted ascending.
//
// QtClusterBruteForce is that rule written plainly (O(n^2) memory; for tests and
// small inputs). QtCluster returns exactly the same clusters, fast: radius
// neighbourhoods from a ball tree, candidates kept in a lazy max-heap keyed by an
// upper bound on their size, and a candidate recomputed only when one of its own
// members leaves the pool (removing a point the greedy growth never picked does
// not change the growth); seeds whose growths reach the same member set share
// one growth from there on, and a growth whose points all lie within half the
// diameter of its seed completes at once. See qt_fast.cc and qt_growth.h.
//
// Cost: about (points in a dense region)^2 greedy steps per region, each
// linear in the alive list, so near-cliques (a region slightly wider than the
// diameter, where every seed grows almost the whole region) stay superlinear:
// there a losing seed's bound stays above the winner until ~98 % of its
// growth, so a region of n points costs ~n^3 / 4 key updates
// (tools/qt_crowding.py measures it). Figures: qt_bench's table, the README.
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
  uint64_t evaluations = 0;       // growths run to a complete candidate
  uint64_t abandoned = 0;         // growths stopped early (could not win yet)
  uint64_t growth_steps = 0;      // greedy picks over all growths
  uint64_t invalidations = 0;     // stored growths reset because a member was taken
  uint64_t shared = 0;            // growths dropped for another's with the same members
  double graph_seconds = 0.0;     // building the threshold graph
  double cluster_seconds = 0.0;   // the heap loop and medoids
};

struct QtOptions {
  // Worker threads for the parallel phases (0: the hardware's count). The result
  // does not depend on it.
  int threads = 0;
  // When set, QtCluster fills it (not thread-safe across concurrent calls).
  QtStats* stats = nullptr;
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
