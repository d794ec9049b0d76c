// Arm gestures performed standing: waving one hand, and punching.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "tools/synth/pose.h"

namespace motiondb::synth {

namespace {

constexpr double kTau = 2 * std::numbers::pi;

// Raising or lowering an arm deliberately takes about half a second.
constexpr double kRaiseSeconds = 0.5;

// 0 at the segment's start and end, 1 in between, with half-second ramps (or
// shorter ones when the segment is too short for two).
double RaisedEnvelope(double t, double duration) {
  const double ramp = std::min(kRaiseSeconds, 0.25 * duration);
  return SmoothStep(t / ramp) * (1 - SmoothStep((t - (duration - ramp)) / ramp));
}

}  // namespace

BodyPose WavePose(const BodyDims& body, const ClassParams& p, double t, int side) {
  BodyPose pose = StandingPose(body, p);
  const double e = RaisedEnvelope(t, p.duration);
  const double sign = SideSign(side);
  const int arm = UpperArmOf(side), fore = ForeArmOf(side);
  // The upper arm rises sideways to about 150 degrees from hanging, a little
  // in front of the body; the forearm then swings side to side about the elbow.
  const double raise = 125 + 20 * std::min(p.amplitude, 1.25);
  pose.angles[arm][2] = sign * (6 + (raise - 6) * e);
  pose.angles[arm][0] = -15 * e;
  const double arc = 25 * p.amplitude;
  const double swing = std::sin(kTau * p.rate * t);
  pose.angles[fore][2] = sign * e * (20 + arc * swing);
  pose.angles[fore][0] = -12 - 20 * e;
  // The hand trails the forearm a quarter cycle behind.
  pose.angles[HandOf(side)][2] = sign * e * 10 * std::cos(kTau * p.rate * t);
  // The trunk leans slightly away from the raised arm and the head turns
  // toward it.
  pose.angles[kChest][2] = -sign * 3 * e;
  pose.angles[kHead][1] = sign * 10 * e;
  pose.pelvis[0] = -sign * 0.01 * body.stature * e;
  return pose;
}

BodyPose PunchPose(const BodyDims& body, const ClassParams& p, double t) {
  ClassParams stance = p;
  stance.crouch = Clamp01(p.crouch + 0.25);  // a fighting stance bends the knees
  BodyPose pose = StandingPose(body, stance);
  // Staggered feet: the side that punches first leads, a third of a leg
  // length between the feet front to back.
  const int lead = p.side;
  pose.ankle[lead][2] += 0.16 * body.leg();
  pose.ankle[1 - lead][2] -= 0.16 * body.leg();
  pose.pelvis_tilt[1] = SideSign(lead) * 10;  // turned a little sideways
  // Guard: elbows in front, fists near the chin.
  for (int s = 0; s < 2; ++s) {
    pose.angles[UpperArmOf(s)][0] = -35;
    pose.angles[UpperArmOf(s)][2] = SideSign(s) * 15;
    pose.angles[ForeArmOf(s)][0] = -115;
  }
  const double period = 1 / p.rate;
  const double n = std::floor(t / period);
  const double tau = t - n * period;
  const int side = p.alternate ? (lead + static_cast<int>(std::fmod(n, 2.0))) % 2 : lead;
  // A straight punch extends in about 0.15 s, holds briefly and retracts in
  // 0.25 s; the period is at least 0.5 s, so the punch always completes.
  const double e = tau < 0.15 ? SmoothStep(tau / 0.15)
                               : 1 - SmoothStep((tau - 0.2) / 0.25);
  const double sign = SideSign(side);
  pose.angles[UpperArmOf(side)][0] = -35 - 53 * e;  // to horizontal
  pose.angles[UpperArmOf(side)][2] = sign * 15 * (1 - e);
  pose.angles[ForeArmOf(side)][0] = -115 + 110 * e;  // nearly straight
  // The punch is thrown from the hips: shoulders and pelvis turn the punching
  // side forward, and the hips shift into it.
  pose.angles[kChest][1] = -sign * 15 * e * p.amplitude;
  pose.angles[kSpine][1] = -sign * 8 * e * p.amplitude;
  pose.pelvis_tilt[1] -= sign * 5 * e * p.amplitude;
  pose.pelvis[2] += 0.03 * body.leg() * e * p.amplitude;
  return pose;
}

}  // namespace motiondb::synth
