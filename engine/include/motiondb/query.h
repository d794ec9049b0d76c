// Queries by example: "find motions like this one", for the whole body or any
// of the 18 nodes (DESIGN.md steps 6-7; engine/query/README.md defines the
// similarity and the fusion).
//
// A query is segmented and mapped onto the pattern library exactly like a
// stored capture, its candidates come from the inverted index (a query never
// scores every sequence), each candidate's pattern lists are scored with KMP
// and with a soft alignment through the patterns' representatives,
// node scores are fused up the tree, and the hits are ranked by the fused score
// of the query node. Optionally the best candidates are re-ranked by DTW on the
// node's features. A query runs in one read transaction and never writes.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "motiondb/motion.h"

namespace motiondb {

// The fusion weight of a node's own score against its context in the tree:
// at 2/3 the node's own score weighs twice all of its context together, so
// context breaks ties and never decides (engine/query/fusion.h).
inline constexpr float kDefaultFusionAlpha = 2.0f / 3.0f;

struct QueryOptions {
  Node node = Node::kBody;        // the part to match ("left_arm_chain" for a left-hand wave)
  size_t top_k = 10;
  float alpha = kDefaultFusionAlpha;  // fusion weight of a node's own score
  // Re-rank the best `rerank_pool` hits by DTW on the features at 10 fps (the
  // body's and the root travel's for a whole-body query, the node's for a
  // part): exact and much better (README numbers), a few hundredths of a
  // millisecond per re-ranked hit (its features are read from its index
  // record), so it is on by default. The hits after the pool keep their KMP
  // order. engine/query/README.md has the definition.
  bool rerank = true;
  // On bandai dataset-2 re-ranking 100 instead of 50 took mAP from 0.764 to
  // 0.789 for 1.3 ms more, and re-ranking all 210 captures gave no more:
  // 100 holds what the KMP stage ranks high enough to matter.
  size_t rerank_pool = 100;
  // Leave the query's own sequence out of the hits (for stored-sequence queries).
  bool exclude_self = false;
  // Score at most this many candidates: those sharing the most (rare) patterns
  // with the query. Bounds query time on very large databases.
  size_t max_candidates = 4000;
};

struct QueryHit {
  uint64_t id = 0;
  std::string name;
  float score = 0;  // fused node score (KMP + soft alignment) of the query node; re-ranked: 1 / (1 + DTW cost)
  // Raw KMP score of every node that was scored (NaN for the others).
  std::array<float, kNodeCount> node_scores{};
  uint32_t begin = 0, end = 0;  // best-matching frames [begin, end) in the hit
  // When re-ranked: the DTW cost per aligned frame pair summed over the
  // compared aspects, plus the tempo term and, for a whole-body query, the
  // travel term (engine/query/README.md).
  float dtw_cost = std::numeric_limits<float>::quiet_NaN();
};

struct QueryStats {
  size_t candidates = 0;   // sequences found through the postings
  size_t scored = 0;       // scored with KMP
  size_t query_segments = 0;
  double seconds = 0;
};

}  // namespace motiondb
