#include "tools/synth/body.h"

#include <cmath>
#include <string>

namespace motiondb::synth {

namespace {

// Drillis & Contini segment fractions of stature H (see body.h).
constexpr double kHipJointHeight = 0.530;  // greater trochanter
constexpr double kKneeHeight = 0.285;
constexpr double kAnkleHeight = 0.039;
constexpr double kFootLength = 0.152;
constexpr double kShoulderHeight = 0.818;
constexpr double kShoulderWidth = 0.259;   // biacromial
constexpr double kUpperArm = 0.186;
constexpr double kForearm = 0.146;
constexpr double kHand = 0.108;
constexpr double kChinHeight = 0.870;
constexpr double kHeadTop = 1.0;
// Hip joint centres sit about 0.1 H apart (about half the bi-iliac width 0.191 H).
constexpr double kHipHalfWidth = 0.05;
// A mocap "Hips" joint sits a little above the hip joint centres, inside the pelvis.
constexpr double kPelvisAboveHip = 0.02;
// The chest joint (top of the thoracic spine, where neck and clavicles branch)
// sits about a tenth of stature below the shoulder joints.
constexpr double kChestBelowShoulder = 0.098;
// Clavicles start beside the sternum, 0.02 H off the midline, 0.02 H below the shoulders.
constexpr double kClavicleInset = 0.02;

Joint& AddJoint(Skeleton* s, std::string name, int parent, double x, double y, double z) {
  Joint j;
  j.name = std::move(name);
  j.parent = parent;
  j.offset = {x, y, z};
  j.channels = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  s->joints.push_back(std::move(j));
  return s->joints.back();
}

void SetEndSite(Skeleton* s, int joint, double x, double y, double z) {
  s->joints[static_cast<size_t>(joint)].end_site = std::array<double, 3>{x, y, z};
}

void AddArm(Skeleton* s, const BodyDims& d, int side, double chest_height) {
  const double h = d.stature;
  const double x = SideSign(side);
  const std::string prefix = side == kLeft ? "Left" : "Right";
  const double clavicle_height = d.shoulder_height - kClavicleInset * h;
  AddJoint(s, prefix + "Shoulder", kChest, x * kClavicleInset * h,
           clavicle_height - chest_height, 0);
  AddJoint(s, prefix + "Arm", ClavicleOf(side), x * (d.shoulder_half_width - kClavicleInset * h),
           d.shoulder_height - clavicle_height, 0);
  AddJoint(s, prefix + "ForeArm", UpperArmOf(side), 0, -d.upper_arm, 0);
  AddJoint(s, prefix + "Hand", ForeArmOf(side), 0, -d.forearm, 0);
  SetEndSite(s, HandOf(side), 0, -d.hand, 0);
}

void AddLeg(Skeleton* s, const BodyDims& d, int side) {
  const double x = SideSign(side);
  const std::string prefix = side == kLeft ? "Left" : "Right";
  const int thigh = ThighOf(side);
  AddJoint(s, prefix + "UpLeg", kHips, x * d.hip_half_width, -d.pelvis_above_hip, 0);
  AddJoint(s, prefix + "Leg", thigh, 0, -d.thigh, 0);
  AddJoint(s, prefix + "Foot", thigh + 1, 0, -d.shin, 0);
  AddJoint(s, prefix + "Toe", thigh + 2, 0, d.ball_height - d.ankle_height, d.ball_forward);
  // Toe tip: the remaining quarter of the foot length, on the ground.
  SetEndSite(s, thigh + 3, 0, -d.ball_height, 0.25 * kFootLength * d.stature);
}

}  // namespace

BodyDims DrawBody(Rng* rng) {
  BodyDims d;
  const double h = rng->Uniform(150, 195);
  const double leg_scale = rng->Uniform(0.95, 1.05);
  const double arm_scale = rng->Uniform(0.95, 1.05);
  const double width_scale = rng->Uniform(0.95, 1.05);
  d.stature = h;
  d.thigh = (kHipJointHeight - kKneeHeight) * h * leg_scale;
  d.shin = (kKneeHeight - kAnkleHeight) * h * leg_scale;
  d.ankle_height = kAnkleHeight * h;
  // The ball of the foot is about 3/4 of the foot length from the heel and
  // the ankle about 1/4, so it lies half a foot length ahead of the ankle.
  d.ball_forward = 0.5 * kFootLength * h;
  d.ball_height = 0.01 * h;
  d.hip_half_width = kHipHalfWidth * h * width_scale;
  d.pelvis_above_hip = kPelvisAboveHip * h;
  // The shoulder joint centre lies about 0.01 H inside the acromion.
  d.shoulder_half_width = (kShoulderWidth / 2 - 0.01) * h * width_scale;
  // The trunk keeps its proportions; longer legs raise it.
  d.shoulder_height = kShoulderHeight * h + (d.leg() - (kHipJointHeight - kAnkleHeight) * h);
  d.upper_arm = kUpperArm * h * arm_scale;
  d.forearm = kForearm * h * arm_scale;
  d.hand = kHand * h * arm_scale;
  return d;
}

Skeleton BuildSkeleton(const BodyDims& d) {
  const double h = d.stature;
  const double hips_height = d.standing_root_height();
  const double chest_height = d.shoulder_height - kChestBelowShoulder * h;
  const double neck_height = d.shoulder_height + 0.012 * h;
  const double head_height = neck_height + (kChinHeight - kShoulderHeight) * h * 0.5;
  // Spine joint a little under halfway up the trunk; the slight back/forward
  // offsets give the lumbar and thoracic curves.
  const double spine_height = hips_height + 0.45 * (chest_height - hips_height);
  Skeleton s;
  s.joints.reserve(kJointCount);
  Joint& root = AddJoint(&s, "Hips", -1, 0, 0, 0);
  root.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                   Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  AddJoint(&s, "Spine", kHips, 0, spine_height - hips_height, -0.005 * h);
  AddJoint(&s, "Chest", kSpine, 0, chest_height - spine_height, 0.005 * h);
  AddJoint(&s, "Neck", kChest, 0, neck_height - chest_height, 0);
  AddJoint(&s, "Head", kNeck, 0, head_height - neck_height, 0.01 * h);
  const double leg_shift = d.shoulder_height - kShoulderHeight * h;
  SetEndSite(&s, kHead, 0, kHeadTop * h + leg_shift - head_height, 0.005 * h);
  AddArm(&s, d, kLeft, chest_height);
  AddArm(&s, d, kRight, chest_height);
  AddLeg(&s, d, kLeft);
  AddLeg(&s, d, kRight);
  // Exporters write offsets with a few decimals; 1e-4 cm is far below any
  // measurement of a bone.
  auto round = [](double v) { return std::nearbyint(v * 1e4) / 1e4; };
  for (Joint& j : s.joints) {
    for (double& v : j.offset) v = round(v);
    if (j.end_site)
      for (double& v : *j.end_site) v = round(v);
  }
  return s;
}

}  // namespace motiondb::synth
