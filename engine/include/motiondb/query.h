// Queries by example: "find motions like this one", for the whole body or any
// of the 18 nodes (docs/design.md; engine/query/README.md defines every stage).
//
// A query runs in three stages, in one read transaction, and never writes:
//   index   the example is segmented and mapped onto the pattern library like
//           a stored capture; the inverted index of pattern ids names the
//           candidates (the sequences sharing its patterns or their
//           neighbours, weighted by rarity) and the order they are visited in;
//   bound   each candidate's signature summary, held in memory, gives the
//           cheap terms of the exact distance: a lower bound of it;
//   exact   candidates are visited by increasing bound and compared by the
//           whole distance (the alignment of their movements included) until
//           no bound can beat the best `top_k`: the hits are the exact best
//           `top_k` of the candidates. For a part query the distance is the
//           hierarchical fusion of the node's and its ancestors' distances.
// On request (QueryOptions::index_scores) each hit also gets the index's own
// scores: KMP and soft alignment of its 18 pattern lists, fused over the tree
// (node_scores, index_score).
//
// Thread safety: plain values; a query runs through Database or Snapshot,
// whose headers say which threads may call them.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/options.h"

namespace motiondb {

// The fusion weight of a node's own score against its context in the tree:
// at 2/3 the node's own score weighs twice all of its context together, so
// context breaks ties and never decides (engine/query/fusion.h).
inline constexpr float kDefaultFusionAlpha = 2.0f / 3.0f;

struct QueryOptions {
  Node node = Node::kBody;        // the part to match ("left_arm_chain" for a left-hand wave)
  size_t top_k = 10;              // hits returned (at least 1)
  // Fusion weight of a node's own index score (KMP and soft alignment), in
  // [0, 1]; the exact stage's distance fuses a part query with its own weights
  // (engine/query/motion_distance.h).
  float alpha = kDefaultFusionAlpha;
  // Leave the query's own sequence out of the hits (for stored-sequence queries).
  bool exclude_self = false;
  // Only sequences whose tags hold every (key, value) pair here (AND; a key
  // named twice must match both values, so nothing does). Applied before
  // anything is scored: a filter makes a query cheaper.
  Tags where;
  // At most this many candidates leave the index stage: the sequences with
  // the most (rare) patterns in common with the example, read from the
  // postings. 0 (the default): every indexed sequence is a candidate, and
  // the exact stage's bounds rule out all but those that can still enter
  // the best top_k, so the hits are the exact top k. At 100,000 captures a
  // cap of 10,000 cost 5x the CPU of that (reading the postings) and missed
  // hits of the exact top 10 (docs/experiments.md, "Every candidate by its
  // bound").
  size_t max_candidates = 0;
  // false: skip the bound and exact stages and rank the candidates by the
  // index's own fused score (KMP + soft alignment), the paper's method alone;
  // for measuring the index.
  bool exact = true;
  // Also give every hit the index's own scores (QueryHit::index_score,
  // node_scores). Off by default: a whole-body query reads the hits' 18
  // pattern lists and the pattern libraries for them, which took two thirds
  // of its time at 2,730 captures (docs/experiments.md, "Latency"). Always on
  // when `exact` is false: they are the ranking then.
  bool index_scores = false;
  // Record in QueryStats which sequences each stage passed on (for measuring
  // the stages, as `eval` does; it costs memory, not time).
  bool trace = false;
};

// 18 NaNs: QueryHit::node_scores before anything is scored.
constexpr std::array<float, kNodeCount> NoNodeScores() {
  std::array<float, kNodeCount> a{};
  a.fill(std::numeric_limits<float>::quiet_NaN());
  return a;
}

struct QueryHit {
  uint64_t id = 0;
  std::string name;
  // How alike the hit is, in (0, 1]: 1 / (1 + distance), or the index score
  // when the query ran without the exact stage.
  float score = 0;
  // The exact stage's distance (engine/query/motion_distance.h); NaN when the
  // query ran without it.
  float distance = std::numeric_limits<float>::quiet_NaN();
  // The index's fused score of the query node, in [0, 1]; NaN unless the
  // query asked for index scores (QueryOptions::index_scores).
  float index_score = std::numeric_limits<float>::quiet_NaN();
  // The index's raw score (KMP + soft alignment) of every node the fusion
  // reads: all 18 for a whole-body query, the node and its ancestors for a
  // part; NaN for the others, and for all without index scores.
  std::array<float, kNodeCount> node_scores = NoNodeScores();
  uint32_t begin = 0, end = 0;  // the frames [begin, end) of the hit compared with the example
};

// What one stage did: how many it looked at, how many it passed on, its time.
struct QueryStage {
  size_t considered = 0;
  size_t passed = 0;
  double seconds = 0;
};

struct QueryStats {
  size_t query_segments = 0;  // the example's segments at the query node
  size_t postings_read = 0;   // posting entries the index stage read
  // Candidates over 4x the example's length whose windows (stretches of the
  // example's length over all of the hit) the exact stage read and compared.
  size_t windows = 0;
  // index: sequences with evidence -> candidates (after the cap and filters);
  // bound: candidates bounded -> those visited by the exact stage;
  // exact: candidates aligned -> hits.
  QueryStage index, bound, exact;
  double seconds = 0;         // the whole query, the hits' index scores (if asked for) included
  // With QueryOptions::trace: the ids the index stage passed on (the
  // candidates) and those the bound stage passed on (visited by the exact
  // stage); the exact stage's are the hits.
  std::vector<uint64_t> index_ids, bound_ids;
};

}  // namespace motiondb
