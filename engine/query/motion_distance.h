// The distance of the exact stage of a query: one weighted sum over the
// groups of two signatures' node views (signature.h), with one table of
// weights (kDistanceWeights):
//
//   d(q, h) = w_moving    (moving_q - moving_h)^2                    travel (whole body only)
//           + w_gait      (gait'_q - gait'_h)^2      gait' = stepping * gait / 2
//           + w_direction |v_q - v_h|^2              v = moving * (forward, left)
//           + w_turn      (turn_q - turn_h)^2
//           + w_uneven    (uneven_q - uneven_h)^2    a turn within the take (signature.h)
//           + w_shares    |shares_q - shares_h|^2    which parts carry the movement
//           + w_tempo     (ln s_q - ln s_h)^2        duration in seconds
//           + w_pyramid   |pyramid_q - pyramid_h|^2  the movement's course in four parts
//           + w_amplitude (ln a_q - ln a_h)^2        how much a part moves (part views only)
//           + tau (1 - exp(-A / tau))                 its alignment, saturated
//   A = sum over the node's aspects of DTW(aspect_q, aspect_h) / (2 kSignatureFrames),
//       DTW in a band of 10 % (4 frames) around the diagonal;
//   a = the node's RMS movement + the stillness floor (signature.h), what its
//       aspects are divided by.
// A part query sums this distance over the node and its ancestors with the
// weights FuseDownWeights(node, fusion_alpha) gives them, and weighs the
// whole body's moving and gait terms as much as the node itself
// (PartTravelWeight).
//
// Every group but the last is a squared Euclidean distance of fixed-size
// vectors (computed from SignatureSummary, kept in memory for every
// sequence); the alignment needs the signatures' shapes. Each term is >= 0,
// so GlobalDistance (all but the alignment) is a lower bound of the distance,
// and LB_Keogh or LB_Enhanced of the aspects bounds A from below (the
// saturation is monotone): the exact stage skips a candidate as soon as a bound shows it
// cannot enter the best k.
//
// Why the alignment saturates: two takes of one action align at A ~0.1-0.3;
// unrelated stretches at A around 0.5 (the median over four collections,
// 0.52-0.55), and beyond that how badly two stretches align says nothing more
// about them, while the other groups still tell walks from waves. tau is that
// median; docs/experiments.md ("One distance") has the measurements.
//
// Thread safety: pure functions; a QueryView is read-only once made.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "engine/query/dtw.h"
#include "engine/features/signature.h"

namespace motiondb::query {

using features::NodeGlobals;
using features::FrameMatrix;
using features::SequenceSignature;
using features::TravelSignature;


// One row per group (see above). Each weight is in units of the normalised
// aspects' squared distance per aligned frame pair, where re-ranking measured
// them; docs/experiments.md says how each was chosen.
struct DistanceWeights {
  float moving = 1.0f;      // travelling vs standing: a slow run is not a wave in place
  float gait = 0.5f;        // walk vs run, by when the pelvis is high against the stride
  float direction = 4.0f;   // forwards, backwards, sideways
  float turn = 5.0f;        // turn rate, radians per step
  // A walk that turns within the take against a straight walk or an even
  // arc, which the mean turn rate alone cannot tell (NodeGlobals::uneven_turn).
  // 1: the best of 0.5, 1, 2 on V2 and dataset-2; S700 and CMU do not move
  // (docs/experiments.md, "A turn within the take").
  float uneven_turn = 1.0f;
  float shares = 0.25f;     // one hand's wave against both hands'
  float tempo = 0.1f;       // ~0 for the +-20 % between takes, 0.05 at 2x
  float pyramid = 0.1f;     // raise-hold-lower against lower-hold-raise
  // A still arm against a swinging or waving one, which the aspects (divided
  // by the amplitude) see only as jitter against a shape. Part views only: a
  // whole body's amplitude is its style's (a tired walk, an energetic one).
  // 0.1: the middle of the plateau 0.05-0.2 of both bandai collections'
  // part queries; 0.5 loses what it gains.
  float amplitude = 0.1f;
  float alignment_tau = 0.5f;
  // A part query's fusion: the node's own distance weighs 1/2, its parent's
  // 1/4, ... (FuseDownWeights). 1/2 gives the node as much say as all of its
  // context: the arm alone ranks a still arm with a walking one's, and its
  // context alone (the whole body) cannot tell which arm waves. Measured
  // from 1 to 0; 2/3, the index's fusion default, is 0.02 below on both.
  float fusion_alpha = 0.5f;
};
inline constexpr DistanceWeights kDistanceWeights{};

// How the whole body travels (its `moving` and `gait` terms: standing or
// going, walking or running) names the action a part takes part in, a
// walking arm or a running one, which the part's own view, centred and
// divided by its amplitude, barely tells apart; where the body goes
// (direction, turn) does not. So a part query weighs those two terms at the
// weight of its own node (FuseDownWeights' first, fusion_alpha), not at the
// body's share of the fusion (1/4 for an arm chain): the body's view in the
// chain has them PartTravelWeight - its fused weight more. Not a tuned
// value: the node's weight; docs/experiments.md ("How the body travels, in
// a part query") has the body's full weight too.
// The two terms are GlobalTerms' values [kTravelKeyColumn, + kTravelKeyWidth)
// of the whole body's view (after its shares, one per leaf, and its tempo),
// inside its key.
float PartTravelWeight(const std::vector<std::pair<Node, float>>& fused);
inline constexpr int kTravelKeyColumn = kLeafCount + 1;
inline constexpr int kTravelKeyWidth = 2;

// The travel group (whole body only), >= 0.
float TravelDistance(const TravelSignature& q, const TravelSignature& h, const DistanceWeights& w = kDistanceWeights);

// The distance's terms that need no alignment, for views of one node.
float GlobalDistance(const NodeGlobals& q, const NodeGlobals& h, const DistanceWeights& w = kDistanceWeights);

// The same terms as one vector per view, the weights folded in as square
// roots, so that GlobalDistance is the squared Euclidean distance of two such
// vectors (up to float rounding; the query stages use this form alone, so a
// bound and the distance it bounds are the same sum). Width: the node's
// leaves (shares) + 1 (tempo) + 5 for the whole body (travel), 1 for any
// other node (amplitude), then for the whole body its uneven turn, then its
// pyramid.
int GlobalTermsWidth(Node node);
// The values before the rest: the key (the squared distance of these alone)
// is the bound stage's first bound of every candidate, read from a table of
// the keys alone (HotIndex::GlobalKeys); the rest (for the whole body its
// uneven turn and its pyramid, 4 x the node's columns, 236 of its 253
// values) is added when the visit reaches a candidate. On V2, a whole-body
// top 10 leaves 239 of 2,729 candidates under the key, 213 under all the
// terms (bound_bench).
int GlobalKeyWidth(Node node);
// *out gets GlobalTermsWidth(node) values for a view of `node`.
void GlobalTerms(const NodeGlobals& g, Node node, float* out, const DistanceWeights& w = kDistanceWeights);
// Sum over `width` values of (q - h)^2; kNoAlignment when it is not finite.
float GlobalTermsDistance(const float* q, const float* h, int width);

// tau (1 - exp(-a / tau)), and its inverse (+inf for s >= tau).
float SaturatedAlignment(float a, const DistanceWeights& w = kDistanceWeights);
float AlignmentBudget(float s, const DistanceWeights& w = kDistanceWeights);

// The query's side of one node, prepared once per query: its view and each
// aspect's LB_Keogh envelope.
struct QueryView {
  Node node = Node::kBody;
  NodeGlobals globals;
  std::vector<float> terms;  // GlobalTerms of globals
  std::vector<FrameMatrix> aspects;
  std::vector<FrameMatrix> upper, lower;
  // The same, padded for the kernels (dtw.h).
  std::vector<PaddedFrames> padded_aspects, padded_upper, padded_lower;
  // Per aspect, the envelope's means over the kPyramidParts parts of the
  // frames, part after part (PartsBound).
  std::vector<Eigen::ArrayXf> upper_parts, lower_parts;
};
QueryView PrepareQuery(const SequenceSignature& s, Node node);

// A node's aspects of a signature's shape (kSignatureFrames x
// kSignatureDims, row-major) as views read in place: AspectsOf without the
// copy. `count` of them are set.
struct AspectViews {
  std::array<FrameView, 2> view;
  size_t count = 0;
  std::span<const FrameView> span() const { return {view.data(), count}; }
};
AspectViews ViewAspects(const float* shape, const std::array<float, kLeafCount>& leaf_ms, Node node);
// Views of matrices AspectsOf made.
AspectViews ViewAspects(const std::vector<FrameMatrix>& aspects);

// What AlignmentBound learns of a candidate that AlignmentCost uses to give
// up sooner: each aspect's LB_Keogh (in units of A) and its per-frame terms
// summed from each frame to the end (LbKeogh's `tail`).
struct AlignmentTails {
  std::vector<float> bound;
  std::vector<std::array<float, features::kSignatureFrames + 1>> tail;
};

// A: the aspects' DTW per aligned frame pair, summed; +inf once it reaches
// `abandon_above` (exact below it). Aspects must be AspectsOf the same node.
// With `tails` from AlignmentBound(q, h) the DTW of each aspect abandons as
// soon as its rows so far, the bound of its remaining rows and the bounds of
// the aspects after it reach the limit.
float AlignmentCost(const QueryView& q, std::span<const FrameView> h, float abandon_above = kNoAlignment,
                    const AlignmentTails* tails = nullptr);
// A bound of A, <= AlignmentCost(q, h): per aspect the larger of LB_Keogh
// and LB_Enhanced (dtw.h, LbEnhancedEnds). *tails (optional) is filled when
// the bound is below `abandon_above`; its per-row tails are LB_Keogh's.
float AlignmentBound(const QueryView& q, std::span<const FrameView> h, float abandon_above = kNoAlignment,
                     AlignmentTails* tails = nullptr);

// The part means of a view's aspects after the first, scaled as the aspects
// are, part after part, aspect after aspect (the first aspect's are
// GlobalTerms' pyramid): what PartsBound reads of a candidate besides its
// terms, kept in a table of their own (HotIndex::AspectPartsTable) so that
// bounding a candidate reads no summary. AspectPartsWidth(node) values, 0
// for a node of one aspect.
int AspectPartsWidth(Node node);
void AspectParts(const features::SignatureSummary& s, Node node, float* out);

// A lower bound of AlignmentBound(q, AspectsOf(h)) that reads no shape:
// LB_Keogh of the envelope's part means against h's aspects' part means
// (the first aspect's from h's GlobalTerms for q's node, `h_terms`, the
// others' from its AspectParts, `h_parts`). For a part of m frames and any
// values x_i, sum (x_i)+^2 >= m (mean x)+^2 (Cauchy-Schwarz, then
// sum x+ >= (sum x)+), taken for x = h - upper and x = lower - h. Rounded
// down a little, so that float rounding never lifts it above the LB_Keogh
// it bounds.
float PartsBound(const QueryView& q, const float* h_terms, const float* h_parts,
                 const DistanceWeights& w = kDistanceWeights);

}  // namespace motiondb::query
