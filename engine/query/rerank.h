// Exact re-ranking of the best KMP candidates by DTW on the features
// (QueryOptions::rerank; definition in README.md, "Re-ranking with DTW").
//
// The pattern strings quantise each segment to its pattern; re-ranking goes
// back to the frames. For each of the first `pool` hits, the query's features
// are aligned by DTW with the hit's features over the stretch KMP matched
// (widened to the query's length when shorter, so a hit is judged on as much
// motion as the query shows), at features::kCoarseFps (10 fps; features.h
// says why). A hit's coarse features are read from its index record, so a hit
// costs one record read and its DTW, not a decode and an analysis of its
// frames; the query's are coarsened from its analysis (or, for a whole stored
// sequence, read from its record too). A whole-body query compares two
// aspects of the motion, each DTW-aligned on its own: what the limbs do (the
// body node's features) and where the body goes (the torso leaf, which carries
// root travel: speed, turning, height). A part query compares its node. The
// hits are sorted by StretchCost: the sum of the aspects' costs per aligned
// frame pair, plus a tempo term and a movement-shares term (below); a
// whole-body query adds the travel term (below).
// Hits past the pool keep their KMP order after the re-ranked ones.
//
// Normalised aspects. Each stretch (the query's, a hit's) is compared as its
// movement around its own mean pose, divided by that movement's RMS plus a
// stillness floor (rerank.cc). The mean pose is where styles differ most and
// contents least (an elderly actor's stoop, a proud one's raised chest, a tired
// one's hanging arms), and so is the amplitude (an exhausted wave and an active
// one); the shape of the movement in time is what an action is. Both are
// removed per stretch, so a hit is judged on what it does, not on how its
// actor stands. Normalised aspects have RMS ~1 whatever the node, so their
// costs share one scale and are added as they are. On bandai dataset-2
// (README numbers) this took re-ranked whole-body mAP from 0.649 to 0.764;
// centring alone gives 0.718.
//
// Tempo. DTW's band follows the scaled diagonal (dtw.h), so a stretch and a
// copy of it played three times slower align at no cost: by DTW alone a
// 2-second raise of the arm and a 7-second one, in which the hand has time to
// wave, are the same movement, and so are a run's few quick strides and a
// walk's many. Duration is part of what a movement is, so the cost adds
// TempoCost of the two stretches' lengths: kTempoWeight (rerank.cc says how it
// was chosen) times the squared log of their ratio, symmetric (twice as fast
// costs what twice as slow does) and near zero for the small tempo
// differences between repeated takes. On bandai dataset-2 it took
// whole-body mAP from 0.789 to 0.807 and cross-style from 0.806 to 0.832; on
// synthetic captures, whose lengths (4-10 s) do not depend on their action,
// it is noise: 700 captures (indexed with --exact-limit 1024) unchanged
// (0.890), the demo's 64 0.838 -> 0.830. A hit more than kWholeHitRatio (4)
// times the query's length is compared on a window of about the query's
// length, and pays at least the tempo term of a hit 4x the query's length,
// so that being longer never makes a hit cheaper (rerank.cc).
//
// Travel. Normalising the torso aspect also removes the mean of its root
// travel, and with it what a walk backwards, sideways or turning does
// differently from one straight ahead; and a walk and a run differ in when
// the pelvis is high against the legs' stride, across two aspects that DTW
// aligns separately. A whole-body query therefore adds TravelCost (travel.h)
// of the two stretches' TravelOf: whether it travels at all, gait (walk or
// run, by that timing), direction of travel relative to facing, and turn
// rate. On bandai dataset-2 whole-body mAP 0.807 -> 0.878 (run 0.572 ->
// 0.931, walk 0.779 -> 0.922) and cross-style 0.832 -> 0.905; on dataset-1
// (walking backwards and sideways, running, dashing; not used to build any
// of the rest) 0.482 -> 0.624. A part query's node does not carry the body's travel and leaves it
// out.
//
// Movement shares. One RMS per aspect and DTW's frame-by-frame sum leave
// which parts carry the movement thinly weighed: a wave of one hand against
// a wave of both differs by the other arm's share of each frame. The cost
// adds SharesCost (movement_shares.h) of the two stretches' MovementShares
// over the query node's leaves (0 for a leaf). On bandai dataset-2
// whole-body mAP 0.887 -> 0.906 (raise-up-both-hands 0.802 -> 0.842,
// wave-both-hands 0.815 -> 0.884), cross-style 0.916 -> 0.924; dataset-1
// 0.626 -> 0.647; the left-arm part query 0.819 either way.
//
// Errors: those of reading a hit's index record (Corruption, I/O), and
// NotSupported for an index written before records held coarse features;
// *hits is then left partially re-scored and must be discarded.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/features/features.h"
#include "engine/store/lmdb_env.h"
#include "motiondb/query.h"
#include "motiondb/status.h"

namespace motiondb::query {

// The coarse features (features::Coarsen) of frames [begin, end) (clamped) of
// stored sequence `id`, the example of a stored-sequence query: its index
// record's for the whole sequence, else computed from those frames with the
// landmarks it was indexed with (the same values the record would give).
Status StoredCoarseFeatures(const store::Txn& txn, uint64_t id, uint32_t begin, uint32_t end,
                            features::SequenceFeatures* out);

// The tempo term of a stretch of `hit_frames` against `query_frames` (see
// above); +infinity when either is 0.
float TempoCost(uint32_t query_frames, uint32_t hit_frames);

// The re-ranking cost of one hit stretch against the query's, each given as
// its aspects' feature matrices (rows = coarse frames, same aspects in the
// same order): the sum over aspects of the normalised stretches' DTW cost per
// aligned frame pair, plus the tempo term. +infinity when there is nothing to
// align (no aspects, different counts, an empty or mismatched matrix).
float StretchCost(const std::vector<Eigen::MatrixXf>& query, const std::vector<Eigen::MatrixXf>& hit);

// The nodes whose features a re-ranked query at `node` compares.
std::vector<Node> RerankAspects(Node node);

// Re-scores and re-sorts the first `pool` of *hits (see above) against the
// query's coarse features `coarse_query` (all nodes, from features::Coarsen).
Status RerankHits(const store::Txn& txn, const features::SequenceFeatures& coarse_query, Node node,
                  size_t pool, std::vector<QueryHit>* hits);

}  // namespace motiondb::query
