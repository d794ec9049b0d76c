// The catalogue of motion classes and styles, the parameter draws, and the
// standing pose every stationary class starts from.
#include <cmath>

#include "tools/synth/pose.h"

namespace motiondb::synth {

namespace {

constexpr std::string_view kClassNames[kClassCount] = {
    "walk", "run", "jump", "wave_left", "wave_right", "punch", "kick", "squat"};

// Styles shift a class's parameters the way a performer's manner would; the
// spread inside each style comes from the per-segment draws in DrawParams.
constexpr Style kStyles[kStyleCount] = {
    {.name = "neutral"},
    {.name = "energetic", .rate = 1.2, .amplitude = 1.2, .arm_swing = 1.4},
    {.name = "tired", .rate = 0.8, .amplitude = 0.8, .arm_swing = 0.6, .lean = 8},
    {.name = "crouched", .crouch = 0.6, .lean = 10},
    {.name = "stiff", .amplitude = 0.85, .arm_swing = 0.3, .noise = 0.5},
    {.name = "asymmetric", .asymmetry = 0.6},
};

constexpr double kGravity = 981.0;  // cm/s^2

// Walking gives way to running near Froude number v^2 / (g l) = 0.5 (Alexander
// 1989, "Optimization and gaits in the locomotion of vertebrates"). Walks are
// drawn below it and runs above it with a margin, so that even across the
// range of leg lengths every run is faster than every walk.
constexpr double kWalkFroudeLo = 0.10, kWalkFroudeHi = 0.45;
constexpr double kRunFroudeLo = 0.70, kRunFroudeHi = 1.80;

// A value in [lo, hi], pushed up or down the range by a style factor (1 = none).
double DrawInRange(double lo, double hi, double style_factor, Rng* rng) {
  const double u = Clamp01(0.15 + 0.7 * rng->Unit() + (style_factor - 1.0));
  return lo + (hi - lo) * u;
}

void DrawGait(const Style& style, const BodyDims& body, Rng* rng, ClassParams* p) {
  const bool run = p->motion == MotionClass::kRun;
  const double froude = run ? DrawInRange(kRunFroudeLo, kRunFroudeHi, style.rate, rng)
                            : DrawInRange(kWalkFroudeLo, kWalkFroudeHi, style.rate, rng);
  const double leg = body.leg() + body.ankle_height;
  const double speed = std::sqrt(froude * kGravity * leg);
  // Relative stride length grows as Froude^0.3 for both gaits (Alexander 1984,
  // "Stride length and speed for adults, children, and fossil hominids").
  p->stride = 2.3 * std::pow(froude, 0.3) * leg * rng->Uniform(0.92, 1.08);
  p->rate = speed / p->stride;
  // Duty factor: about 0.6 for walking (double support), 0.3-0.4 for
  // running (a flight phase in every step).
  p->duty = run ? rng->Uniform(0.30, 0.38) : rng->Uniform(0.58, 0.64);
}

}  // namespace

std::string_view ClassName(MotionClass c) { return kClassNames[static_cast<int>(c) % kClassCount]; }

bool IsLocomotion(MotionClass c) { return c == MotionClass::kWalk || c == MotionClass::kRun; }

const Style& StyleAt(int i) { return kStyles[((i % kStyleCount) + kStyleCount) % kStyleCount]; }

double Wrap01(double x) { return x - std::floor(x); }

BodyPose Mix(const BodyPose& a, const BodyPose& b, double w) {
  auto lerp = [w](double x, double y) { return x + (y - x) * w; };
  BodyPose m;
  m.forward_speed = lerp(a.forward_speed, b.forward_speed);
  m.pelvis = a.pelvis + (b.pelvis - a.pelvis) * w;
  for (int s = 0; s < 2; ++s) {
    m.ankle[s] = a.ankle[s] + (b.ankle[s] - a.ankle[s]) * w;
    m.foot_pitch[s] = lerp(a.foot_pitch[s], b.foot_pitch[s]);
  }
  for (int k = 0; k < 3; ++k) m.pelvis_tilt[k] = lerp(a.pelvis_tilt[k], b.pelvis_tilt[k]);
  for (int j = 0; j < kJointCount; ++j)
    for (int k = 0; k < 3; ++k) m.angles[j][k] = lerp(a.angles[j][k], b.angles[j][k]);
  return m;
}

ClassParams DrawParams(MotionClass c, const Style& style, const BodyDims& body, double duration,
                       Rng* rng) {
  ClassParams p;
  p.motion = c;
  p.duration = duration;
  p.amplitude = style.amplitude * rng->Uniform(0.85, 1.15);
  p.arm_swing = style.arm_swing * rng->Uniform(0.8, 1.2);
  p.crouch = Clamp01(style.crouch + rng->Uniform(0.0, 0.15));
  p.lean = style.lean + rng->Uniform(-2.0, 4.0);
  p.asymmetry = style.asymmetry * rng->Sign() + rng->Uniform(-0.1, 0.1);
  p.side = rng->Chance(0.5) ? kLeft : kRight;
  switch (c) {
    case MotionClass::kWalk:
    case MotionClass::kRun:
      DrawGait(style, body, rng, &p);
      break;
    case MotionClass::kJump:
      // Countermovement jumps of untrained to fit adults raise the centre of
      // mass 20-50 cm; some jumps also travel forward (a standing hop).
      p.height = DrawInRange(15, 45, style.amplitude, rng);
      p.reach = rng->Chance(0.5) ? rng->Uniform(20, 80) * style.amplitude : 0.0;
      // Jumps are separated by a pause of 0.2-1.0 s.
      p.rate = 1.0 / (JumpActiveSeconds(p.height) + rng->Uniform(0.2, 1.0));
      break;
    case MotionClass::kWaveLeft:
    case MotionClass::kWaveRight:
      // Hand waves oscillate at 1.5-3 Hz.
      p.rate = DrawInRange(1.5, 3.0, style.rate, rng);
      p.side = c == MotionClass::kWaveLeft ? kLeft : kRight;
      break;
    case MotionClass::kPunch:
      // Repeated punches: 0.8-2 per second (a jab takes about 0.3-0.5 s out and back).
      p.rate = DrawInRange(0.8, 2.0, style.rate, rng);
      p.alternate = rng->Chance(0.6);
      break;
    case MotionClass::kKick:
      // A kick and its recovery take 0.8-1.2 s; 0.4-0.8 kicks per second.
      p.rate = DrawInRange(0.4, 0.8, style.rate, rng);
      p.alternate = rng->Chance(0.3);
      break;
    case MotionClass::kSquat:
      // A controlled squat takes 2-4 s down and up.
      p.rate = DrawInRange(0.25, 0.5, style.rate, rng);
      break;
  }
  return p;
}

BodyPose PoseOf(const BodyDims& body, const ClassParams& p, double t, double phase) {
  switch (p.motion) {
    case MotionClass::kWalk:
    case MotionClass::kRun: return GaitPose(body, p, phase);
    case MotionClass::kJump: return JumpPose(body, p, t);
    case MotionClass::kWaveLeft: return WavePose(body, p, t, kLeft);
    case MotionClass::kWaveRight: return WavePose(body, p, t, kRight);
    case MotionClass::kPunch: return PunchPose(body, p, t);
    case MotionClass::kKick: return KickPose(body, p, t);
    case MotionClass::kSquat: return SquatPose(body, p, t);
  }
  return StandingPose(body, p);
}

BodyPose StandingPose(const BodyDims& body, const ClassParams& p) {
  BodyPose pose;
  // Knees are never locked straight (1 % of leg length even when upright);
  // a full crouch lowers the hips by 15 % of leg length.
  const double drop = body.leg() * (0.01 + 0.14 * p.crouch);
  pose.pelvis = {0, body.standing_root_height() - drop, 0};
  pose.pelvis_tilt[0] = 12 * p.crouch;  // a bent-knee stance tips the pelvis forward
  for (int s = 0; s < 2; ++s)
    pose.ankle[s] = {SideSign(s) * body.hip_half_width * 1.1, body.ankle_height, 0};
  pose.angles[kSpine][0] = 0.5 * p.lean;
  pose.angles[kChest][0] = 0.5 * p.lean;
  // The head stays level: the neck and head undo the trunk's pitch.
  pose.angles[kNeck][0] = -0.5 * (p.lean + pose.pelvis_tilt[0]);
  pose.angles[kHead][0] = -0.5 * (p.lean + pose.pelvis_tilt[0]);
  for (int s = 0; s < 2; ++s) {
    pose.angles[UpperArmOf(s)][2] = SideSign(s) * 6;  // arms hang just clear of the body
    pose.angles[ForeArmOf(s)][0] = -12;               // relaxed elbows are slightly bent
  }
  return pose;
}

}  // namespace motiondb::synth
