// Geometry of the embedded curve (frames x dims, one row per frame) that the
// segmenter reads its cuts from: temporal smoothing, speed, the speed minima
// that mark key poses, and a novelty score that marks changes of motion type.
//
// Why speed minima and axis extrema: a primitive movement ends where the body
// pauses (the curve slows down) or reaches an extreme pose and comes back (the
// curve reverses along one of its principal axes: the zero-velocity crossings
// of Fod, Mataric & Jenkins 2002, taken on the embedding's axes rather than on
// raw joint angles). A loop traced at even speed, as a steady walk with velocity
// features tends to be, has no clear speed minimum but still has extremes.
// Curvature maxima need no test of their own: human movement follows the
// two-thirds power law (Lacquaniti et al. 1983, speed ~ curvature^(-1/3)), so
// sharp turns of the curve are slow-downs. In a periodic motion these key points
// fall at the same phase of every cycle.
//
// Why novelty: a change of motion type (walk -> run) moves the curve to another
// region or loop of the embedding, which a pause detector cannot see. A frame t
// is a transition when the frames after it are far from everything in the
// window before it (and vice versa), compared with how far a cycle of the same
// motion is from the previous one.
//
// All functions are total: any finite curve (including a constant one) gives
// finite results, never NaN.
//
// Thread safety: pure functions.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/segment/cut_rule.h"

namespace motiondb::segment {

// Gaussian smoothing of every column along time (edges replicated).
// sigma_frames <= 0 returns the curve unchanged.
Eigen::MatrixXd SmoothAlongTime(const Eigen::MatrixXd& curve, double sigma_frames);

// Speed per frame (central differences, one-sided at the ends): units of the
// curve per frame. Empty for an empty curve, {0} for one frame.
std::vector<double> CurveSpeed(const Eigen::MatrixXd& curve);

// Local minima of `speed` with their salience: the relative depth of the dip,
// (lower of the two surrounding peaks - minimum) / lower peak, in [0, 1]. A
// peak is the highest speed before the curve drops below the minimum again,
// searched at most `reach` frames away (a pause only matters locally).
// Flat stretches (a held pose, a constant sequence) give no minimum.
std::vector<KeyPoint> SpeedMinima(const std::vector<double>& speed, uint32_t reach);

// Local extrema of every axis of the curve (extreme poses) with their salience:
// 2 * swing / max(path, floor_path), clamped to [0, 1], where swing is the
// extremum's prominence on its axis (the smaller excursion to the nearest
// opposite extremes on either side — a trough counts once the axis has climbed
// back by half the excursion — searched at most `reach` frames away) and path
// is the curve's length between those two opposite extremes. A pure back-and-forth
// scores 1, a circle 2/pi, the minor axis of a loop much less. `floor_path`
// keeps jitter (a tiny swing over a tiny path) from scoring high. An extremum
// is dropped when a lower (higher-variance) axis moves at least half as far over
// the same span: the extreme then belongs to that larger mode, so a round loop
// is cut at the extremes of one fixed axis in every cycle.
// The path is measured with chords of `stride` frames: jitter faster than the
// band the caller keeps is not movement and must not lengthen it.
std::vector<KeyPoint> AxisExtrema(const Eigen::MatrixXd& curve, uint32_t reach, double floor_path,
                                  uint32_t stride);

// Novelty of every frame t for windows of `window` frames: the mean, over the
// frames of [t, t+window), of the distance to the nearest frame of
// [t-window, t), averaged with the same from the other side. Windows are clipped
// at the sequence ends; frames whose shorter side is below `min_side` frames
// score 0 (too little history to call anything new).
std::vector<double> NoveltyScores(const Eigen::MatrixXd& curve, uint32_t window, uint32_t min_side);

// Transition frames, strongest first: local maxima of the novelty within
// +-separation frames whose novelty is at least `ratio` times the sequence's
// typical novelty (its median over scored frames, floored by the median speed:
// recurrence cannot be resolved finer than one sampling step).
std::vector<uint32_t> DetectTransitions(const std::vector<double>& novelty,
                                        const std::vector<double>& speed, uint32_t separation,
                                        double ratio);

}  // namespace motiondb::segment
