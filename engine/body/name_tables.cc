// Built-in name tables of known conventions. Each table names, per side, the
// joints AT the hip, knee, ankle, toe, shoulder, elbow and wrist, and the
// head; pelvis, chest and the optional spine/neck/clavicle landmarks are
// derived from these by structure (body_map.cc), so a table stays short and
// agrees with the topology mapper on what a landmark means.
//
// Tables are tried in order; the first whose required joints (and signature
// joints) all exist wins. Order matters where conventions share names: CMU's
// MotionBuilder export is told apart from Mixamo by its LHipJoint, LaFAN from
// Mixamo by LeftToe.
#include <string_view>
#include <unordered_map>

#include "engine/body/landmark_set.h"

namespace motiondb::body {

namespace {

struct Entry {
  Landmark left;
  std::string_view left_names;   // '|'-separated alternatives, lower case
  std::string_view right_names;
};

struct Table {
  std::string_view method;
  std::string_view signature;  // a joint that must exist, or empty
  std::initializer_list<Entry> entries;
};

using L = Landmark;

const Table kTables[] = {
    {"cmu", "lhipjoint",
     {{L::kLeftThigh, "leftupleg", "rightupleg"}, {L::kLeftShin, "leftleg", "rightleg"},
      {L::kLeftFoot, "leftfoot", "rightfoot"}, {L::kLeftToe, "lefttoebase", "righttoebase"},
      {L::kLeftUpperArm, "leftarm", "rightarm"}, {L::kLeftForearm, "leftforearm", "rightforearm"},
      {L::kLeftHand, "lefthand", "righthand"}, {L::kHead, "head", ""}}},
    {"cmu-max", "",
     {{L::kLeftThigh, "lefthip", "righthip"}, {L::kLeftShin, "leftknee", "rightknee"},
      {L::kLeftFoot, "leftankle", "rightankle"}, {L::kLeftToe, "lefttoe", "righttoe"},
      {L::kLeftUpperArm, "leftshoulder", "rightshoulder"}, {L::kLeftForearm, "leftelbow", "rightelbow"},
      {L::kLeftHand, "leftwrist", "rightwrist"}, {L::kHead, "head", ""}}},
    {"cmu-asf", "",
     {{L::kLeftThigh, "lfemur", "rfemur"}, {L::kLeftShin, "ltibia", "rtibia"},
      {L::kLeftFoot, "lfoot", "rfoot"}, {L::kLeftToe, "ltoes", "rtoes"},
      {L::kLeftUpperArm, "lhumerus", "rhumerus"}, {L::kLeftForearm, "lradius", "rradius"},
      {L::kLeftHand, "lwrist", "rwrist"}, {L::kHead, "head", ""}}},
    {"daz", "",
     {{L::kLeftThigh, "lthigh|lthighbend", "rthigh|rthighbend"}, {L::kLeftShin, "lshin", "rshin"},
      {L::kLeftFoot, "lfoot", "rfoot"}, {L::kLeftToe, "ltoe", "rtoe"},
      {L::kLeftUpperArm, "lshldr|lshldrbend", "rshldr|rshldrbend"},
      {L::kLeftForearm, "lforearm|lforearmbend", "rforearm|rforearmbend"},
      {L::kLeftHand, "lhand", "rhand"}, {L::kHead, "head", ""}}},
    {"bandai", "",
     {{L::kLeftThigh, "upperleg_l", "upperleg_r"}, {L::kLeftShin, "lowerleg_l", "lowerleg_r"},
      {L::kLeftFoot, "foot_l", "foot_r"}, {L::kLeftToe, "toes_l", "toes_r"},
      {L::kLeftUpperArm, "upperarm_l", "upperarm_r"}, {L::kLeftForearm, "lowerarm_l", "lowerarm_r"},
      {L::kLeftHand, "hand_l", "hand_r"}, {L::kHead, "head", ""}}},
    {"lafan", "lefttoe",
     {{L::kLeftThigh, "leftupleg", "rightupleg"}, {L::kLeftShin, "leftleg", "rightleg"},
      {L::kLeftFoot, "leftfoot", "rightfoot"}, {L::kLeftToe, "lefttoe", "righttoe"},
      {L::kLeftUpperArm, "leftarm", "rightarm"}, {L::kLeftForearm, "leftforearm", "rightforearm"},
      {L::kLeftHand, "lefthand", "righthand"}, {L::kHead, "head", ""}}},
    {"mixamo", "",
     {{L::kLeftThigh, "leftupleg", "rightupleg"}, {L::kLeftShin, "leftleg", "rightleg"},
      {L::kLeftFoot, "leftfoot", "rightfoot"}, {L::kLeftToe, "lefttoebase", "righttoebase"},
      {L::kLeftUpperArm, "leftarm", "rightarm"}, {L::kLeftForearm, "leftforearm", "rightforearm"},
      {L::kLeftHand, "lefthand", "righthand"}, {L::kHead, "head", ""}}},
};

// The right-side twin of a left landmark (left_upper_arm -> right_upper_arm).
Landmark Mirror(Landmark l) {
  switch (l) {
    case L::kLeftThigh: return L::kRightThigh;
    case L::kLeftShin: return L::kRightShin;
    case L::kLeftFoot: return L::kRightFoot;
    case L::kLeftToe: return L::kRightToe;
    case L::kLeftUpperArm: return L::kRightUpperArm;
    case L::kLeftForearm: return L::kRightForearm;
    case L::kLeftHand: return L::kRightHand;
    default: return l;
  }
}

using NameIndex = std::unordered_map<std::string_view, int>;

int Find(const NameIndex& index, std::string_view alternatives) {
  while (!alternatives.empty()) {
    size_t bar = alternatives.find('|');
    auto it = index.find(alternatives.substr(0, bar));
    if (it != index.end()) return it->second;
    if (bar == std::string_view::npos) break;
    alternatives.remove_prefix(bar + 1);
  }
  return -1;
}

bool TryTable(const Table& table, const NameIndex& index, LandmarkSet* out) {
  if (!table.signature.empty() && Find(index, table.signature) < 0) return false;
  LandmarkSet found = EmptyLandmarks();
  for (const Entry& e : table.entries) {
    int left = Find(index, e.left_names);
    if (left < 0 && !IsOptional(e.left)) return false;
    At(found, e.left) = left;
    if (e.right_names.empty()) continue;
    int right = Find(index, e.right_names);
    if (right < 0 && !IsOptional(Mirror(e.left))) return false;
    At(found, Mirror(e.left)) = right;
  }
  *out = found;
  return true;
}

}  // namespace

bool MatchNameTables(const Rig& rig, LandmarkSet* landmarks, std::string* method) {
  NameIndex index;
  index.reserve(static_cast<size_t>(rig.size()));
  for (int j = 0; j < rig.size(); ++j)
    if (!rig.excluded[static_cast<size_t>(j)]) index.emplace(rig.names[static_cast<size_t>(j)].key, j);
  for (const Table& table : kTables) {
    if (!TryTable(table, index, landmarks)) continue;
    *method = std::string(table.method);
    return true;
  }
  return false;
}

}  // namespace motiondb::body
