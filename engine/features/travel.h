// Travel: how a whole-body stretch moves through space (whether it travels at
// all, whether it walks or runs, which way it goes relative to its facing,
// how it turns), a group of a stretch's signature (signature.h) that
// whole-body queries compare (query/motion_distance.h).
//
// Why a group of its own. A signature's aspects are compared as movement
// around their own mean, in units of their own amplitude (signature.h),
// because the mean pose and the amplitude are where styles differ. For root
// travel that also removes what the body does: the mean velocity (standing or going;
// forwards, backwards or sideways) and the mean turn rate (a walk that turns
// left, one that turns right, one that goes straight). And a walk and a run
// differ in a timing that lies across two aspects (below), which DTW aligns
// separately. TravelOf measures these from a stretch's coarse features; the
// distance charges their differences.
//
// Travelling: `moving` (below), how much the stretch gets anywhere. A slow
// run against a take that stands and waves differs in nothing else that
// re-ranking sees once each aspect is normalised.
//
// Gait: walk or run, by mechanics, not speed. A walk vaults over a stiff
// stance leg like an inverted pendulum: the pelvis is highest at mid-stance,
// when the legs pass each other, and lowest at double support, legs spread. A
// run bounces on a compressed stance leg like a spring: the pelvis is lowest
// at mid-stance and highest in flight, legs spread. A slow jog without a
// flight phase keeps the spring's timing. So the correlation, over a stretch,
// of the pelvis height (torso column kTorsoHeightCol) with the spread of the
// legs (the distance between the left and right hip->knee + knee->ankle
// directions: ~0 with the legs together, growing with the stride, whatever
// the body's size) is negative for a walk and positive for a run, at any
// speed: an elderly actor's run is as slow and as long as an active walk.
// `gait` is tanh(correlation / 0.15): about -1 for a walk, +1 for a run.
// Measured on coarse features (10 fps): bandai dataset-2, every run take
// +0.14..+0.79, every walk and turning walk -0.12..-0.86; dataset-1, every
// dash and run above 0 (dashes from +0.21, a tired run at +0.02) but one
// childish run (-0.15), and 26 of 30 walks below 0 (the other four shuffle:
// their pelvis bobs by under 2 % of the leg length, and the timing is lost
// in noise);
// synthetic walks (tools/synth) -0.57..-0.69, runs +0.84..+0.90.
//
// Direction: the unit direction of the mean horizontal velocity in the
// heading frame (forward, left). Bandai dataset-1: forward walks -3..+9
// degrees, backward walks 173-180, walks to the left +8..+44, to the right
// -11..-36 (actors turn their hips toward where they go).
//
// Turn: the mean turn rate, radians per step (features.h). Bandai dataset-2:
// walks within +-0.012, walks turning left +0.11..+0.34, right -0.10..-0.35
// (features version 2; before it, a take's first and last half stride read
// its hips' swing as turning: walks within +-0.03, CMU's 02_01 walk +0.14).
//
// Weights in [0, 1]: gait and direction are only read when the body travels,
// so a wave, a kick or a squat (whose pelvis and legs move too) is not given a
// gait or a direction:
//   moving:   0 at or below 0.1 leg lengths per step of net travel (swaying or
//             shifting weight in place, ~0.15 m/s), 1 at or above 0.3 (a very
//             slow walk, ~0.5 m/s), linear between;
//   stepping: moving, with the mean speed for the net travel, times the legs'
//             spread RMS around its mean over 0.1, capped at 1 (a stride swings
//             it by 0.2-0.6; standing jitter by under 0.02): travel without
//             strides (gliding) has no gait.
// query/motion_distance.h compares the signatures of two stretches by
// moving, stepping * gait, moving * direction and turn.
// travel.cc says how each constant was chosen.
//
// Thread safety: pure functions of plain values.
#pragma once

#include <cstdint>

#include "engine/features/features.h"

namespace motiondb::features {

struct TravelSignature {
  float gait = 0;      // ~-1 walk, ~+1 run (0: no evidence)
  float stepping = 0;  // weight of `gait`, 0..1
  float moving = 0;    // how much it travels, 0..1; the weight of the direction
  float forward = 1, left = 0;  // unit direction of the mean travel (heading frame)
  float turn = 0;      // mean turn rate, radians per step, + = left
};

// The travel of coarse frames [begin, end) of `f` (clamped); all weights 0 and
// no turn for fewer than 3 frames.
TravelSignature TravelOf(const SequenceFeatures& f, uint32_t begin, uint32_t end);


}  // namespace motiondb::features
