// The motion model of the synthetic generator: each motion class is a function
// of time that describes the body in a heading-aligned "body frame", before
// inverse kinematics turns it into joint angles (solver.h).
//
// Body frame: origin on the ground under the performer's travel point, +Y up,
// +Z the current heading, +X the performer's left. The body frame itself moves
// along +Z at BodyPose::forward_speed; the legs are given as ankle targets in
// this frame, so a stance foot that should stay put on the ground simply moves
// backwards at exactly that speed (no foot sliding by construction).
//
// All functions here are pure and total: any time (even negative) gives a
// finite pose.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string_view>

#include "tools/synth/body.h"
#include "tools/synth/random.h"

namespace motiondb::synth {

// Persisted in labels.tsv by name; the order is the order classes are cycled.
enum class MotionClass : uint8_t {
  kWalk = 0,
  kRun,
  kJump,
  kWaveLeft,
  kWaveRight,
  kPunch,
  kKick,
  kSquat,
};
inline constexpr int kClassCount = 8;
// "walk", "run", "jump", "wave_left", "wave_right", "punch", "kick", "squat".
std::string_view ClassName(MotionClass c);
bool IsLocomotion(MotionClass c);

// One instant of a motion class, in the body frame. Angles in degrees.
struct BodyPose {
  double forward_speed = 0;             // cm/s: how fast the body frame travels
  Eigen::Vector3d pelvis{0, 0, 0};      // root position (y = height above the ground)
  // Root rotation relative to the heading, by axis (x: pitch, + leans forward;
  // y: yaw; z: roll, + tilts the left side down), composed Z X Y like the channels.
  std::array<double, 3> pelvis_tilt{};
  std::array<Eigen::Vector3d, 2> ankle;  // ankle targets, by side
  std::array<double, 2> foot_pitch{};    // + lifts the heel (plantar flexion)
  // Local angles by axis (x, y, z) of every joint the solver does not compute
  // (trunk, neck, head, arms); legs are filled in by inverse kinematics.
  std::array<std::array<double, 3>, kJointCount> angles{};
};

// (1 - w) * a + w * b, field by field (angles are small and far from wrapping,
// so linear blending of Euler angles is smooth).
BodyPose Mix(const BodyPose& a, const BodyPose& b, double w);

// How one segment of motion is performed. Drawn once per segment (DrawParams).
struct ClassParams {
  MotionClass motion = MotionClass::kWalk;
  double rate = 1;        // Hz: gait cycles, wave oscillations, punches, kicks, squats, jumps
  double amplitude = 1;   // scale of the class's main excursion (stride, wave arc, depth...)
  double arm_swing = 1;   // scale of arm swing / secondary arm motion
  double crouch = 0;      // 0 = upright, 1 = deeply bent knees
  double lean = 0;        // extra forward trunk pitch, degrees
  double asymmetry = 0;   // -1..1: > 0 the left side does more (limp, favoured side)
  double duty = 0.6;      // gait: fraction of a cycle each foot is on the ground
  double stride = 100;    // gait: travel per cycle, cm
  double duration = 5;    // seconds of this segment (a wave raises and lowers the arm)
  int side = kLeft;       // punch/kick: the side that starts
  bool alternate = false; // punch/kick: alternate sides
  double height = 30;     // jump: apex height of the hips above take-off, cm
  double reach = 0;       // jump: forward distance per jump, cm
};

// The qualitative manner of a whole sequence; its name is the "style" label.
struct Style {
  std::string_view name;
  double rate = 1, amplitude = 1, arm_swing = 1, crouch = 0, lean = 0, asymmetry = 0;
  double noise = 1;  // scale of the smooth perturbations
};
inline constexpr int kStyleCount = 6;
// "neutral", "energetic", "tired", "crouched", "stiff", "asymmetric".
const Style& StyleAt(int i);

// Parameters of one segment of class `c`, performed with `style` by `body`,
// lasting `duration` seconds.
ClassParams DrawParams(MotionClass c, const Style& style, const BodyDims& body, double duration,
                       Rng* rng);

// The pose of `p` at `t` seconds into its segment; `phase` counts gait cycles
// (shared by the segments of a chain so walk and run blend in step).
BodyPose PoseOf(const BodyDims& body, const ClassParams& p, double t, double phase);

// --- building blocks shared by the class files ---

// Quiet standing: feet under the hips, slightly bent knees for `crouch`,
// arms hanging relaxed.
BodyPose StandingPose(const BodyDims& body, const ClassParams& p);
// Walking and running (locomotion.cc).
BodyPose GaitPose(const BodyDims& body, const ClassParams& p, double phase);
// Arm gestures (gestures.cc).
BodyPose WavePose(const BodyDims& body, const ClassParams& p, double t, int side);
BodyPose PunchPose(const BodyDims& body, const ClassParams& p, double t);
// Whole-body actions (actions.cc).
BodyPose JumpPose(const BodyDims& body, const ClassParams& p, double t);
BodyPose KickPose(const BodyDims& body, const ClassParams& p, double t);
BodyPose SquatPose(const BodyDims& body, const ClassParams& p, double t);

// The ankle (height, forward) when the foot, its ball on the ground at
// forward position `ball_z`, is rolled heel-up by `pitch_deg` about the ball.
Eigen::Vector2d RolledAnkle(const BodyDims& body, double ball_z, double pitch_deg);
// Seconds of one jump without the pause after it (see actions.cc).
double JumpActiveSeconds(double height_cm);

// Small shared curves.
inline double Clamp01(double x) { return x < 0 ? 0 : (x > 1 ? 1 : x); }
// C1 ease from 0 (x <= 0) to 1 (x >= 1).
inline double SmoothStep(double x) {
  x = Clamp01(x);
  return x * x * (3 - 2 * x);
}
// Cubic Hermite from p0 (s = 0) to p1 (s = 1) with end slopes m0, m1 per unit s.
inline double Hermite(double p0, double p1, double m0, double m1, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 +
         (s3 - s2) * m1;
}
// Fractional part in [0, 1).
double Wrap01(double x);

}  // namespace motiondb::synth
