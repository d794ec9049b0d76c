#include "engine/features/travel.h"

#include <algorithm>
#include <cmath>

namespace motiondb::features {
namespace {

// Travel speeds of the `moving` ramp, in leg lengths per kStepSeconds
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

float Ramp(float x, float zero, float one) { return std::clamp((x - zero) / (one - zero), 0.0f, 1.0f); }

// Sum of the hip->knee and knee->ankle directions of one leg per frame, in the
// heading frame (the features' term weights undone).
Eigen::MatrixXf LegLine(const SequenceFeatures& f, Node leg, Node foot, uint32_t begin, uint32_t n) {
  return f.Leaf(leg).middleRows(begin, n).leftCols(3) / TermWeight(leg) +
         f.Leaf(foot).middleRows(begin, n).leftCols(3) / TermWeight(foot);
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

TravelSignature TravelOf(const SequenceFeatures& f, uint32_t begin, uint32_t end) {
  TravelSignature t;
  end = std::min(end, f.frames);
  if (begin >= end || end - begin < 3) return t;
  const uint32_t n = end - begin;
  const Eigen::MatrixXf torso = f.Leaf(Node::kTorso).middleRows(begin, n) / TermWeight(Node::kTorso);
  const Eigen::MatrixXf velocity = torso.middleCols(kTorsoVelocityCol, 2);
  const Eigen::Vector2f net = velocity.colwise().mean().transpose();
  const float speed = velocity.rowwise().norm().mean();
  const Eigen::VectorXf spread = (LegLine(f, Node::kLeftLeg, Node::kLeftFoot, begin, n) -
                                  LegLine(f, Node::kRightLeg, Node::kRightFoot, begin, n))
                                     .rowwise()
                                     .norm();

  t.moving = Ramp(net.norm(), kStandingSpeed, kWalkingSpeed);
  if (t.moving > 0) t.forward = net.x() / net.norm(), t.left = net.y() / net.norm();
  t.stepping = Ramp(speed, kStandingSpeed, kWalkingSpeed) * std::min(1.0f, Rms(spread) / kStrideSwing);
  t.gait = std::tanh(Correlation(torso.col(kTorsoHeightCol), spread) / kPhaseScale);
  t.turn = torso.col(kTorsoTurnCol).mean();
  const bool finite = std::isfinite(t.gait) && std::isfinite(t.stepping) && std::isfinite(t.moving) &&
                      std::isfinite(t.forward) && std::isfinite(t.left) && std::isfinite(t.turn);
  return finite ? t : TravelSignature{};
}

}  // namespace motiondb::features
