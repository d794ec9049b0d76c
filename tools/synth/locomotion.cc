// Walking and running: one gait model with a duty factor.
//
// Each foot cycles through stance (on the ground, moving backwards in the body
// frame at the travel speed, so it is still in the world), heel-off (rolling
// over the ball of the foot) and swing (a smooth arc forward to the next
// contact). With a duty factor above 0.5 both feet share the ground (walking);
// below 0.5 there is a flight phase (running).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "tools/synth/pose.h"

namespace motiondb::synth {

namespace {

constexpr double kTau = 2 * std::numbers::pi;
constexpr double kDeg = 180 / std::numbers::pi;

struct FootState {
  Eigen::Vector3d ankle;
  double pitch;         // degrees, + heel up
  double toe = 0;       // toe joint flexion: - bends the toes back
};

// Where one foot is at `u` cycles after its heel contact.
FootState FootAt(const BodyDims& body, const ClassParams& p, double u, double clearance,
                 double max_pitch) {
  const double stride = p.stride;
  const double duty = p.duty;
  // The last third of stance rolls over the ball (heel-off precedes toe-off
  // by about 20 % of the gait cycle in walking). The roll lifts and advances
  // the ankle, which is how a leg reaches a stride longer than itself.
  const double roll = 0.35 * duty;
  const double flat = duty - roll;
  // Contact a little under half a stance length ahead: the roll extends the
  // reach behind, so this centres the leg's excursion under the hips.
  const double contact_z = 0.45 * stride * duty;
  const double roll_z = contact_z - stride * flat;  // ankle when the heel lifts
  if (u < flat) return {{0, body.ankle_height, contact_z - stride * u}, 0};
  if (u < duty) {
    const double ball_z = roll_z + body.ball_forward - stride * (u - flat);
    const double pitch = max_pitch * SmoothStep((u - flat) / roll);
    const Eigen::Vector2d a = RolledAnkle(body, ball_z, pitch);
    return {{0, a[0], a[1]}, pitch, -pitch};  // the toes stay flat on the ground
  }
  // Swing: leave from the toe-off pose, arrive at the next contact with the
  // ground's speed in the body frame (-stride per cycle), so the foot neither
  // jerks at lift-off nor skids at touch-down.
  const Eigen::Vector2d off = RolledAnkle(body, roll_z + body.ball_forward - stride * roll, max_pitch);
  const double s = (u - duty) / (1 - duty);
  const double slope = -stride * (1 - duty);
  const double z = Hermite(off[1], contact_z, slope, slope, s);
  const double y = off[0] + (body.ankle_height - off[0]) * SmoothStep(s) +
                   clearance * std::sin(std::numbers::pi * s);
  // The toes point down at lift-off and come up to clear the ground mid-swing.
  const double pitch = max_pitch * (1 - SmoothStep(s / 0.6)) - 8 * std::sin(std::numbers::pi * s);
  // The toes straighten as they leave the ground.
  return {{0, y, z}, pitch, -max_pitch * (1 - SmoothStep(s / 0.3))};
}

}  // namespace

Eigen::Vector2d RolledAnkle(const BodyDims& body, double ball_z, double pitch_deg) {
  const double p = pitch_deg / kDeg;
  const double up = body.ankle_height - body.ball_height;  // ankle above the ball
  const double back = body.ball_forward;                   // ankle behind the ball
  // Rotating (up, -back) about X by p (y' = y cos - z sin, z' = y sin + z cos).
  return {body.ball_height + up * std::cos(p) + back * std::sin(p),  // height
          ball_z + up * std::sin(p) - back * std::cos(p)};           // forward
}

BodyPose GaitPose(const BodyDims& body, const ClassParams& p, double phase) {
  const bool run = p.duty < 0.5;
  const double leg = body.leg();
  BodyPose pose = StandingPose(body, p);
  pose.forward_speed = p.stride * p.rate;
  const double u_left = Wrap01(phase);
  // Mid-stance of the left foot; the right foot is half a cycle later.
  const double mid = 0.5 * (p.duty - 0.25 * p.duty);
  const double a = kTau * (u_left - mid);
  // Walking vaults over a stiff leg (hips highest at mid-stance); running
  // compresses a spring (lowest at mid-stance). Vertical excursions of the
  // hips are about 5 cm walking and 8 cm running for an adult (0.03 and 0.05
  // of leg length either side), more for bigger strides.
  const double bob = (run ? -0.05 : 0.03) * leg * p.amplitude * std::cos(2 * a);
  const double base_drop = (run ? 0.09 : 0.05) * leg;
  pose.pelvis[1] += bob - base_drop;
  pose.pelvis[0] = (run ? 0.008 : 0.02) * body.stature * std::cos(a);  // over the stance foot
  pose.pelvis_tilt[0] += run ? 6 + 0.5 * p.lean : 2;
  pose.pelvis_tilt[1] = -(run ? 4 : 6) * p.amplitude * std::cos(kTau * u_left);
  pose.pelvis_tilt[2] = 3 * std::sin(2 * a);
  // The shoulders counter-rotate against the pelvis.
  pose.angles[kChest][1] = -1.6 * pose.pelvis_tilt[1];
  pose.angles[kNeck][0] -= 0.5 * pose.pelvis_tilt[0];
  for (int s = 0; s < 2; ++s) {
    const double side_gain = 1 + 0.3 * p.asymmetry * SideSign(s);
    const double u = Wrap01(phase + 0.5 * s);
    const double clearance = (run ? 0.22 : 0.07) * leg * p.amplitude * side_gain;
    // The foot leaves the ground at about 45 degrees walking, 50 running.
    const FootState f = FootAt(body, p, u, clearance, run ? 50 : 45);
    pose.ankle[s] = f.ankle;
    pose.ankle[s][0] = SideSign(s) * body.hip_half_width * (run ? 0.8 : 1.0);
    pose.foot_pitch[s] = f.pitch;
    pose.angles[ThighOf(s) + 3][0] = f.toe;
    // Each arm swings with the opposite leg: back when its own leg is forward.
    const double swing = (run ? 35 : 18) * p.arm_swing * side_gain * std::cos(kTau * u);
    pose.angles[UpperArmOf(s)][0] = swing;
    pose.angles[UpperArmOf(s)][2] = SideSign(s) * (run ? 10 : 6);
    const double elbow = run ? 85 : 15;
    pose.angles[ForeArmOf(s)][0] = -(elbow + 0.4 * std::max(0.0, -swing));
  }
  return pose;
}

}  // namespace motiondb::synth
