// Joint-angle features: per analysis frame and per node of the 18-node tree, the
// vector that segmentation (ISOMAP), pattern clustering (QT), query matching and
// DTW re-ranking compare (docs/design.md#features).
//
// What a leaf's vector is. Forward kinematics gives the world positions of the
// body's landmark points (body_points.h); each leaf is described by the unit
// directions of its segments, expressed in a body frame:
//   head       chest->neck, neck->head                        (chest frame)
//   torso      pelvis->chest, chest's left-right axis         (heading frame)
//              + root velocity, turn rate and height (below)
//   *_arm      clavicle->shoulder (chest->shoulder without a clavicle),
//              shoulder->elbow                                 (chest frame)
//   *_hand     elbow->wrist, wrist->hand end                   (chest frame)
//   *_leg      hip->knee                                       (heading frame)
//   *_foot     knee->ankle, ankle->toe                         (heading frame)
// The heading frame has up = the world's up axis (detected from the motion: the
// mean pelvis->head direction, snapped to a signed axis) and left = the
// horizontal hip->hip axis, forward = left x up. The chest frame has up =
// pelvis->chest and left = the shoulders' axis made orthogonal to it, so an arm
// wave reads the same whether the actor leans or not. Each direction is written
// as its (forward, left, up) coordinates.
//
// Why this is a joint-angle representation. A unit direction of a segment in
// the frame of the body part it hangs from is the swing of the joints between
// them: the relative orientation of adjacent segments, on the 2-sphere, with no
// Euler angles and so no wrap-around at +-180 degrees. It has no length in it
// (bodies of any size compare) and no local axis convention (rigs whose bones
// lie along local X, T-pose rigs in world axes and A-pose rigs give the same
// numbers for the same world motion), unlike raw local quaternions. Position
// and facing cancel because every frame is body-relative. What it drops is the
// twist of a limb about its own long axis, which joint positions cannot see.
//
// Root travel (torso columns 6-10): velocity of the pelvis in the travel
// heading frame (forward, left, up) over one kStepSeconds, divided by the leg
// length: "leg lengths per step", about 0.8-1 for a walk, whatever the body's
// size; the turn rate of the travel heading in radians per step; then the
// pelvis height above the sequence's floor (its 5th-percentile lowest foot
// point) in leg lengths. The travel heading is the hips' heading averaged over
// one stride, so the hips' yaw swing within a stride does not read as turning.
// Positive turn = turning left (counter-clockwise seen from above).
//
// Scale. Every term (one direction, the velocity 3-vector, the turn rate, the
// height) has a magnitude of about 1 and is multiplied by 1/sqrt(terms of its
// leaf), so every leaf vector has norm ~1 and leaf distances share one scale.
// Inner nodes concatenate their leaves' vectors divided by sqrt(#leaves), which
// keeps their norm ~1 as well (Node()).
//
// Time. Every capture is resampled to kAnalysisFps (resample.h): human movement
// has little energy above 6-8 Hz, and 30 fps keeps that band well inside the
// 15 Hz Nyquist limit, is the native rate of most captures (Bandai, CMU's 30 fps
// conversions, Mixamo) so they pass through unchanged, and divides 60 and 120
// exactly. The per-source-frame features are low-passed with a triangular
// kernel one analysis period wide before decimation (directions renormalised
// after averaging); root velocity and turn rate are then central differences
// at the analysis rate. SourceFrame() maps analysis frames back.
//
// Coarse features. The exact stage (engine/query/motion_distance.h) compares features at
// kCoarseFps, and the index stores every sequence's at that rate so a query
// need not decode and analyse each hit again (FORMAT.md, SequenceIndexRecord).
// Coarsen() makes them: each coarse frame is the mean of kCoarseStep
// consecutive analysis frames (a box filter before decimation, so the samples
// do not alias), the last one the mean of what is left, each value rounded to
// half precision (saturating at +-65504) as the index stores it: a query's
// coarse features are then made exactly like a stored hit's. Half precision
// (relative error 2^-11, ~3e-4 on these ~unit values, far below the ~6 degree
// stillness floor of re-ranking) halves what the index stores.
//
// Failure: ComputeFeatures returns InvalidArgument for a motion whose values do
// not match its skeleton, a frame time outside (0, 1] s, a BodyMap whose
// landmarks do not fit the skeleton, or zero-length limbs; *out is then left
// unspecified.
// Thread safety: plain values and a pure function.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "engine/body/body_map.h"
#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::features {

inline constexpr double kAnalysisFps = 30.0;

// The version of the feature definition, recorded with an index: features of
// another version are not comparable with this motiondb's, so an index built
// from them must be rebuilt (index/params.h). Bump it with every change that
// alters a feature value.
//   1: the first definition.
//   2: the travel heading's first and last half stride follow the trend of the
//      nearest whole strides instead of reflecting the end samples, so a
//      capture that starts or ends mid-stride no longer reads as turning.
//   3: every indexed sequence has a signature (signature.h), which queries
//      compare; an index without them must be rebuilt.
//   4: the signatures have a table of their own (`signatures`, FORMAT.md),
//      so what every query reads of every sequence is 4 KB, not its whole
//      segments record.
//   5: the signatures' summaries are stored too, 64 sequences to a record
//      (`summaries`), so what every query reads of every sequence is ~1 KB
//      in a few contiguous values; the shapes are read only for the
//      candidates the bounds let through.
// The version covers everything derived from the features that an index
// stores, and where it stores it: the coarse features and the signatures.
inline constexpr uint32_t kFeaturesVersion = 5;

// The time unit of the root-travel terms: one step of a natural walk (cadence
// ~110-120 steps/min), so a walk's speed reads as its step length in leg
// lengths (~0.8-1), and a 90-degree turn over two steps reads ~0.8.
inline constexpr double kStepSeconds = 0.5;

// The re-ranking rate: that of the DTW baselines re-ranking is measured
// against, well above the ~2-3 Hz of the primitives being compared (a step, a
// wave), and 9x cheaper to align than the analysis rate. An exact divisor of
// kAnalysisFps, so a coarse frame is a whole number of analysis frames.
inline constexpr int kCoarseStep = 3;
inline constexpr double kCoarseFps = kAnalysisFps / kCoarseStep;

// Width of each leaf's vector, indexed by leaf - kFirstLeaf.
inline constexpr std::array<int, kLeafCount> kLeafDims = {6, 11, 6, 6, 6, 6, 3, 6, 3, 6};
// Number of terms in each leaf (each weighted 1/sqrt(terms)).
inline constexpr std::array<int, kLeafCount> kLeafTerms = {2, 5, 2, 2, 2, 2, 1, 2, 1, 2};

// Torso column layout (multiply by TermWeight(Node::kTorso) to get units).
inline constexpr int kTorsoSpineCol = 0;     // pelvis->chest (forward, left, up)
inline constexpr int kTorsoLateralCol = 3;   // chest's left axis (forward, left, up)
inline constexpr int kTorsoVelocityCol = 6;  // forward, left, up; leg lengths per step
inline constexpr int kTorsoTurnCol = 9;      // radians per step, + = turning left
inline constexpr int kTorsoHeightCol = 10;   // leg lengths above the floor

// The width of a leaf's vector, or of an inner node's concatenation.
int NodeDim(Node n);
// The width of a leaf's vector (REQUIRES: `leaf` is a leaf); for inner loops.
inline int LeafDim(Node leaf) { return kLeafDims[static_cast<size_t>(static_cast<int>(leaf) - kFirstLeaf)]; }
// 1/sqrt(terms of the leaf): the factor every term of the leaf carries.
float TermWeight(Node leaf);

struct SequenceFeatures {
  uint32_t frames = 0;  // at the analysis rate
  double fps = kAnalysisFps;
  double source_fps = 0;         // the capture's rate (snapped, see resample.h)
  uint32_t source_frames = 0;    // the capture's frame count
  // Per leaf (index leaf - kFirstLeaf): rows = analysis frames, cols = kLeafDims.
  std::array<Eigen::MatrixXf, kLeafCount> leaf;

  // Analysis frame -> the nearest source frame (clamped to the capture).
  uint32_t SourceFrame(uint32_t analysis_frame) const;
  // Source frame -> the nearest analysis frame (clamped).
  uint32_t AnalysisFrame(uint32_t source_frame) const;
  // The node's matrix: a leaf's own, or its leaves' columns side by side divided
  // by sqrt(#leaves).
  Eigen::MatrixXf Node(motiondb::Node n) const;
  int NodeDim(motiondb::Node n) const { return features::NodeDim(n); }
  const Eigen::MatrixXf& Leaf(motiondb::Node leaf_node) const {
    return leaf[static_cast<size_t>(static_cast<int>(leaf_node) - kFirstLeaf)];
  }
};

// Computes the features of `motion`, whose skeleton `map` describes.
Status ComputeFeatures(const Motion& motion, const body::BodyMap& map, SequenceFeatures* out);

// `f` at 1/step of its rate (see "Coarse features" above): ceil(frames / step)
// frames at fps / step, the same source capture (so SourceFrame and
// AnalysisFrame map coarse frames). step >= 1.
SequenceFeatures Coarsen(const SequenceFeatures& f, int step = kCoarseStep);
// The half-precision value nearest v (v saturated to half's finite range).
float RoundToHalf(float v);

}  // namespace motiondb::features
