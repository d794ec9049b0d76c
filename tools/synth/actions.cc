// Whole-body actions performed in place: jumping, kicking, squatting.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "tools/synth/pose.h"

namespace motiondb::synth {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kGravity = 981.0;  // cm/s^2

// Jump phases in seconds. A countermovement lasts about 0.4 s and push-off
// about 0.2 s (Linthorne 2001, "Analysis of standing vertical jumps using a
// force platform"); landing absorbs the impact in about 0.25 s.
constexpr double kPrepSeconds = 0.4;
constexpr double kPushSeconds = 0.2;
constexpr double kLandSeconds = 0.25;
constexpr double kRecoverSeconds = 0.3;
// Feet are pointed (heel up) at take-off and in flight.
constexpr double kTakeoffPitch = 35;

// Piecewise C1 interpolation of `values` at `times` (ascending), constant outside.
template <size_t N>
double Keyed(const std::array<double, N>& times, const std::array<double, N>& values, double t) {
  if (t <= times[0]) return values[0];
  for (size_t i = 1; i < N; ++i) {
    if (t < times[i]) {
      const double s = (t - times[i - 1]) / (times[i] - times[i - 1]);
      return values[i - 1] + (values[i] - values[i - 1]) * SmoothStep(s);
    }
  }
  return values[N - 1];
}

double FlightSeconds(double height) { return 2 * std::sqrt(2 * height / kGravity); }

}  // namespace

double JumpActiveSeconds(double height) {
  return kPrepSeconds + kPushSeconds + FlightSeconds(height) + kLandSeconds + kRecoverSeconds;
}

BodyPose JumpPose(const BodyDims& body, const ClassParams& p, double t) {
  BodyPose pose = StandingPose(body, p);
  const double period = 1 / p.rate;
  const double tau = t - std::floor(t / period) * period;
  const double flight = FlightSeconds(p.height);
  const double t_push = kPrepSeconds, t_fly = t_push + kPushSeconds;
  const double t_land = t_fly + flight, t_rec = t_land + kLandSeconds;
  const double t_end = t_rec + kRecoverSeconds;
  // Heights of the root: standing, crouched (the deeper, the higher the jump),
  // and at take-off on pointed feet with straight legs.
  const double stand = pose.pelvis[1];
  const double crouch = stand - body.leg() * (0.15 + 0.4 * p.height / body.leg());
  const double tiptoe_lift =
      RolledAnkle(body, body.ball_forward, kTakeoffPitch)[0] - body.ankle_height;
  const double takeoff = body.standing_root_height() - 0.005 * body.leg() + tiptoe_lift;
  const double v0 = std::sqrt(2 * kGravity * p.height);
  double y;
  double lift = 0;  // how far the feet are off the ground
  if (tau < t_push) {
    y = stand + (crouch - stand) * SmoothStep(tau / kPrepSeconds);
  } else if (tau < t_fly) {
    y = Hermite(crouch, takeoff, 0, v0 * kPushSeconds, (tau - t_push) / kPushSeconds);
  } else if (tau < t_land) {
    const double f = tau - t_fly;
    y = takeoff + v0 * f - 0.5 * kGravity * f * f;
    // In flight the legs tuck up under the hips, most at the apex.
    lift = (y - takeoff) + 0.12 * body.leg() * std::sin(kPi * f / flight);
    pose.forward_speed = p.reach / flight;
  } else if (tau < t_rec) {
    y = Hermite(takeoff, crouch, -v0 * kLandSeconds, 0, (tau - t_land) / kLandSeconds);
  } else {
    y = crouch + (stand - crouch) * SmoothStep((tau - t_rec) / kRecoverSeconds);
  }
  pose.pelvis[1] = y;
  // Feet: flat until push-off, rolled onto the balls while pushing, pointed
  // in flight, flat again early in the landing.
  const std::array<double, 6> times = {t_push, t_push + 0.5 * kPushSeconds, t_fly, t_land,
                                       t_land + 0.4 * kLandSeconds, t_end};
  const double pitch = Keyed(times, {0, 0.7 * kTakeoffPitch, kTakeoffPitch, kTakeoffPitch, 0, 0}, tau);
  const Eigen::Vector2d rolled = RolledAnkle(body, body.ball_forward, pitch);
  for (int s = 0; s < 2; ++s) {
    pose.ankle[s][1] = rolled[0] + lift;
    pose.ankle[s][2] = rolled[1];
    pose.foot_pitch[s] = pitch;
    // On the ground the toes stay flat while the heel rises; they straighten
    // over the first 5 % of a leg length of lift.
    pose.angles[ThighOf(s) + 3][0] = -pitch * (1 - Clamp01(lift / (0.05 * body.leg())));
  }
  // Arms swing back in the countermovement and drive up through take-off;
  // the trunk folds forward in the crouch. Peak angles scale with effort.
  const std::array<double, 6> arm_times = {0, t_push, t_fly, t_land, t_rec, t_end};
  const double effort = std::min(1.3, p.amplitude * p.arm_swing);
  const double arm = Keyed(arm_times, {0, 45 * effort, -150 * effort, -110 * effort,
                                       -30 * effort, 0}, tau);
  const double fold = Keyed(arm_times, {0, 25, 0, 5, 20, 0}, tau);
  for (int s = 0; s < 2; ++s) {
    pose.angles[UpperArmOf(s)][0] = arm;
    pose.angles[ForeArmOf(s)][0] = -12 - 0.1 * std::abs(arm);
  }
  pose.pelvis_tilt[0] += fold;
  pose.angles[kChest][0] += 0.4 * fold;
  pose.angles[kNeck][0] -= 0.7 * fold;
  return pose;
}

BodyPose KickPose(const BodyDims& body, const ClassParams& p, double t) {
  BodyPose pose = StandingPose(body, p);
  // A front kick with its chamber and recovery takes about 0.9 s; the rest of
  // each period is spent standing.
  constexpr double kKickSeconds = 0.9;
  const double period = std::max(1 / p.rate, kKickSeconds);
  const double n = std::floor(t / period);
  const double s = Clamp01((t - n * period) / kKickSeconds);
  const int side = p.alternate ? (p.side + static_cast<int>(std::fmod(n, 2.0))) % 2 : p.side;
  const double sign = SideSign(side);
  const double up = std::sin(kPi * s) * std::sin(kPi * s);  // 0 -> 1 (s = 0.5) -> 0
  // The weight moves over the standing foot before the kick and back after.
  const double shift = SmoothStep(s / 0.15) * (1 - SmoothStep((s - 0.85) / 0.15));
  pose.pelvis[0] = -sign * body.hip_half_width * 0.9 * shift;
  // The foot swings forward and up about the hip, to 55-100 degrees from
  // hanging; the leg is folded (chambered) on the way up and down and
  // straight at the top.
  const double elevation = std::min(100.0, 55 + 35 * p.amplitude) * kPi / 180 * up;
  const double fold = 1 - 0.35 * std::pow(std::sin(2 * kPi * s), 2);
  const Eigen::Vector3d hip(sign * body.hip_half_width, pose.pelvis[1] - body.pelvis_above_hip, 0);
  const Eigen::Vector3d rest = pose.ankle[side] - hip;
  const double c = std::cos(elevation), sn = std::sin(elevation);
  // Rotation of `rest` about X by -elevation swings the foot toward +Z.
  const Eigen::Vector3d swung(rest[0], rest[1] * c + rest[2] * sn, -rest[1] * sn + rest[2] * c);
  pose.ankle[side] = hip + swung * fold;
  pose.foot_pitch[side] = 30 * up;  // toes pointed (instep or ball strike)
  // Counterbalance: the trunk and pelvis lean back, the arms come up and out.
  pose.pelvis_tilt[0] -= 10 * up * p.amplitude;
  pose.angles[kSpine][0] -= 8 * up * p.amplitude;
  pose.angles[kNeck][0] += 10 * up * p.amplitude;
  for (int a = 0; a < 2; ++a) {
    pose.angles[UpperArmOf(a)][2] = SideSign(a) * (6 + 25 * shift * p.arm_swing);
    pose.angles[UpperArmOf(a)][0] = -20 * shift;
    pose.angles[ForeArmOf(a)][0] = -12 - 60 * shift;
  }
  return pose;
}

BodyPose SquatPose(const BodyDims& body, const ClassParams& p, double t) {
  BodyPose pose = StandingPose(body, p);
  const double s = Wrap01(t * p.rate);
  // Down in 40 % of the cycle, a short hold, up in 35 %, a pause standing.
  const double d = s < 0.4    ? SmoothStep(s / 0.4)
                   : s < 0.55 ? 1.0
                              : 1 - SmoothStep((s - 0.55) / 0.35);
  // Hips drop 25-40 % of leg length (knees bent to about 90-110 degrees);
  // they move back and the trunk leans forward to keep the centre of mass
  // over the feet.
  const double depth = (0.25 + 0.15 * Clamp01(p.amplitude - 0.5)) * body.leg();
  pose.pelvis[1] -= depth * d;
  pose.pelvis[2] -= 0.3 * depth * d;
  pose.pelvis_tilt[0] += 30 * d;
  pose.angles[kSpine][0] += 8 * d;
  pose.angles[kNeck][0] -= 15 * d;
  pose.angles[kHead][0] -= 10 * d;
  for (int a = 0; a < 2; ++a) {
    pose.ankle[a][0] = SideSign(a) * body.hip_half_width * 1.6;  // a wider stance
    pose.angles[UpperArmOf(a)][0] = -75 * d * std::min(1.2, p.arm_swing);  // arms forward
    pose.angles[ForeArmOf(a)][0] = -12 + 6 * d;
  }
  return pose;
}

}  // namespace motiondb::synth
