// The signature of a stretch of motion. One per indexed sequence, stored in its index
// record (FORMAT.md, SignatureRecord), and one per query.
// The exact stage of a query compares signatures (query/motion_distance.h).
//
// What it holds, from a stretch's coarse features (features.h, 10 fps):
//   shape     the stretch's features with each column's mean removed,
//             resampled to kSignatureFrames frames (box averages when the
//             stretch is longer, linear interpolation when shorter): the
//             movement's course in time, at a fixed length;
//   leaf_ms   per leaf, the mean squared deviation from its mean pose over the
//             stretch's own frames: how much each part moves;
//   travel    how the body travels (travel.h: moving, gait, direction, turn);
//   frames    the stretch's length in coarse frames (its duration).
// Every node's view (NodeView) is derived from these: the node's leaves'
// shape columns side by side, divided by the node's RMS (from leaf_ms) plus a
// stillness floor, so a movement is compared by its shape whatever its
// amplitude and mean pose (where styles differ and contents do not).
//
// Why a fixed length. The alignment it is compared with (DTW in a band around
// the diagonal) treats a stretch and the same stretch played slower alike
// whatever their lengths, which is uniform scaling to a common length plus
// local warping; resampling both to one length first makes every alignment
// the same small problem (32 x 32 cells in a band of 4), lets LB_Keogh bound
// it (it needs equal lengths), and bounds what a signature costs to store.
// The duration itself is kept apart (`frames`) and compared as tempo.
// kSignatureFrames: 32 frames keep the 2-3 Hz of a wave in stretches up to
// ~6 s; 16 lost retrieval and 48 gained none (docs/experiments.md).
//
// Thread safety: plain values and pure functions.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/features/features.h"
#include "engine/features/travel.h"
#include "motiondb/motion.h"

namespace motiondb::features {

inline constexpr int kSignatureFrames = 32;
// The width of a frame of `shape`: every leaf's columns, in leaf order.
inline constexpr int kSignatureDims = [] {
  int d = 0;
  for (int w : kLeafDims) d += w;
  return d;
}();

using FrameMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct SequenceSignature {
  FrameMatrix shape;                          // kSignatureFrames x kSignatureDims
  std::array<float, kLeafCount> leaf_ms{};  // per leaf (index leaf - kFirstLeaf)
  TravelSignature travel;
  uint32_t frames = 0;                      // coarse frames of the stretch (>= 1)
};

// The signature of coarse frames [begin, end) of `coarse` (clamped; at least
// one frame). Shape values are rounded to half precision, as the index stores
// them, so a query's signature is made exactly like a stored one.
// REQUIRES: coarse.frames >= 1.
SequenceSignature SignatureOf(const SequenceFeatures& coarse, uint32_t begin, uint32_t end);

// The first column of each leaf within a shape frame.
int LeafColumn(Node leaf);

inline constexpr int kPyramidParts = 4;
static_assert(kSignatureFrames % kPyramidParts == 0, "pyramid parts must tile the signature");

// What the cheap terms of the distance need of a signature, small enough to
// keep in memory for every sequence of a database (~1 KB each).
struct SignatureSummary {
  // The means of `shape` over kPyramidParts equal parts, part after part.
  std::array<float, kPyramidParts * kSignatureDims> leaf_pyramid{};
  std::array<float, kLeafCount> leaf_ms{};
  TravelSignature travel;
  uint32_t frames = 0;
};
SignatureSummary SummaryOf(const SequenceSignature& s);

// SignatureOf in two parts, the same values, for a caller that makes many
// stretches of one sequence and needs the shapes of few (a long hit's
// windows, each bounded by the distance's terms that read no shape,
// GlobalKeyWidth, before its shape is made):
//   ShapelessSummaryOf  SummaryOf(SignatureOf(...)) but its leaf_pyramid
//                       (left zero): its leaf_ms, travel and frames;
//   ShapeOf             its shape.
// `scratch` holds their work, reused from stretch to stretch (no
// allocation once its sizes were seen); one per thread.
struct SignatureScratch {
  std::array<Eigen::MatrixXf, kLeafCount> stretch, moved;  // per leaf, so their sizes stay
  std::array<Eigen::RowVectorXf, kLeafCount> mean;
  FrameMatrix centred;
};
SignatureSummary ShapelessSummaryOf(const SequenceFeatures& coarse, uint32_t begin, uint32_t end,
                                    SignatureScratch* scratch);
void ShapeOf(const SequenceFeatures& coarse, uint32_t begin, uint32_t end, SignatureScratch* scratch,
             FrameMatrix* shape);

// The means of `m`'s rows over kPyramidParts equal parts, part after part:
// kPyramidParts * m.cols() values into `out` (a summary's leaf_pyramid is
// this of its shape). REQUIRES: m.rows() a multiple of kPyramidParts.
void PartMeans(const FrameMatrix& m, float* out);

// A node's view of a signature's summary: the terms compared without
// alignment (motion_distance.h).
struct NodeGlobals {
  std::vector<float> shares;   // per leaf of the node: sqrt(its share of the movement)
  std::vector<float> pyramid;  // the first aspect's part means / sqrt(parts)
  float log_seconds = 0;       // ln(duration in seconds)
  float log_amplitude = 0;     // ln(the node's RMS movement + the stillness floor): what its aspects are divided by
  bool travels = false;        // whole body: travel is compared
  TravelSignature travel;
  // Whole body: how unevenly the travel heading turns, in radians: the norm
  // over the kPyramidParts parts of the stretch of how far each part turns
  // beyond an even share of the whole turn (from the turn column's part
  // means), saturated as S tanh(x / S), S = kTurnSaturation, times `moving`.
  // A walk that goes straight, turns and goes on (bandai dataset-2's turning
  // walks: 0.16-0.76, median 0.65) against a straight walk (0.03-0.20) or
  // one along an even arc (the synthetic walks and runs: under 0.07).
  float uneven_turn = 0;
};
// Radians of uneven turn past which more says nothing: a turn of a walk
// stays on the linear part, a spin of 2-5 rad within a hop or a dance is
// not told from a turn by its size.
inline constexpr float kTurnSaturation = 1.0f;
// ln(the duration in seconds) of `frames` coarse frames (at least one): a
// view's log_seconds.
float LogSeconds(uint32_t frames);
NodeGlobals GlobalsOf(const SignatureSummary& s, Node node);
// The same into *out, reusing its vectors' memory (for loops over many).
void GlobalsOf(const SignatureSummary& s, Node node, NodeGlobals* out);

// A node's aspects of a signature, normalised: one matrix per aspect
// (kSignatureFrames x the aspect's width). The whole body has two, all of its
// leaves and the torso alone (which carries the root travel, too little of
// the body's vector to be seen in it); any other node one, its leaves. Each
// is its leaves' shape columns side by side over sqrt(#leaves) (as
// features.h builds a node), divided by its RMS plus a stillness floor.
std::vector<FrameMatrix> AspectsOf(const SequenceSignature& s, Node node);
// The same from a shape's kSignatureFrames x kSignatureDims values (row-major)
// and its leaf_ms, into *out, reusing its matrices' memory (for loops over many).
void AspectsOf(const float* shape, const std::array<float, kLeafCount>& leaf_ms, Node node,
               std::vector<FrameMatrix>* out);

// How many aspects a node has (2 for the whole body, else 1), and the leaves
// of each, in the order of the aspect's columns.
int AspectCount(Node node);
std::span<const Node> AspectLeaves(Node node, int aspect);

// Where an aspect lies in its shape: every frame's columns [column, column +
// width), times scale. A node's leaves are adjacent in the shape (NodeLeaves
// is one run of the leaves in tree order), so an aspect is a view of the
// shape, read in place by the exact stage; AspectsOf copies these.
struct AspectSlice {
  int column = 0;
  int width = 0;
  float scale = 1;
};
AspectSlice AspectSliceOf(const std::array<float, kLeafCount>& leaf_ms, Node node, int aspect);

// Both views of a signature for one node.
struct NodeView {
  NodeGlobals globals;
  std::vector<FrameMatrix> aspects;
};
NodeView ViewOf(const SequenceSignature& s, Node node);

}  // namespace motiondb::features
