// Hierarchical fusion of per-node scores over the 18-node body tree
// (docs/design.md#queries) and the ranking of hits by a fused score.
//
// A candidate gets one raw similarity per node (similarity.h). Fusion blends
// each node's score with the rest of the tree, because "two motions may exhibit
// high local similarities while they have notable differences from the global
// perspective" (Zhang & Guo 2013). Two directions, both with α weighting the
// node's own raw score:
//
//   FuseDown  (used for a part query, ranked at the queried node)
//       S'_body  = S_body
//       S'_child = α·S_child + (1−α)·S'_parent        from the root down.
//     A node's own evidence dominates; the context above it breaks near-ties
//     (a waving left hand of a walking body vs of a sitting one).
//
//   FuseUp    (used for a whole-body query, ranked at kBody)
//       S^_leaf  = S_leaf
//       S^_node  = α·S_node + (1−α)·mean(S^_child)    from the leaves up,
//     the paper's propagation of lower-layer scores to their parents until the
//     root: the body string alone changes whenever any one limb differs, so the
//     parts' agreement is blended in.
//
// Absent nodes (NaN raw score: the capture or the query lacks that part) carry
// no evidence: FuseDown leaves an absent node absent and fuses a present node
// under an absent parent with nothing (S' = S); FuseUp averages only present
// children and gives an absent inner node the mean of its present children.
//
// The default α (kDefaultFusionAlpha, motiondb/query.h) is 2/3: the node's own
// score weighs twice all of its context together, so context can reorder two candidates only when their own scores
// differ by less than half the difference of their contexts — context is a
// tie-breaker, never the deciding evidence for the node the user asked about.
//
// All functions are pure. REQUIRES: 0 <= alpha <= 1 (clamped otherwise).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/query.h"

namespace motiondb::query {

// Scores indexed by static_cast<int>(Node); NaN marks an absent node.
using NodeScores = std::array<float, kNodeCount>;

inline constexpr float kAbsentScore = std::numeric_limits<float>::quiet_NaN();

// All nodes absent.
NodeScores AbsentScores();

NodeScores FuseDown(const NodeScores& raw, float alpha = kDefaultFusionAlpha);
NodeScores FuseUp(const NodeScores& raw, float alpha = kDefaultFusionAlpha);

// The fusion a query on `node` is ranked by: FuseUp at kBody (whole-body
// query), FuseDown at any other node (part query). Returns that node's score.
float FusedScoreFor(const NodeScores& raw, Node node, float alpha = kDefaultFusionAlpha);

// The weight FuseDown gives the raw score of each of `node` and its ancestors
// in the fused score at `node`: alpha for the node itself, (1 - alpha) alpha
// for its parent, and so on, what remains for kBody; {(kBody, 1)} for kBody.
// From the node up; the weights sum to 1. The exact stage of a part query
// blends the node's distances with these weights (query_engine.h).
std::vector<std::pair<Node, float>> FuseDownWeights(Node node, float alpha = kDefaultFusionAlpha);

struct Hit {
  uint64_t id = 0;     // sequence id
  float score = 0.0f;  // fused score of the query node; NaN ranks last
};

// Sorts by score descending, ties by id ascending, NaN scores last (by id), and
// keeps the first `limit` (all when limit >= size). Deterministic: the same
// hits in any input order give the same output.
void RankHits(std::vector<Hit>* hits, size_t limit = std::numeric_limits<size_t>::max());

}  // namespace motiondb::query
