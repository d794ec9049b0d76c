// Rig variants: one capture re-expressed on another rig convention, with
// every joint's world position unchanged in every frame — the captures that
// foreign exporters hand motiondb (Character Creator / iClone, Mixamo, 3ds Max
// Biped, Blender, Unreal, plain anatomical names, no names at all), made from
// the synthetic performer so tests and benchmarks can check that a rig's
// convention changes nothing that motiondb computes from a motion.
//
// What a variant changes:
//   - names: the convention's spelling of each of the performer's 21 joints
//     (prefixes such as "CC_Base_", "mixamorig:", "Bip01 "; sides as
//     "Left", "L_", " L ", ".L", "_l");
//   - rest frames: each joint's local frame rotated by a fixed rotation Q_j,
//     so that, as in Character Creator, Maya or Bandai Namco exports, a bone
//     lies along its joint's local X (or Y) axis and the zero pose is not a
//     standing pose. Offsets become Q_parent^-1 * offset, end sites
//     Q_joint^-1 * end site, position channels Q_parent^-1 * t, and each
//     frame's local rotation L becomes Q_parent^-1 * L * Q_joint, written as
//     "Zrotation Xrotation Yrotation" channels, offsets rounded to 1e-6 of
//     the length unit as exporters print them; world positions are those of
//     the source to float precision;
//   - units: every length times `scale` (0.01: centimetres to metres);
//   - helpers: a joint above the pelvis where the convention has one
//     (CC_Base_BoneRoot, Bip01, root), twist joints on the upper arms,
//     forearms, thighs and shins, and five three-joint fingers per hand spread
//     evenly across the hand's axis (so the hand still points where it did).
//
// Errors: InvalidArgument for a motion that is not on the performer's
// skeleton (tools/synth/body.h) or whose values do not fit it.
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::synth {

enum class NamingScheme : uint8_t {
  kStandard,          // Hips, LeftUpLeg, LeftForeArm ... (the performer's own)
  kMixamo,            // mixamorig:Hips, mixamorig:LeftUpLeg, mixamorig:LeftToeBase ...
  kCharacterCreator,  // CC_Base_Hip, CC_Base_L_Thigh, CC_Base_L_Calf, CC_Base_NeckTwist01 ...
  kBiped,             // Bip01 Pelvis, Bip01 L Thigh, Bip01 L Calf, Bip01 L Toe0 ...
  kBlender,           // spine, spine.003, thigh.L, shin.L, upper_arm.L ... (no head name)
  kUnreal,            // pelvis, thigh_l, calf_l, ball_l, upperarm_l, lowerarm_l ...
  kAnatomical,        // Pelvis, L_Hip, L_Knee, L_Ankle, L_Shoulder, L_Elbow, L_Wrist ...
  kAnonymous,         // j0, j1, ... : no cue at all
};
inline constexpr int kNamingSchemeCount = 8;

enum class RestFrames : uint8_t {
  kIdentity,    // the source's frames: the zero pose is the standing rest pose
  kBoneAlongX,  // each bone along its joint's local +X (Maya, Character Creator, Bandai)
  kBoneAlongY,  // each bone along its joint's local +Y (Blender)
  kRandom,      // a seeded random rotation per joint
};
inline constexpr int kRestFramesCount = 4;

struct RigVariant {
  NamingScheme naming = NamingScheme::kStandard;
  RestFrames rest_frames = RestFrames::kIdentity;
  double scale = 1.0;    // length unit factor, in (0, 1000]
  bool helpers = false;  // root above the pelvis, twist joints, fingers
  uint64_t seed = 1;     // for RestFrames::kRandom
};

// "standard", "mixamo", "cc", "biped", "blender", "unreal", "anatomical", "anonymous".
std::string_view NamingSchemeName(NamingScheme s);
// "identity", "along-x", "along-y", "random".
std::string_view RestFramesName(RestFrames r);
// Parse the names above; false when unknown.
bool ParseNamingScheme(std::string_view name, NamingScheme* out);
bool ParseRestFrames(std::string_view name, RestFrames* out);
// "cc/along-x", with "+helpers" and "*0.01" when set: a variant's short name.
std::string VariantName(const RigVariant& v);

// Variant `index` of a "mixed" collection: every naming scheme in turn, each
// with every kind of rest frames in turn, helpers on every other one, and
// units that cycle through cm, m and inches (seed = index).
RigVariant MixedVariant(uint64_t index);

// `motion` (on the performer's skeleton, BuildSkeleton) on the rig `variant`.
Status ToRig(const Motion& motion, const RigVariant& variant, Motion* out);

// The index in ToRig's output of each joint of the performer's skeleton
// (JointId order), for comparing the two: ToRig inserts helper joints.
std::vector<int> PerformerJoints(const RigVariant& variant);

// Any BVH-convention motion (no ASF axis frames) with its joints' rest frames
// rotated as `frames` says, world positions unchanged: the part of ToRig that
// applies to captures of any skeleton. Every joint gets Z X Y rotation
// channels, and X Y Z position channels where it had any.
Status WithRestFrames(const Motion& motion, RestFrames frames, uint64_t seed, Motion* out);

}  // namespace motiondb::synth
