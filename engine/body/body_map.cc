// MapSkeleton: finds the limb landmarks (name tables, else topology), lays a
// user's mapping file over them, derives the junction and optional landmarks
// by structure, checks the result is a body, and assigns every joint a leaf.
//
// Leaves follow the landmarks: a joint belongs to the leaf of the limb segment
// it moves. Between the chest and the forearm (clavicle, upper arm, their
// helpers) is *_arm; the forearm joint and everything below it is *_hand;
// between the pelvis and the shin (CMU's LHipJoint, the thigh) is *_leg; the
// shin and below is *_foot; between the chest and the head, and the head's
// subtree, is head; everything else (root, pelvis, spine, chest) is torso.
#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "engine/body/landmark_set.h"

namespace motiondb::body {

namespace {

using L = Landmark;

// `to` must sit strictly below `from` in the tree.
struct Link {
  Landmark from, to;
};
constexpr Link kLinks[] = {
    {L::kPelvis, L::kLeftThigh},       {L::kLeftThigh, L::kLeftShin},
    {L::kLeftShin, L::kLeftFoot},      {L::kLeftFoot, L::kLeftToe},
    {L::kPelvis, L::kRightThigh},      {L::kRightThigh, L::kRightShin},
    {L::kRightShin, L::kRightFoot},    {L::kRightFoot, L::kRightToe},
    {L::kChest, L::kLeftUpperArm},     {L::kLeftUpperArm, L::kLeftForearm},
    {L::kLeftForearm, L::kLeftHand},   {L::kChest, L::kRightUpperArm},
    {L::kRightUpperArm, L::kRightForearm}, {L::kRightForearm, L::kRightHand},
    {L::kChest, L::kHead},
};

// A mapping file resolved against one skeleton.
struct Overlay {
  LandmarkSet landmarks = EmptyLandmarks();
  std::vector<std::pair<int, Node>> leaves;
  std::vector<int> ignored;
  std::vector<bool> named;  // joints the file maps to a landmark or leaf
  bool any = false;
};

Overlay Resolve(const Rig& rig, const MappingOverride* o) {
  Overlay out;
  out.named.assign(static_cast<size_t>(rig.size()), false);
  if (o == nullptr) return out;
  std::unordered_map<std::string_view, int> by_name;
  for (int j = rig.size(); j-- > 0;) by_name[rig.skeleton->joints[static_cast<size_t>(j)].name] = j;
  auto find = [&](const std::string& name) {
    auto it = by_name.find(name);
    return it == by_name.end() ? -1 : it->second;
  };
  for (const auto& [name, l] : o->landmarks)
    if (int j = find(name); j >= 0) At(out.landmarks, l) = j, out.named[static_cast<size_t>(j)] = true;
  for (const auto& [name, leaf] : o->leaves)
    if (int j = find(name); j >= 0) out.leaves.push_back({j, leaf}), out.named[static_cast<size_t>(j)] = true;
  for (const std::string& name : o->ignored)
    if (int j = find(name); j >= 0) out.ignored.push_back(j);
  out.any = !out.leaves.empty() || !out.ignored.empty() ||
            std::any_of(out.landmarks.begin(), out.landmarks.end(), [](int j) { return j >= 0; });
  return out;
}

bool Has(const LandmarkSet& s, Landmark l) { return At(s, l) >= 0; }

void DeriveJunctions(const Rig& rig, const Overlay& fixed, LandmarkSet* lm) {
  if (!Has(fixed.landmarks, L::kPelvis) && Has(*lm, L::kLeftThigh) && Has(*lm, L::kRightThigh))
    At(*lm, L::kPelvis) = rig.Lca(At(*lm, L::kLeftThigh), At(*lm, L::kRightThigh));
  if (!Has(fixed.landmarks, L::kChest) && Has(*lm, L::kLeftUpperArm) && Has(*lm, L::kRightUpperArm) &&
      Has(*lm, L::kHead))
    At(*lm, L::kChest) =
        rig.Lca(rig.Lca(At(*lm, L::kLeftUpperArm), At(*lm, L::kRightUpperArm)), At(*lm, L::kHead));
}

// A landmark at its predecessor's position (a zero-length helper picked by a
// name) moves down to the next joint that is not.
void SkipCoincident(const Rig& rig, LandmarkSet* lm) {
  for (size_t i = 0; i + 1 < std::size(kLinks); ++i) {
    const Link& in = kLinks[i];
    const Link& next = kLinks[i + 1];
    if (next.from != in.to || !Has(*lm, in.from) || !Has(*lm, in.to) || !Has(*lm, next.to)) continue;
    int from = At(*lm, in.from), at = At(*lm, in.to), below = At(*lm, next.to);
    if (!rig.Coincident(from, at) || !rig.IsAncestor(at, below)) continue;
    for (int j : rig.PathBetween(at, below))
      if (rig.IsCandidate(j) && !rig.Coincident(from, j)) { At(*lm, in.to) = j; break; }
  }
}

// The first body joint strictly between top and bottom that is at neither's
// position, or -1. With `helpers`, a helper-named joint (pass-through) will do
// when no other is there: Character Creator's only neck joints are
// NeckTwist01/02, and the neck point is wherever the neck bends.
int FirstDistinctBetween(const Rig& rig, int top, int bottom, bool helpers = false) {
  const std::vector<int> path = rig.PathBetween(top, bottom);
  for (bool any : {false, true}) {
    if (any && !helpers) break;
    for (int j : path)
      if ((any ? !rig.excluded[static_cast<size_t>(j)] : rig.IsCandidate(j)) && !rig.Coincident(j, top) &&
          !rig.Coincident(j, bottom))
        return j;
  }
  return -1;
}

// The spine joint nearest the middle of the pelvis-chest segment, measured
// along the bones (so a rig's rest frames cannot move it).
int MidSpine(const Rig& rig, int pelvis, int chest) {
  int lca = rig.Lca(pelvis, chest);
  int best = -1;
  double best_d = 0;
  for (int j : rig.PathBetween(lca, chest)) {
    if (!rig.IsCandidate(j) || rig.Coincident(j, pelvis) || rig.Coincident(j, chest)) continue;
    double d = std::abs(rig.TreeDistance(pelvis, j) - rig.TreeDistance(j, chest));
    if (best < 0 || d < best_d) best = j, best_d = d;
  }
  return best;
}

void DeriveOptional(const Rig& rig, const Overlay& fixed, LandmarkSet* lm) {
  auto derive = [&](Landmark l, int value) {
    if (!Has(fixed.landmarks, l)) At(*lm, l) = value;
  };
  int pelvis = At(*lm, L::kPelvis), chest = At(*lm, L::kChest);
  derive(L::kSpine, MidSpine(rig, pelvis, chest));
  derive(L::kNeck, FirstDistinctBetween(rig, chest, At(*lm, L::kHead), /*helpers=*/true));
  derive(L::kLeftClavicle, FirstDistinctBetween(rig, chest, At(*lm, L::kLeftUpperArm)));
  derive(L::kRightClavicle, FirstDistinctBetween(rig, chest, At(*lm, L::kRightUpperArm)));
  for (auto [toe, foot] : {std::pair{L::kLeftToe, L::kLeftFoot}, std::pair{L::kRightToe, L::kRightFoot}})
    if (Has(*lm, toe) && !Has(fixed.landmarks, toe) && rig.Coincident(At(*lm, toe), At(*lm, foot)))
      At(*lm, toe) = -1;
}

std::string JointName(const Rig& rig, int j) { return rig.skeleton->joints[static_cast<size_t>(j)].name; }

Status Refuse(const LandmarkSet& lm, const Status& why) {
  std::string leaves, landmarks;
  bool leaf_missing[kLeafCount] = {};
  for (int i = 0; i < kLandmarkCount; ++i) {
    auto l = static_cast<Landmark>(i);
    if (IsOptional(l) || lm[static_cast<size_t>(i)] >= 0) continue;
    landmarks += (landmarks.empty() ? "" : ", ") + std::string(LandmarkName(l));
    leaf_missing[static_cast<int>(LandmarkLeaf(l)) - kFirstLeaf] = true;
  }
  for (int i = 0; i < kLeafCount; ++i)
    if (leaf_missing[i]) leaves += (leaves.empty() ? "" : ", ") + std::string(NodeName(static_cast<Node>(i + kFirstLeaf)));
  std::string msg = "skeleton does not map onto a human body: unmapped leaves " + leaves +
                    "; unmapped landmarks " + landmarks;
  if (!why.ok()) msg += " (" + why.message() + ")";
  return Status::InvalidArgument(msg);
}

Status CheckStructure(const Rig& rig, const LandmarkSet& lm) {
  for (const Link& link : kLinks) {
    int from = At(lm, link.from), to = At(lm, link.to);
    if (from < 0 || to < 0) continue;
    if (from == to || !rig.IsAncestor(from, to))
      return Status::InvalidArgument(std::string(LandmarkName(link.to)) + " (" + JointName(rig, to) +
                                     ") is not below " + std::string(LandmarkName(link.from)) + " (" +
                                     JointName(rig, from) + ")");
  }
  int pelvis = At(lm, L::kPelvis), chest = At(lm, L::kChest);
  if (rig.IsAncestor(chest, pelvis))
    return Status::InvalidArgument("chest (" + JointName(rig, chest) + ") is not above pelvis (" +
                                   JointName(rig, pelvis) + ")");
  return Status::OK();
}

void AssignLeaves(const Rig& rig, const LandmarkSet& lm, const Overlay& overlay, BodyMap* out) {
  const size_t n = static_cast<size_t>(rig.size());
  std::vector<int> mark(n, -1);
  auto mark_path = [&](int top, int bottom, Node leaf) {
    for (int j : rig.PathBetween(top, bottom)) mark[static_cast<size_t>(j)] = static_cast<int>(leaf);
  };
  auto mark_one = [&](int j, Node leaf) { mark[static_cast<size_t>(j)] = static_cast<int>(leaf); };
  const int chest = At(lm, L::kChest), pelvis = At(lm, L::kPelvis);
  mark_path(chest, At(lm, L::kHead), Node::kHead);
  mark_one(At(lm, L::kHead), Node::kHead);
  struct Limb { Landmark mid; Node upper, lower; int top; };
  for (Limb limb : {Limb{L::kLeftForearm, Node::kLeftArm, Node::kLeftHand, chest},
                    Limb{L::kRightForearm, Node::kRightArm, Node::kRightHand, chest},
                    Limb{L::kLeftShin, Node::kLeftLeg, Node::kLeftFoot, pelvis},
                    Limb{L::kRightShin, Node::kRightLeg, Node::kRightFoot, pelvis}}) {
    mark_path(limb.top, At(lm, limb.mid), limb.upper);
    mark_one(At(lm, limb.mid), limb.lower);
  }
  // A file's leaf applies to the joint it names only; its children keep theirs.
  std::vector<int> chosen(n, -1);
  for (auto [j, leaf] : overlay.leaves) chosen[static_cast<size_t>(j)] = static_cast<int>(leaf);

  std::vector<bool> ignored(n, false);
  for (int j : overlay.ignored) ignored[static_cast<size_t>(j)] = true;
  std::vector<bool> is_landmark(n, false);
  for (int j : lm)
    if (j >= 0) is_landmark[static_cast<size_t>(j)] = true;

  std::vector<int> leaf(n, static_cast<int>(Node::kTorso));
  for (size_t j = 0; j < n; ++j) {
    int p = rig.parent(static_cast<int>(j));
    if (p >= 0) {
      leaf[j] = leaf[static_cast<size_t>(p)];
      ignored[j] = ignored[j] || ignored[static_cast<size_t>(p)];
    }
    if (mark[j] >= 0) leaf[j] = mark[j];
    bool by_name = rig.excluded[j] || rig.names[j].cls != NameClass::kBody;
    bool keep = is_landmark[j] || overlay.named[j] || (!by_name && !ignored[j]);
    int final_leaf = chosen[j] >= 0 ? chosen[j] : leaf[j];
    if (keep) out->leaf_joints[static_cast<size_t>(final_leaf - kFirstLeaf)].push_back(static_cast<int>(j));
    else out->ignored.push_back(static_cast<int>(j));
  }
}

Status MapRig(const Skeleton& skeleton, const Motion* motion, const MappingOverride* override, BodyMap* out) {
  Rig rig;
  MOTIONDB_RETURN_IF_ERROR(BuildRig(skeleton, motion, &rig));
  const Overlay overlay = Resolve(rig, override);

  LandmarkSet lm = EmptyLandmarks();
  std::string method;
  Status automatic;
  if (!MatchNameTables(rig, &lm, &method)) {
    method = "topology";
    automatic = MapByTopology(rig, &lm, &method);
    if (!automatic.ok()) lm = EmptyLandmarks();
  }
  for (int i = 0; i < kLandmarkCount; ++i)
    if (overlay.landmarks[static_cast<size_t>(i)] >= 0) lm[static_cast<size_t>(i)] = overlay.landmarks[static_cast<size_t>(i)];
  for (int j : overlay.ignored)
    for (int& l : lm)
      if (l >= 0 && rig.IsAncestor(j, l) && !overlay.named[static_cast<size_t>(l)]) l = -1;
  if (overlay.any) method = automatic.ok() ? "mapping file + " + method : "mapping file";

  DeriveJunctions(rig, overlay, &lm);
  for (int i = 0; i < kLandmarkCount; ++i)
    if (!IsOptional(static_cast<Landmark>(i)) && lm[static_cast<size_t>(i)] < 0) return Refuse(lm, automatic);
  SkipCoincident(rig, &lm);
  MOTIONDB_RETURN_IF_ERROR(CheckStructure(rig, lm));
  DeriveOptional(rig, overlay, &lm);

  *out = BodyMap();
  out->landmarks = lm;
  out->method = method;
  AssignLeaves(rig, lm, overlay, out);
  return Status::OK();
}

}  // namespace

Status MapSkeleton(const Skeleton& skeleton, const MappingOverride* override, BodyMap* out) {
  return MapRig(skeleton, nullptr, override, out);
}

Status MapMotion(const Motion& motion, const MappingOverride* override, BodyMap* out) {
  return MapRig(motion.skeleton, &motion, override, out);
}

}  // namespace motiondb::body
