// Movement shares: how a stretch's movement is spread over the leaves of the
// compared node, a term of re-ranking (rerank.h).
//
// Why. Re-ranking compares each aspect as its movement around its own mean,
// divided by one RMS for the whole aspect (rerank.h), and DTW sums frame
// distances along the best alignment. A wave of the right hand and a wave of
// both then differ only by the left arm's part of each frame, which the
// alignment spreads thin; a raise of the right hand and one of both, or a
// wave and a raise whose hand moves little, likewise. Which parts carry the
// movement is a property of the whole stretch, so it is compared whole.
//
// What. MovementShares is, per leaf under the node (NodeLeaves), the leaf's
// summed squared deviation from its own mean over the stretch, divided by
// the sum over the node's leaves, then square-rooted: a unit vector (zero
// for a stretch in which nothing moves). SharesCost is kSharesWeight times
// the squared distance between two such vectors (twice the squared
// Hellinger distance of the shares): 0 for the same spread, 2 for movements
// in disjoint parts. For a leaf node both vectors are (1) and the cost is 0.
// movement_shares.cc says how the weight was chosen.
//
// Thread safety: pure functions of plain values.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "engine/features/features.h"
#include "motiondb/motion.h"

namespace motiondb::query {

// The shares of coarse frames [begin, end) of `f` (clamped) over `node`'s
// leaves; zeros for an empty or still stretch.
Eigen::VectorXf MovementShares(const features::SequenceFeatures& f, Node node, uint32_t begin, uint32_t end);

// The shares term of a hit's stretch against the query's (same node), >= 0;
// +infinity for vectors of different sizes.
float SharesCost(const Eigen::VectorXf& query, const Eigen::VectorXf& hit);

}  // namespace motiondb::query
