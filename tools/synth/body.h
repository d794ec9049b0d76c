// The synthetic performer: a 21-joint human skeleton of the project's own, with
// body proportions drawn per sequence.
//
// Layout: Y up, facing +Z, the performer's left on +X, lengths in centimetres.
// The rest pose stands upright with the arms hanging down, so every limb rests
// along -Y and "flexion" is a rotation about the joint's X axis. The root has 6
// channels (Xposition Yposition Zposition Zrotation Xrotation Yrotation), every
// other joint 3 rotation channels in the same Z X Y order. Joint names follow
// the widespread CMU/Mixamo spelling (Hips, LeftUpLeg, LeftForeArm ...), so the
// body map recognises the skeleton by name.
//
// Segment lengths are fractions of stature from the anthropometric tables of
// Drillis & Contini (1966), as reprinted in Winter, "Biomechanics and Motor
// Control of Human Movement", fig. 4.1 — not fitted to any capture.
#pragma once

#include <cstdint>

#include "motiondb/motion.h"
#include "tools/synth/random.h"

namespace motiondb::synth {

// Joint indices in the skeleton (parents always come first).
enum JointId : int {
  kHips = 0,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kLeftShoulder,   // clavicle
  kLeftArm,        // shoulder joint (upper arm)
  kLeftForeArm,    // elbow
  kLeftHand,       // wrist
  kRightShoulder,
  kRightArm,
  kRightForeArm,
  kRightHand,
  kLeftUpLeg,      // hip joint (thigh)
  kLeftLeg,        // knee (shin)
  kLeftFoot,       // ankle
  kLeftToe,        // ball of the foot
  kRightUpLeg,
  kRightLeg,
  kRightFoot,
  kRightToe,
  kJointCount,
};

// Sides, for code shared by both limbs: 0 = left (+X), 1 = right (-X).
inline constexpr int kLeft = 0;
inline constexpr int kRight = 1;
// +1 for the left side, -1 for the right: mirrors lateral coordinates and the
// Z/Y rotations of one side onto the other.
inline double SideSign(int side) { return side == kLeft ? 1.0 : -1.0; }
inline int ThighOf(int side) { return side == kLeft ? kLeftUpLeg : kRightUpLeg; }
inline int UpperArmOf(int side) { return side == kLeft ? kLeftArm : kRightArm; }
inline int ForeArmOf(int side) { return side == kLeft ? kLeftForeArm : kRightForeArm; }
inline int HandOf(int side) { return side == kLeft ? kLeftHand : kRightHand; }
inline int ClavicleOf(int side) { return side == kLeft ? kLeftShoulder : kRightShoulder; }

// The dimensions the motion model needs, in centimetres.
struct BodyDims {
  double stature = 170;
  double thigh = 0;            // hip joint -> knee
  double shin = 0;             // knee -> ankle
  double ankle_height = 0;     // ankle above the ground when standing
  double ball_forward = 0;     // ball of the foot ahead of the ankle
  double ball_height = 0;      // ball of the foot above the ground
  double hip_half_width = 0;   // hip joint lateral offset from the pelvis centre
  double pelvis_above_hip = 0; // root (pelvis centre) above the hip joints
  double shoulder_half_width = 0;  // shoulder joint lateral offset from the midline
  double shoulder_height = 0;  // shoulder joint above the ground, standing
  double upper_arm = 0;
  double forearm = 0;
  double hand = 0;             // wrist -> fingertips
  double leg() const { return thigh + shin; }
  // Root height when standing with straight legs.
  double standing_root_height() const { return leg() + ankle_height + pelvis_above_hip; }
};

// Draws a performer: stature 150-195 cm (roughly the 1st-99th percentile range
// of adult men and women together) and independent +-5 % variations of leg,
// arm and shoulder proportions (about two standard deviations of the ratios).
BodyDims DrawBody(Rng* rng);

// The skeleton of `dims` (21 joints, End Sites on head, hands and toes).
Skeleton BuildSkeleton(const BodyDims& dims);

}  // namespace motiondb::synth
