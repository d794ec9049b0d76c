#include "engine/query/travel.h"

#include <algorithm>
#include <cmath>

namespace motiondb::query {
namespace {

// Travel speeds of the `moving` ramp, in leg lengths per features::kStepSeconds
// (travel.h): swaying or shifting the weight in place stays below the first,
// the slowest walk people use (~0.5 m/s at 80 steps a minute) reaches the second.
constexpr float kStandingSpeed = 0.1f;
constexpr float kWalkingSpeed = 0.3f;

// RMS of the legs' spread around its mean at which a stretch counts as striding.
constexpr float kStrideSwing = 0.1f;

// The correlation that reads as a clear gait: tanh(0.15 / 0.15) = 0.76, so the
// weakest correlations of real walks and runs (travel.h) still read as their
// gait, and stronger ones saturate, so two walks of different styles (-0.2 and
// -0.85) are not told apart by this part. With the gait part alone (weight
// 1), 0.1 and 0.3 gave bandai dataset-2 whole-body mAP 0.841 and 0.837; 0.15
// is between them.
constexpr float kPhaseScale = 0.15f;

// The weights, measured on bandai dataset-2 (whole body, mAP; cross-style in
// brackets) and dataset-1 (every take, whole body), each with the other parts
// at their chosen weights. Bandai's DTW costs (rerank.cc) are 0.2-0.95 for a
// query's 20th hit and 0.8-1.5 for its 100th. Synthetic: the demo's 64
// captures (tools/demo.sh) and 700 (`eval --every 5`, indexed with
// --exact-limit 1024). With every part at 0: 0.807 (0.832), 0.482, 0.830,
// 0.890; with the chosen weights 0.878 (0.905), 0.624, 0.843, 0.892.
//  * travelling 0, 0.5, 1, 2: dataset-2 0.867, 0.878, 0.878, 0.878;
//    dataset-1 0.546, 0.613, 0.624, 0.627; demo 0.822, 0.840, 0.843,
//    0.843. Without it a standing take paid nothing against a run: slow
//    runs found standing waves among their first ten. 1 is the middle.
//  * gait 0, 0.25, 0.5, 1, 2: dataset-2 0.849, 0.872, 0.878, 0.885, 0.885
//    (0.872, 0.897, 0.905, 0.913, 0.912); dataset-1 0.619, 0.626, 0.624,
//    0.618, 0.604: it takes dataset-2's runs from AP 0.57 to 0.8 and costs
//    dataset-1's four shuffling walks (travel.h), more as it grows; 0.5, the
//    middle of 0.25-1, keeps most of the one and little of the other.
//  * direction 0, 4, 8, 16 (1 - cos: 0.09 at 25 degrees, 2 for opposite
//    ways): dataset-1 0.508, 0.611, 0.624, 0.624; dataset-2 0.877-0.878 (it
//    only walks forwards): 8 is the middle of the flat 4-16.
//  * turn 0, 3, 5, 8, 10 (a walk against one turning at 0.2 rad/step: 0,
//    0.12, 0.2, 0.32, 0.4): dataset-2 0.852, 0.873, 0.878, 0.883, 0.885
//    (0.885, 0.901, 0.905, 0.909, 0.911); demo 0.849, 0.849, 0.843, 0.840,
//    0.834; 700 synthetic 0.894, 0.893, 0.892, 0.890, 0.889. Synthetic
//    captures curve at random (tools/synth: radius >= 5 m, so a run turns at
//    up to ~0.4 rad/step) and are labelled by their action alone, so the
//    part charges runs of one class. Turning is part of what Bandai's takes
//    are (walk, walk-turn-left), as of CMU's trial descriptions; 5 takes most
//    of dataset-2's gain, and a collection that files curved runs as runs
//    pays a little for it.
constexpr float kTravellingWeight = 1.0f;
constexpr float kGaitWeight = 0.5f;
constexpr float kDirectionWeight = 8.0f;
constexpr float kTurnWeight = 5.0f;

float Ramp(float x, float zero, float one) { return std::clamp((x - zero) / (one - zero), 0.0f, 1.0f); }

// Sum of the hip->knee and knee->ankle directions of one leg per frame, in the
// heading frame (the features' term weights undone).
Eigen::MatrixXf LegLine(const features::SequenceFeatures& f, Node leg, Node foot, uint32_t begin, uint32_t n) {
  return f.Leaf(leg).middleRows(begin, n).leftCols(3) / features::TermWeight(leg) +
         f.Leaf(foot).middleRows(begin, n).leftCols(3) / features::TermWeight(foot);
}

// Pearson correlation of two series (0 when either is constant).
float Correlation(Eigen::VectorXf a, Eigen::VectorXf b) {
  a.array() -= a.mean();
  b.array() -= b.mean();
  const float norms = a.norm() * b.norm();
  return norms > 0 ? a.dot(b) / norms : 0.0f;
}

float Rms(Eigen::VectorXf a) {
  a.array() -= a.mean();
  return a.norm() / std::sqrt(static_cast<float>(a.size()));
}

}  // namespace

TravelSignature TravelOf(const features::SequenceFeatures& f, uint32_t begin, uint32_t end) {
  TravelSignature t;
  end = std::min(end, f.frames);
  if (begin >= end || end - begin < 3) return t;
  const uint32_t n = end - begin;
  const Eigen::MatrixXf torso = f.Leaf(Node::kTorso).middleRows(begin, n) / features::TermWeight(Node::kTorso);
  const Eigen::MatrixXf velocity = torso.middleCols(features::kTorsoVelocityCol, 2);
  const Eigen::Vector2f net = velocity.colwise().mean().transpose();
  const float speed = velocity.rowwise().norm().mean();
  const Eigen::VectorXf spread = (LegLine(f, Node::kLeftLeg, Node::kLeftFoot, begin, n) -
                                  LegLine(f, Node::kRightLeg, Node::kRightFoot, begin, n))
                                     .rowwise()
                                     .norm();

  t.moving = Ramp(net.norm(), kStandingSpeed, kWalkingSpeed);
  if (t.moving > 0) t.forward = net.x() / net.norm(), t.left = net.y() / net.norm();
  t.stepping = Ramp(speed, kStandingSpeed, kWalkingSpeed) * std::min(1.0f, Rms(spread) / kStrideSwing);
  t.gait = std::tanh(Correlation(torso.col(features::kTorsoHeightCol), spread) / kPhaseScale);
  t.turn = torso.col(features::kTorsoTurnCol).mean();
  const bool finite = std::isfinite(t.gait) && std::isfinite(t.stepping) && std::isfinite(t.moving) &&
                      std::isfinite(t.forward) && std::isfinite(t.left) && std::isfinite(t.turn);
  return finite ? t : TravelSignature{};
}

float TravelCost(const TravelSignature& query, const TravelSignature& hit) {
  const float travelling = query.moving - hit.moving;
  const float half_gait = 0.5f * (query.gait - hit.gait);
  const float cosine = query.forward * hit.forward + query.left * hit.left;
  const float turn = query.turn - hit.turn;
  return kTravellingWeight * travelling * travelling +
         kGaitWeight * query.stepping * hit.stepping * half_gait * half_gait +
         kDirectionWeight * query.moving * hit.moving * std::max(0.0f, 1.0f - cosine) + kTurnWeight * turn * turn;
}

}  // namespace motiondb::query
