// The topology mapper: for conventions no table knows. It finds the body's
// two junctions by structure — the pelvis, where the legs leave, and the
// chest, where the arms and the neck leave — follows each limb down its
// longest chain, and places the landmarks on each chain by name cues where the
// names have them and by bone lengths where they do not. Which chest branch is
// the neck, and which limb is the left one, come from the names where they
// say it, else from the geometry of standing poses: the rest pose when it is
// one, else the capture's frames that are (rig.h). A rig that has no standing
// pose and whose names do not make the body clear is refused: that is what
// tells a quadruped from a person.
//
// Thresholds are fractions of the body's size (Rig::scale, the longest chain
// from the first branching joint, i.e. roughly pelvis to fingertip, 0.8 of the
// body height), taken from human proportions (Drillis & Contini segment
// lengths as fractions of height H: thigh 0.245, shank 0.246, upper arm 0.186,
// forearm 0.146, hand 0.108, neck with head joint at the skull base >= 0.05).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

#include "engine/body/landmark_set.h"

namespace motiondb::body {

namespace {

// A leg (~0.6 of scale) or the spine-to-fingertip chain (~1.0) is always more
// than a fifth of the scale; toes, fingers, tails stubs and skirt bones
// (<= 0.15) are less.
constexpr double kLimbFraction = 0.2;
// The shortest human branch at the chest is the neck of a rig whose head joint
// sits at the skull base with no end site (>= 0.05 H, about 0.06 of scale);
// anything under 2 % of the scale (~3 cm) is a helper stub, not a neck.
constexpr double kBranchFraction = 0.02;
// In any rest pose (T, A or standing), and in the standing and walking frames
// of a capture, a leg hangs within 60 degrees of straight down from the hip
// (the pelvis->chest axis reversed); a quadruped's hind legs are
// perpendicular to its spine, so this tells the two apart.
const double kLegDownCosine = std::cos(60.0 * 3.14159265358979323846 / 180.0);
// A standing leg is straight: its hip-ankle distance is at least this share
// of its bones' lengths, i.e. the knee is bent by less than ~74 degrees for
// equal thigh and shin (a walk's swing knee peaks at 60-70). A crouch, a
// sitting frame, or a zero frame whose rest frames fold the leg falls below.
constexpr double kStraightLegFraction = 0.8;

using Words = std::initializer_list<std::string_view>;

enum class Role { kNone, kUpper, kMiddle, kDistal, kEnd };

bool In(std::string_view base, Words words) {
  return std::find(words.begin(), words.end(), base) != words.end();
}

Role LegRole(std::string_view b) {
  if (In(b, {"upleg", "upperleg", "thigh", "femur", "hip", "thighbend", "legupper"})) return Role::kUpper;
  if (In(b, {"leg", "lowerleg", "shin", "knee", "calf", "tibia", "shank", "leglower", "crus"}))
    return Role::kMiddle;
  if (In(b, {"foot", "ankle", "tarsal"})) return Role::kDistal;
  if (In(b, {"toe", "toes", "toebase", "ball", "foottoe"})) return Role::kEnd;
  return Role::kNone;
}

Role ArmRole(std::string_view b) {
  if (In(b, {"upperarm", "arm", "humerus", "shldr", "shldrbend", "armupper"})) return Role::kUpper;
  if (In(b, {"forearm", "elbow", "lowerarm", "radius", "ulna", "armlower", "forearmbend"}))
    return Role::kMiddle;
  if (In(b, {"wrist", "hand", "carpus"})) return Role::kDistal;
  return Role::kNone;
}

// A place on a limb: consecutive coincident joints collapse into one point.
struct Point {
  int joint;  // the representative joint (a cued one if any, else the first)
  Role role = Role::kNone;
};

std::vector<int> BodyChildren(const Rig& rig, int j, double min_length) {
  std::vector<int> out;
  for (int c : rig.children[static_cast<size_t>(j)])
    if (!rig.excluded[static_cast<size_t>(c)] && rig.BranchLength(c) >= min_length) out.push_back(c);
  return out;
}

// The child that leads down the longest chain, or -1.
int HeavyChild(const Rig& rig, int j) {
  int best = -1;
  for (int c : rig.children[static_cast<size_t>(j)]) {
    if (rig.excluded[static_cast<size_t>(c)]) continue;
    if (best < 0 || rig.BranchLength(c) > rig.BranchLength(best)) best = c;
  }
  return best;
}

// Walks down the longest chain from `j` to the first joint where two limbs and
// at least one more branch leave: the chest. -1 when the chain never splits so.
int FindChest(const Rig& rig, int j) {
  for (; j >= 0; j = HeavyChild(rig, j)) {
    size_t limbs = BodyChildren(rig, j, kLimbFraction * rig.scale).size();
    size_t branches = BodyChildren(rig, j, kBranchFraction * rig.scale).size();
    if (limbs >= 2 && branches >= 3) return j;
  }
  return -1;
}

struct Junctions {
  int pelvis = -1, chest = -1;
  int legs[2] = {-1, -1};  // first joint of each leg branch
};

// Two longest of `branches`, into out[0..1]; false if fewer than two.
bool TwoLongest(const Rig& rig, std::vector<int> branches, int out[2]) {
  if (branches.size() < 2) return false;
  std::stable_sort(branches.begin(), branches.end(),
                   [&](int a, int b) { return rig.BranchLength(a) > rig.BranchLength(b); });
  out[0] = branches[0];
  out[1] = branches[1];
  return true;
}

Status FindJunctions(const Rig& rig, Junctions* out) {
  const double limb = kLimbFraction * rig.scale;
  int j = 0;
  std::vector<int> kids = BodyChildren(rig, j, limb);
  while (kids.size() == 1) kids = BodyChildren(rig, j = kids[0], limb);
  if (kids.empty()) return Status::InvalidArgument("no branching joint (a chain, not a body)");
  int spine = -1;
  for (int c : kids) {
    int chest = FindChest(rig, c);
    if (chest >= 0 && (spine < 0 || rig.BranchLength(c) > rig.BranchLength(spine))) {
      spine = c;
      out->chest = chest;
    }
  }
  if (spine < 0) return Status::InvalidArgument("no chest (no joint where two arms and a neck branch)");
  std::erase(kids, spine);
  out->pelvis = j;
  if (kids.size() == 1) {
    // Legs hang off their own pelvis joint beside the spine (DAZ, Character
    // Creator: hip -> pelvis -> thighs, hip -> abdomen).
    int k = kids[0];
    std::vector<int> below = BodyChildren(rig, k, limb);
    while (below.size() == 1) below = BodyChildren(rig, k = below[0], limb);
    out->pelvis = k;
    kids = below;
  }
  if (!TwoLongest(rig, kids, out->legs)) return Status::InvalidArgument("no pair of legs at the hips");
  return Status::OK();
}

std::vector<int> MainChain(const Rig& rig, int first) {
  std::vector<int> chain;
  for (int j = first; j >= 0; j = HeavyChild(rig, j)) chain.push_back(j);
  return chain;
}

// Points of a limb: [0] is the junction; helpers are skipped, coincident
// joints merged, and a point's role is its first cued joint's.
std::vector<Point> LimbPoints(const Rig& rig, int junction, const std::vector<int>& chain,
                              Role (*role_of)(std::string_view)) {
  std::vector<Point> points = {{junction, Role::kNone}};
  int last = junction;
  for (int j : chain) {
    if (!rig.IsCandidate(j)) continue;
    Role r = role_of(rig.names[static_cast<size_t>(j)].base);
    if (rig.Coincident(j, last)) {
      Point& p = points.back();
      if (points.size() > 1 && p.role == Role::kNone && r != Role::kNone) p = {j, r};
      continue;
    }
    points.push_back({j, r});
    last = j;
  }
  return points;
}

// Along the bones, so helpers skipped between two points still count.
double Span(const Rig& rig, const std::vector<Point>& p, size_t a, size_t b) {
  return rig.TreeDistance(p[a].joint, p[b].joint);
}

size_t FirstWithRole(const std::vector<Point>& p, Role r, size_t from) {
  for (size_t i = from; i < p.size(); ++i)
    if (p[i].role == r) return i;
  return p.size();
}

// Picks the upper/middle/distal points (shoulder-elbow-wrist, hip-knee-ankle)
// and the one after (toe). Names decide where they speak; otherwise the middle
// joint is the one between the two longest adjacent bones, since the upper and
// lower long bones of a limb are its two longest segments.
bool LabelLimb(const Rig& rig, const std::vector<Point>& p, int out[4]) {
  const size_t n = p.size();
  if (n < 4) return false;
  size_t mid = FirstWithRole(p, Role::kMiddle, 2);
  if (mid >= n - 1) {
    size_t up = FirstWithRole(p, Role::kUpper, 1);
    size_t dist = FirstWithRole(p, Role::kDistal, 3);
    if (up + 2 < n) mid = up + 1;
    else if (dist < n) mid = dist - 1;
    else {
      double best = -1;
      for (size_t i = 2; i + 1 < n; ++i) {
        double len = Span(rig, p, i - 1, i) + Span(rig, p, i, i + 1);
        if (len > best) best = len, mid = i;
      }
    }
  }
  size_t up = FirstWithRole(p, Role::kUpper, 1);
  if (up >= mid) up = mid - 1;
  size_t dist = FirstWithRole(p, Role::kDistal, mid + 1);
  if (dist >= n) dist = mid + 1;
  if (dist >= n) return false;
  out[0] = p[up].joint;
  out[1] = p[mid].joint;
  out[2] = p[dist].joint;
  out[3] = dist + 1 < n ? p[dist + 1].joint : -1;
  return true;
}

Side NamedSide(const Rig& rig, const std::vector<int>& chain) {
  int votes = 0;
  for (int j : chain) {
    Side s = rig.names[static_cast<size_t>(j)].side;
    votes += s == Side::kLeft ? 1 : s == Side::kRight ? -1 : 0;
  }
  return votes > 0 ? Side::kLeft : votes < 0 ? Side::kRight : Side::kNone;
}

// Whether the names tell which of chains A and B is the left one: true when A
// is, false when B is, nullopt when they do not say.
std::optional<bool> NamedLeft(const Rig& rig, const std::vector<int>& a, const std::vector<int>& b) {
  Side sa = NamedSide(rig, a), sb = NamedSide(rig, b);
  if (sa != sb && (sa == Side::kLeft || sb == Side::kRight)) return true;
  if (sa != sb && (sa == Side::kRight || sb == Side::kLeft)) return false;
  return std::nullopt;
}

bool NamesHead(std::string_view base) {
  return base == "head" || base == "skull" || base.starts_with("neck") || base.ends_with("neck");
}

// The one chest branch whose chain names a head or neck joint, or -1.
int NamedNeckBranch(const Rig& rig, const std::vector<int>& branches) {
  int found = -1;
  for (int c : branches)
    for (int j : MainChain(rig, c)) {
      if (!NamesHead(rig.names[static_cast<size_t>(j)].base)) continue;
      if (found >= 0) return -1;
      found = c;
      break;
    }
  return found;
}

// Names make the body clear when each limb's side is named and its knee or
// elbow and its ankle or wrist are named as such: no pose is then needed to
// tell a person from a quadruped, or left from right.
bool NamesSayBody(const Rig& rig, const std::vector<int> (&leg_chain)[2], const int (&legs)[2][4],
                  const std::vector<int> (&arm_chain)[2], const int (&arms)[2][4]) {
  auto role = [&](Role (*of)(std::string_view), int j) { return of(rig.names[static_cast<size_t>(j)].base); };
  for (int i = 0; i < 2; ++i)
    if (role(LegRole, legs[i][1]) != Role::kMiddle || role(LegRole, legs[i][2]) != Role::kDistal ||
        role(ArmRole, arms[i][1]) != Role::kMiddle || role(ArmRole, arms[i][2]) != Role::kDistal)
      return false;
  return NamedLeft(rig, leg_chain[0], leg_chain[1]) && NamedLeft(rig, arm_chain[0], arm_chain[1]);
}

using Poses = std::vector<const Pose*>;

Eigen::Vector3d Pos(const Pose& pose, int j) { return pose.position[static_cast<size_t>(j)]; }

// See kLegDownCosine and kStraightLegFraction.
bool IsStanding(const Rig& rig, const Pose& pose, int pelvis, int chest, const int (&legs)[2][4]) {
  Eigen::Vector3d up = Pos(pose, chest) - Pos(pose, pelvis);
  if (!(up.norm() > 0)) return false;
  up.normalize();
  for (const int* leg : legs) {
    const Eigen::Vector3d d = Pos(pose, leg[2]) - Pos(pose, leg[0]);
    if (!(d.norm() >= kStraightLegFraction * rig.TreeDistance(leg[0], leg[2]))) return false;
    if (!(d.dot(up) <= -kLegDownCosine * d.norm())) return false;
  }
  return true;
}

// The poses geometry is read from: the rest pose if it stands, else every
// sampled frame of the capture that does (possibly none).
Poses StandingPoses(const Rig& rig, int pelvis, int chest, const int (&legs)[2][4]) {
  if (IsStanding(rig, rig.rest_pose, pelvis, chest, legs)) return {&rig.rest_pose};
  Poses out;
  for (const Pose& p : rig.frames)
    if (IsStanding(rig, p, pelvis, chest, legs)) out.push_back(&p);
  return out;
}

// How far a chest branch rises toward the head, summed over the poses: the
// cosine between chest -> the end of its chain and pelvis -> chest.
double Rise(const Rig& rig, const Poses& poses, int pelvis, int chest, int branch) {
  const int end = MainChain(rig, branch).back();
  double sum = 0;
  for (const Pose* p : poses) {
    const Eigen::Vector3d up = (Pos(*p, chest) - Pos(*p, pelvis)).normalized();
    const Eigen::Vector3d d = Pos(*p, end) - Pos(*p, chest);
    if (d.norm() > 0) sum += d.dot(up) / d.norm();
  }
  return sum;
}

Eigen::Vector3d Horizontal(const Eigen::Vector3d& v, const Eigen::Vector3d& up) { return v - v.dot(up) * up; }

// The actor's left in `pose`: up (pelvis -> head) x forward, with forward the
// way the feet point (ankle -> toe, or the ankle's end site). A rig with
// neither toes nor foot end sites is taken to face +Z, the BVH convention of
// CMU and Mixamo.
Eigen::Vector3d LeftAxis(const Rig& rig, const Pose& pose, int pelvis, int head, const int (&legs)[2][4]) {
  const Eigen::Vector3d up = (Pos(pose, head) - Pos(pose, pelvis)).normalized();
  Eigen::Vector3d forward = Eigen::Vector3d::Zero();
  for (const int* leg : legs) {
    const int ankle = leg[2], toe = leg[3];
    const Eigen::Vector3d tip = toe >= 0 ? Pos(pose, toe) : EndSitePosition(*rig.skeleton, pose, ankle);
    forward += Horizontal(tip - Pos(pose, ankle), up);
  }
  if (forward.norm() <= rig.coincide_tolerance) forward = Horizontal(Eigen::Vector3d::UnitZ(), up);
  return up.cross(forward).normalized();
}

// True when chain A is the left one of the pair (A, B): by names, else by
// where joint_a lies against joint_b along the actor's left, summed over the
// poses.
bool IsLeft(const Rig& rig, const Poses& poses, const std::vector<Eigen::Vector3d>& lefts,
            const std::vector<int>& a, const std::vector<int>& b, int joint_a, int joint_b, bool* by_pose) {
  if (std::optional<bool> named = NamedLeft(rig, a, b)) return *named;
  *by_pose = true;
  double sum = 0;
  for (size_t i = 0; i < poses.size(); ++i) sum += (Pos(*poses[i], joint_a) - Pos(*poses[i], joint_b)).dot(lefts[i]);
  return sum > 0;
}

}  // namespace

Status MapByTopology(const Rig& rig, LandmarkSet* lm, std::string* how) {
  Junctions jn;
  MOTIONDB_RETURN_IF_ERROR(FindJunctions(rig, &jn));

  int legs[2][4];
  std::vector<int> leg_chain[2];
  for (int i = 0; i < 2; ++i) {
    leg_chain[i] = MainChain(rig, jn.legs[i]);
    if (!LabelLimb(rig, LimbPoints(rig, jn.pelvis, leg_chain[i], LegRole), legs[i]))
      return Status::InvalidArgument("a leg has fewer than three joints below the hips");
  }

  const Poses standing = StandingPoses(rig, jn.pelvis, jn.chest, legs);
  const char* not_biped =
      "the legs do not hang down from the hips in the rest pose or in any frame, and the names do not "
      "say which limb is which (not a biped)";

  // The chest's branches: the neck is the one its names call so, else the
  // one that rises (away from the pelvis); the arms are the two longest others.
  std::vector<int> branches = BodyChildren(rig, jn.chest, kBranchFraction * rig.scale);
  int neck_branch = NamedNeckBranch(rig, branches);
  bool by_pose = neck_branch < 0;  // whether any decision read a pose
  if (neck_branch < 0) {
    if (standing.empty()) return Status::InvalidArgument(not_biped);
    neck_branch = *std::max_element(branches.begin(), branches.end(), [&](int a, int b) {
      return Rise(rig, standing, jn.pelvis, jn.chest, a) < Rise(rig, standing, jn.pelvis, jn.chest, b);
    });
  }
  std::erase(branches, neck_branch);
  int arm_branch[2];
  if (!TwoLongest(rig, branches, arm_branch)) return Status::InvalidArgument("no pair of arms at the chest");
  int arms[2][4];
  std::vector<int> arm_chain[2];
  for (int i = 0; i < 2; ++i) {
    arm_chain[i] = MainChain(rig, arm_branch[i]);
    if (!LabelLimb(rig, LimbPoints(rig, jn.chest, arm_chain[i], ArmRole), arms[i]))
      return Status::InvalidArgument("an arm has fewer than three joints below the chest");
  }

  // The head: the first joint named so on the neck chain, else its last body joint.
  int head = -1;
  for (int j : MainChain(rig, neck_branch)) {
    if (!rig.IsCandidate(j)) continue;
    std::string_view b = rig.names[static_cast<size_t>(j)].base;
    if (b == "head" || b == "skull") { head = j; break; }
    head = j;
  }
  if (head < 0) return Status::InvalidArgument("no head above the chest");
  if (standing.empty() && !NamesSayBody(rig, leg_chain, legs, arm_chain, arms))
    return Status::InvalidArgument(not_biped);

  std::vector<Eigen::Vector3d> lefts;
  for (const Pose* p : standing) lefts.push_back(LeftAxis(rig, *p, jn.pelvis, head, legs));
  int l = IsLeft(rig, standing, lefts, leg_chain[0], leg_chain[1], legs[0][0], legs[1][0], &by_pose) ? 0 : 1;
  using L = Landmark;
  At(*lm, L::kLeftThigh) = legs[l][0], At(*lm, L::kLeftShin) = legs[l][1];
  At(*lm, L::kLeftFoot) = legs[l][2], At(*lm, L::kLeftToe) = legs[l][3];
  At(*lm, L::kRightThigh) = legs[1 - l][0], At(*lm, L::kRightShin) = legs[1 - l][1];
  At(*lm, L::kRightFoot) = legs[1 - l][2], At(*lm, L::kRightToe) = legs[1 - l][3];
  int a = IsLeft(rig, standing, lefts, arm_chain[0], arm_chain[1], arms[0][0], arms[1][0], &by_pose) ? 0 : 1;
  At(*lm, L::kLeftUpperArm) = arms[a][0], At(*lm, L::kLeftForearm) = arms[a][1];
  At(*lm, L::kLeftHand) = arms[a][2];
  At(*lm, L::kRightUpperArm) = arms[1 - a][0], At(*lm, L::kRightForearm) = arms[1 - a][1];
  At(*lm, L::kRightHand) = arms[1 - a][2];
  At(*lm, L::kHead) = head;
  *how = by_pose && standing.front() != &rig.rest_pose ? "topology, from the capture's standing frames" : "topology";
  return Status::OK();
}

}  // namespace motiondb::body
