#include "tools/synth/rig_variant.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <span>

#include <Eigen/Geometry>

#include "engine/core/rotation.h"
#include "tools/synth/body.h"
#include "tools/synth/random.h"

namespace motiondb::synth {

namespace {

// A convention's spelling of the performer's joints and of the helpers.
struct Scheme {
  std::string_view name;
  std::string_view prefix;                 // before every name
  std::array<std::string_view, 5> center;  // hips, spine, chest, neck, head
  // Per side: clavicle, upper arm, forearm, hand, thigh, shin, foot, toe.
  std::array<std::string_view, 8> limb;
  std::string_view left, right;            // side markers
  bool side_after = false;                 // the marker follows the stem
  std::string_view root;                   // a joint above the pelvis (whole name), or empty
  std::array<std::string_view, 4> twist;   // upper arm, forearm, thigh, shin helpers
  std::array<std::string_view, 5> finger;  // stems, numbered 1-3
};

constexpr Scheme kSchemes[kNamingSchemeCount] = {
    {"standard", "", {"Hips", "Spine", "Chest", "Neck", "Head"},
     {"Shoulder", "Arm", "ForeArm", "Hand", "UpLeg", "Leg", "Foot", "Toe"}, "Left", "Right", false, "",
     {"ArmTwist", "ForeArmTwist", "UpLegTwist", "LegTwist"},
     {"HandThumb", "HandIndex", "HandMiddle", "HandRing", "HandPinky"}},
    {"mixamo", "mixamorig:", {"Hips", "Spine", "Spine1", "Neck", "Head"},
     {"Shoulder", "Arm", "ForeArm", "Hand", "UpLeg", "Leg", "Foot", "ToeBase"}, "Left", "Right", false, "",
     {"ArmRoll", "ForeArmRoll", "UpLegRoll", "LegRoll"},
     {"HandThumb", "HandIndex", "HandMiddle", "HandRing", "HandPinky"}},
    {"cc", "CC_Base_", {"Hip", "Waist", "Spine02", "NeckTwist01", "Head"},
     {"Clavicle", "Upperarm", "Forearm", "Hand", "Thigh", "Calf", "Foot", "ToeBase"}, "L_", "R_", false,
     "CC_Base_BoneRoot", {"UpperarmTwist01", "ForearmTwist01", "ThighTwist01", "CalfTwist01"},
     {"Thumb", "Index", "Mid", "Ring", "Pinky"}},
    {"biped", "Bip01 ", {"Pelvis", "Spine", "Spine1", "Neck", "Head"},
     {"Clavicle", "UpperArm", "Forearm", "Hand", "Thigh", "Calf", "Foot", "Toe0"}, "L ", "R ", false, "Bip01",
     {"UpArmTwist", "ForeTwist", "ThighTwist", "CalfTwist"}, {"Finger0", "Finger1", "Finger2", "Finger3", "Finger4"}},
    {"blender", "", {"spine", "spine.001", "spine.003", "spine.004", "spine.006"},
     {"shoulder", "upper_arm", "forearm", "hand", "thigh", "shin", "foot", "toe"}, ".L", ".R", true, "",
     {"upper_arm_twist", "forearm_twist", "thigh_twist", "shin_twist"},
     {"thumb.0", "f_index.0", "f_middle.0", "f_ring.0", "f_pinky.0"}},
    {"unreal", "", {"pelvis", "spine_01", "spine_03", "neck_01", "head"},
     {"clavicle", "upperarm", "lowerarm", "hand", "thigh", "calf", "foot", "ball"}, "_l", "_r", true, "root",
     {"upperarm_twist_01", "lowerarm_twist_01", "thigh_twist_01", "calf_twist_01"},
     {"thumb_0", "index_0", "middle_0", "ring_0", "pinky_0"}},
    {"anatomical", "", {"Pelvis", "Spine", "Chest", "Neck", "Head"},
     {"Clavicle", "Shoulder", "Elbow", "Wrist", "Hip", "Knee", "Ankle", "Toe"}, "L_", "R_", false, "Root",
     {"ShoulderTwist", "ElbowTwist", "HipTwist", "KneeTwist"}, {"Thumb", "Index", "Middle", "Ring", "Pinky"}},
    {"anonymous", "", {}, {}, "", "", false, "Root", {}, {}},
};

constexpr std::string_view kRestFramesNames[kRestFramesCount] = {"identity", "along-x", "along-y", "random"};

const Scheme& SchemeOf(NamingScheme s) { return kSchemes[static_cast<int>(s) % kNamingSchemeCount]; }

std::string Sided(const Scheme& s, int side, std::string_view stem) {
  const std::string_view marker = side == kLeft ? s.left : s.right;
  std::string out(s.prefix);
  if (s.side_after) (out += stem) += marker;
  else (out += marker) += stem;
  return out;
}

// Where each joint of the performer's skeleton sits on the limb table:
// (side, index into Scheme::limb), or side -1 for the five centre joints.
std::pair<int, int> LimbSlot(int joint) {
  static constexpr int kArm[4] = {kLeftShoulder, kLeftArm, kLeftForeArm, kLeftHand};
  static constexpr int kLeg[4] = {kLeftUpLeg, kLeftLeg, kLeftFoot, kLeftToe};
  for (int side = 0; side < 2; ++side)
    for (int k = 0; k < 4; ++k) {
      const int arm = side == kLeft ? kArm[k] : kArm[k] + (kRightShoulder - kLeftShoulder);
      const int leg = side == kLeft ? kLeg[k] : kLeg[k] + (kRightUpLeg - kLeftUpLeg);
      if (joint == arm) return {side, k};
      if (joint == leg) return {side, 4 + k};
    }
  return {-1, joint};
}

// One joint of the variant before its rest frames are rotated.
struct Node {
  std::string name;
  int parent = -1;             // index into the node list
  int source = -1;             // the performer's joint it copies, or -1 for a helper
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> end_site;
  std::vector<int> children;
};

Eigen::Vector3d Vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
std::array<double, 3> Arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
// Rotated offsets, to a millionth of the length unit as exporters print them
// (rotating (0, 10, 0) would otherwise leave residues like 5e-15 in the file).
std::array<double, 3> Rounded(const Eigen::Vector3d& v) {
  auto r = [](double x) { return std::nearbyint(x * 1e6) / 1e6; };
  return {r(v.x()), r(v.y()), r(v.z())};
}

// The variant's joints, helpers included, with `skeleton`'s geometry (the
// performer's; helpers placed on its bones). Node 0 is the root.
std::vector<Node> Layout(const Skeleton& skeleton, const RigVariant& v) {
  const Scheme& s = SchemeOf(v.naming);
  std::vector<Node> nodes;
  auto add = [&](Node n) {
    if (n.parent >= 0) nodes[static_cast<size_t>(n.parent)].children.push_back(static_cast<int>(nodes.size()));
    nodes.push_back(std::move(n));
    return static_cast<int>(nodes.size() - 1);
  };
  const bool root_above = v.helpers && !s.root.empty();
  if (root_above) {
    Node root;
    root.name = std::string(s.root);
    add(std::move(root));
  }
  std::vector<int> node_of(skeleton.joints.size(), -1);
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    const Joint& joint = skeleton.joints[j];
    Node n;
    const auto [side, slot] = LimbSlot(static_cast<int>(j));
    n.name = side < 0 ? std::string(s.prefix) + std::string(s.center[static_cast<size_t>(slot)])
                      : Sided(s, side, s.limb[static_cast<size_t>(slot)]);
    n.parent = joint.parent < 0 ? (root_above ? 0 : -1) : node_of[static_cast<size_t>(joint.parent)];
    n.source = static_cast<int>(j);
    n.offset = Vec(joint.offset);
    if (joint.end_site) n.end_site = Vec(*joint.end_site);
    node_of[j] = add(std::move(n));
  }
  if (!v.helpers) return nodes;
  for (int side = 0; side < 2; ++side) {
    // Twist helpers halfway down the upper arm, forearm, thigh and shin.
    const int limbs[4] = {UpperArmOf(side), ForeArmOf(side), ThighOf(side), ThighOf(side) + 1};
    for (int k = 0; k < 4; ++k) {
      Node t;
      t.name = Sided(s, side, s.twist[static_cast<size_t>(k)]);
      t.parent = node_of[static_cast<size_t>(limbs[k])];
      t.offset = 0.5 * Vec(skeleton.joints[static_cast<size_t>(limbs[k] + 1)].offset);
      add(std::move(t));
    }
    // Fingers: their bases spread evenly across the hand's axis, so the
    // hand's direction (the centroid of the joints below the wrist) is kept.
    Node& hand = nodes[static_cast<size_t>(node_of[static_cast<size_t>(HandOf(side))])];
    const Eigen::Vector3d tip = hand.end_site.value_or(Eigen::Vector3d(0, -1, 0));
    hand.end_site.reset();
    const double len = tip.norm();
    const Eigen::Vector3d axis = tip / len;
    Eigen::Vector3d across = axis.cross(Eigen::Vector3d::UnitX());
    if (across.norm() < 1e-6) across = Eigen::Vector3d::UnitZ();
    across.normalize();
    for (int f = 0; f < 5; ++f) {
      int parent = node_of[static_cast<size_t>(HandOf(side))];
      const double lengths[3] = {0.45, 0.25, 0.18};
      for (int k = 0; k < 3; ++k) {
        Node bone;
        bone.name = Sided(s, side, std::string(s.finger[static_cast<size_t>(f)]) + std::to_string(k + 1));
        bone.parent = parent;
        bone.offset = lengths[k] * len * axis;
        if (k == 0) bone.offset += (f - 2) * 0.06 * len * across;
        if (k == 2) bone.end_site = 0.12 * len * axis;
        parent = add(std::move(bone));
      }
    }
  }
  return nodes;
}

// Depth-first order of the nodes (a BVH file's order, so that writing the
// variant and reading it back keeps every joint's index).
std::vector<int> DepthFirst(const std::vector<Node>& nodes) {
  std::vector<int> order, stack = {0};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    order.push_back(n);
    const auto& kids = nodes[static_cast<size_t>(n)].children;
    for (auto c = kids.rbegin(); c != kids.rend(); ++c) stack.push_back(*c);
  }
  return order;
}

Status CheckPerformer(const Motion& m) {
  const Skeleton reference = BuildSkeleton(BodyDims{});
  const Skeleton& s = m.skeleton;
  bool same = s.joints.size() == reference.joints.size();
  for (size_t j = 0; same && j < s.joints.size(); ++j)
    same = s.joints[j].name == reference.joints[j].name && s.joints[j].parent == reference.joints[j].parent &&
           s.joints[j].channels == reference.joints[j].channels;
  if (!same) return Status::InvalidArgument("rig variants start from the synthetic performer's skeleton");
  if (m.values.size() != static_cast<size_t>(m.frame_count) * s.channel_count())
    return Status::InvalidArgument("motion values do not fit its skeleton");
  return Status::OK();
}

// A uniformly distributed rotation (Shoemake's method) from the stream `j`.
Eigen::Quaterniond RandomRotation(uint64_t seed, uint64_t j) {
  Rng rng(seed, j);
  const double u1 = rng.Unit(), u2 = 2 * std::numbers::pi * rng.Unit(), u3 = 2 * std::numbers::pi * rng.Unit();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3));
}

// Q_j: the new frame of joint j in its old one.
std::vector<Eigen::Quaterniond> RestRotations(const Skeleton& s, RestFrames frames, uint64_t seed) {
  const size_t n = s.joints.size();
  std::vector<Eigen::Quaterniond> q(n, Eigen::Quaterniond::Identity());
  if (frames == RestFrames::kIdentity) return q;
  if (frames == RestFrames::kRandom) {
    for (size_t j = 0; j < n; ++j) q[j] = RandomRotation(seed, j);
    return q;
  }
  // The bone a joint moves: to its farthest child, else to its end site.
  std::vector<Eigen::Vector3d> bone(n, Eigen::Vector3d::Zero());
  for (size_t j = 0; j < n; ++j)
    if (s.joints[j].end_site) bone[j] = Vec(*s.joints[j].end_site);
  for (size_t c = 1; c < n; ++c) {
    const size_t p = static_cast<size_t>(s.joints[c].parent);
    const Eigen::Vector3d o = Vec(s.joints[c].offset);
    if (o.norm() > bone[p].norm()) bone[p] = o;
  }
  const Eigen::Vector3d along = frames == RestFrames::kBoneAlongX ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  for (size_t j = 0; j < n; ++j)
    if (bone[j].norm() > 0) q[j] = Eigen::Quaterniond::FromTwoVectors(along, bone[j]);
  return q;
}

bool HasPosition(const Joint& j) {
  for (Channel c : j.channels)
    if (!IsRotation(c)) return true;
  return false;
}

}  // namespace

std::string_view NamingSchemeName(NamingScheme s) { return SchemeOf(s).name; }
std::string_view RestFramesName(RestFrames r) { return kRestFramesNames[static_cast<int>(r) % kRestFramesCount]; }

bool ParseNamingScheme(std::string_view name, NamingScheme* out) {
  for (int i = 0; i < kNamingSchemeCount; ++i)
    if (kSchemes[i].name == name) return *out = static_cast<NamingScheme>(i), true;
  return false;
}

bool ParseRestFrames(std::string_view name, RestFrames* out) {
  for (int i = 0; i < kRestFramesCount; ++i)
    if (kRestFramesNames[i] == name) return *out = static_cast<RestFrames>(i), true;
  return false;
}

std::string VariantName(const RigVariant& v) {
  std::string out = std::string(NamingSchemeName(v.naming)) + "/" + std::string(RestFramesName(v.rest_frames));
  if (v.helpers) out += "+helpers";
  if (v.scale != 1.0) {
    char scale[32];
    std::snprintf(scale, sizeof scale, "*%g", v.scale);
    out += scale;
  }
  return out;
}

RigVariant MixedVariant(uint64_t index) {
  static constexpr double kUnits[3] = {1.0, 0.01, 1 / 2.54};
  RigVariant v;
  v.naming = static_cast<NamingScheme>(index % kNamingSchemeCount);
  v.rest_frames = static_cast<RestFrames>(index / kNamingSchemeCount % kRestFramesCount);
  v.helpers = index % 2 == 1;
  v.scale = kUnits[index % 3];
  v.seed = index;
  return v;
}

std::vector<int> PerformerJoints(const RigVariant& variant) {
  const std::vector<Node> nodes = Layout(BuildSkeleton(BodyDims{}), variant);
  const std::vector<int> order = DepthFirst(nodes);
  std::vector<int> out(kJointCount, -1);
  for (size_t i = 0; i < order.size(); ++i)
    if (int src = nodes[static_cast<size_t>(order[i])].source; src >= 0)
      out[static_cast<size_t>(src)] = static_cast<int>(i);
  return out;
}

Status ToRig(const Motion& motion, const RigVariant& variant, Motion* out) {
  MOTIONDB_RETURN_IF_ERROR(CheckPerformer(motion));
  if (!(variant.scale > 0 && variant.scale <= 1000))
    return Status::InvalidArgument("a rig variant's scale must be in (0, 1000]");
  const std::vector<Node> nodes = Layout(motion.skeleton, variant);
  const std::vector<int> order = DepthFirst(nodes);
  std::vector<int> index_of(nodes.size());
  for (size_t i = 0; i < order.size(); ++i) index_of[static_cast<size_t>(order[i])] = static_cast<int>(i);

  // The performer on the variant's joints, in its own (identity) rest frames.
  Motion mid;
  mid.source = SourceFormat::kBvh;
  mid.frame_time = motion.frame_time;
  mid.frame_count = motion.frame_count;
  const double k = variant.scale;
  for (size_t i = 0; i < order.size(); ++i) {
    const Node& n = nodes[static_cast<size_t>(order[i])];
    Joint j;
    j.name = n.name;
    if (variant.naming == NamingScheme::kAnonymous) {
      char name[24];
      std::snprintf(name, sizeof name, "j%zu", i);
      j.name = name;
    }
    j.parent = n.parent < 0 ? -1 : index_of[static_cast<size_t>(n.parent)];
    j.offset = Arr(k * n.offset);
    if (n.end_site) j.end_site = Arr(k * *n.end_site);
    if (n.source >= 0) j.channels = motion.skeleton.joints[static_cast<size_t>(n.source)].channels;
    mid.skeleton.joints.push_back(std::move(j));
  }
  mid.values.reserve(static_cast<size_t>(mid.frame_count) * mid.channel_count());
  for (uint32_t f = 0; f < motion.frame_count; ++f) {
    const std::span<const float> frame = motion.frame(f);
    for (int i : order) {
      const int src = nodes[static_cast<size_t>(i)].source;
      if (src < 0) continue;
      const Joint& joint = motion.skeleton.joints[static_cast<size_t>(src)];
      const size_t at = motion.skeleton.channel_offset(static_cast<size_t>(src));
      for (size_t c = 0; c < joint.channels.size(); ++c)
        mid.values.push_back(IsRotation(joint.channels[c]) ? frame[at + c] : static_cast<float>(k * frame[at + c]));
    }
  }
  // The performer's own frames keep its values bit for bit.
  if (variant.rest_frames == RestFrames::kIdentity) return *out = std::move(mid), Status::OK();
  return WithRestFrames(mid, variant.rest_frames, variant.seed, out);
}

Status WithRestFrames(const Motion& motion, RestFrames frames, uint64_t seed, Motion* out) {
  const Skeleton& s = motion.skeleton;
  const size_t n = s.joints.size();
  if (motion.values.size() != static_cast<size_t>(motion.frame_count) * s.channel_count())
    return Status::InvalidArgument("motion values do not fit its skeleton");
  for (size_t j = 0; j < n; ++j)
    if (j == 0 ? s.joints[j].parent != -1 : (s.joints[j].parent < 0 || static_cast<size_t>(s.joints[j].parent) >= j))
      return Status::InvalidArgument("joint '" + s.joints[j].name + "' has an invalid parent");
  const std::vector<Eigen::Quaterniond> q = RestRotations(s, frames, seed);
  auto parent_q = [&](size_t j) {
    return s.joints[j].parent < 0 ? Eigen::Quaterniond::Identity() : q[static_cast<size_t>(s.joints[j].parent)];
  };

  Motion m;
  m.source = SourceFormat::kBvh;
  m.frame_time = motion.frame_time;
  m.frame_count = motion.frame_count;
  m.skeleton.name = s.name;
  m.skeleton.length_unit = s.length_unit;
  for (size_t j = 0; j < n; ++j) {
    const Joint& src = s.joints[j];
    Joint joint;
    joint.name = src.name;
    joint.parent = src.parent;
    joint.offset = Rounded(parent_q(j).conjugate() * Vec(src.offset));
    if (src.end_site) joint.end_site = Rounded(q[j].conjugate() * Vec(*src.end_site));
    if (HasPosition(src)) joint.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
    for (Channel c : {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation}) joint.channels.push_back(c);
    m.skeleton.joints.push_back(std::move(joint));
  }
  m.values.reserve(static_cast<size_t>(m.frame_count) * m.channel_count());
  for (uint32_t f = 0; f < motion.frame_count; ++f) {
    const float* ch = motion.frame(f).data();
    for (size_t j = 0; j < n; ++j) {
      const Joint& src = s.joints[j];
      const Eigen::Quaterniond up = parent_q(j).conjugate();
      if (HasPosition(src)) {
        const Eigen::Vector3d t = up * LocalTranslation(src, ch);
        for (int a = 0; a < 3; ++a) m.values.push_back(static_cast<float>(t[a]));
      }
      const std::array<double, 3> e = EulerZxyDegrees(up * LocalRotation(s, src, ch) * q[j]);
      for (int a : {2, 0, 1}) m.values.push_back(static_cast<float>(e[static_cast<size_t>(a)]));
      ch += src.channels.size();
    }
  }
  *out = std::move(m);
  return Status::OK();
}

}  // namespace motiondb::synth
