// Name cues. The word lists below are the vocabulary of rigging conventions
// (MotionBuilder/HumanIK, 3ds Max Biped, Blender, DAZ, Character Creator,
// Kinect, Xsens, MakeHuman); a word is matched whole unless it is listed as a
// stem, so "ear" does not fire inside "forearm".
#include "engine/body/joint_names.h"

#include <algorithm>
#include <array>
#include <cctype>

namespace motiondb::body {

namespace {

using Words = std::vector<std::string>;

bool IsDigits(std::string_view w) {
  return !w.empty() && std::all_of(w.begin(), w.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

template <size_t N>
bool OneOf(std::string_view w, const std::array<std::string_view, N>& set) {
  return std::find(set.begin(), set.end(), w) != set.end();
}

template <size_t N>
bool ContainsAny(std::string_view s, const std::array<std::string_view, N>& stems) {
  for (std::string_view stem : stems)
    if (s.find(stem) != std::string_view::npos) return true;
  return false;
}

// Body words an ASF/DAZ-style name glues a one-letter side onto: "lfemur",
// "rhumerus", "lShldr" (already split by case), "lhipjoint".
constexpr std::array<std::string_view, 24> kSidePrefixed = {
    "femur",  "tibia",  "foot",   "toes",    "toe",     "humerus", "radius",   "wrist",
    "hand",   "fingers", "finger", "thumb",  "clavicle", "hipjoint", "hip",    "thigh",
    "shin",   "shldr",  "collar", "forearm", "arm",     "leg",     "knee",     "elbow"};

constexpr std::array<std::string_view, 4> kLeftWords = {"left", "l", "lft", "lt"};
constexpr std::array<std::string_view, 4> kRightWords = {"right", "r", "rgt", "rt"};
// Words that name the rig, not the joint ("Bip01", "DEF-", "CC_Base_").
constexpr std::array<std::string_view, 9> kNoise = {"def", "org", "bip", "mixamorig", "bn",
                                                     "jnt", "bone", "cc", "base"};

constexpr std::array<std::string_view, 12> kFingerWords = {
    "thumb", "index", "middle", "ring", "pinky", "pinkie", "little", "finger", "fingers",
    "metacarpal", "metacarpals", "knuckle"};
constexpr std::array<std::string_view, 4> kFingerStems = {"finger", "thumb", "pinky", "pinkie"};
constexpr std::array<std::string_view, 16> kFaceWords = {
    "ear", "lid", "lip", "lips", "mouth", "chin", "face", "facial", "forehead", "blink",
    "squint", "nostril", "temple", "lash", "uplip", "lolip"};
constexpr std::array<std::string_view, 7> kFaceStems = {"eye", "jaw", "brow", "tongue", "teeth",
                                                        "cheek", "nose"};
constexpr std::array<std::string_view, 15> kPropWords = {
    "prop", "props", "weapon", "sword", "gun", "rifle", "camera", "cam", "light", "item",
    "attach", "attachment", "socket", "object", "shield"};
constexpr std::array<std::string_view, 11> kSoftWords = {
    "hair", "skirt", "cloth", "cape", "breast", "tail", "jiggle", "dyn", "ribbon", "belly", "bust"};
constexpr std::array<std::string_view, 8> kEndWords = {"end", "nub", "tip", "site", "effector",
                                                       "eff", "top", "endsite"};
constexpr std::array<std::string_view, 10> kControlWords = {
    "ik", "fk", "pole", "target", "ctrl", "ctl", "control", "locator", "mch", "gizmo"};
constexpr std::array<std::string_view, 12> kHelperWords = {
    "twist", "roll", "helper", "adjust", "adj", "corrective", "share", "aux", "dummy", "null",
    "xtra", "fix"};

// Xsens/anatomical vertebrae ("L5", "T12", "C7", "S1") are spine joints, not
// left-side joints.
bool IsVertebra(const Words& w) {
  return w.size() == 2 && w[0].size() == 1 && std::string_view("ltcs").find(w[0][0]) != std::string_view::npos &&
         IsDigits(w[1]);
}

// Takes a side marker off one word; returns the side it named.
Side TakeSide(std::string& w) {
  if (OneOf(w, kLeftWords)) { w.clear(); return Side::kLeft; }
  if (OneOf(w, kRightWords)) { w.clear(); return Side::kRight; }
  for (auto [marker, side] : {std::pair<std::string_view, Side>{"left", Side::kLeft},
                              std::pair<std::string_view, Side>{"right", Side::kRight}}) {
    if (w.size() > marker.size() && w.starts_with(marker)) { w.erase(0, marker.size()); return side; }
    if (w.size() > marker.size() && w.ends_with(marker)) { w.resize(w.size() - marker.size()); return side; }
  }
  if (w.size() > 1 && (w[0] == 'l' || w[0] == 'r') && OneOf(std::string_view(w).substr(1), kSidePrefixed)) {
    Side s = w[0] == 'l' ? Side::kLeft : Side::kRight;
    w.erase(0, 1);
    return s;
  }
  return Side::kNone;
}

// Character Creator names its middle finger "Mid" ("CC_Base_L_Mid1"): "mid"
// followed by a number is a finger, while "SpineMid" (Kinect) is not.
bool NamesMidFinger(std::string_view name) {
  const Words all = SplitWords(StripNamespace(name));
  for (size_t i = 0; i + 1 < all.size(); ++i)
    if (all[i] == "mid" && IsDigits(all[i + 1])) return true;
  return false;
}

void Classify(const Words& words, bool mid_finger, JointName* out) {
  auto any_word = [&](const auto& set) {
    return std::any_of(words.begin(), words.end(), [&](const std::string& w) { return OneOf(w, set); });
  };
  struct Rule { bool hit; NameClass cls; std::string_view why; };
  const Rule rules[] = {
      {any_word(kEndWords), NameClass::kIgnoredSubtree, "end marker"},
      {any_word(kFingerWords) || ContainsAny(out->base, kFingerStems) || mid_finger, NameClass::kIgnoredSubtree,
       "finger"},
      {any_word(kFaceWords) || ContainsAny(out->base, kFaceStems), NameClass::kIgnoredSubtree, "face"},
      {any_word(kPropWords), NameClass::kIgnoredSubtree, "prop"},
      {any_word(kSoftWords), NameClass::kIgnoredSubtree, "hair/cloth"},
      {any_word(kControlWords), NameClass::kIgnoredSubtree, "control"},
      {any_word(kHelperWords), NameClass::kPassThrough, "helper"},
  };
  for (const Rule& r : rules) {
    if (!r.hit) continue;
    out->cls = r.cls;
    out->why = r.why;
    return;
  }
}

}  // namespace

std::string_view StripNamespace(std::string_view name) {
  size_t cut = name.find_last_of(":|");
  return cut == std::string_view::npos ? name : name.substr(cut + 1);
}

std::string NameKey(std::string_view name) {
  std::string key(StripNamespace(name));
  for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return key;
}

std::vector<std::string> SplitWords(std::string_view name) {
  Words words;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) words.push_back(std::move(cur));
    cur.clear();
  };
  for (size_t i = 0; i < name.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(c)) { flush(); continue; }
    if (!cur.empty()) {
      unsigned char prev = static_cast<unsigned char>(name[i - 1]);
      bool next_lower = i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      bool hump = std::isupper(c) && (std::islower(prev) || (std::isupper(prev) && next_lower));
      bool digit_edge = (std::isdigit(c) != 0) != (std::isdigit(prev) != 0);
      if (hump || digit_edge) flush();
    }
    cur.push_back(static_cast<char>(std::tolower(c)));
  }
  flush();
  return words;
}

JointName AnalyzeJointName(std::string_view name) {
  JointName out;
  out.key = NameKey(name);
  Words words = SplitWords(StripNamespace(name));
  if (IsVertebra(words)) {
    out.base = "spine";
    return out;
  }
  for (std::string& w : words) {
    if (OneOf(w, kNoise) || IsDigits(w)) { w.clear(); continue; }
    Side s = TakeSide(w);
    if (s != Side::kNone && out.side == Side::kNone) out.side = s;
  }
  std::erase_if(words, [](const std::string& w) { return w.empty(); });
  for (const std::string& w : words) out.base += w;
  Classify(words, NamesMidFinger(name), &out);
  return out;
}

std::string_view SideName(Side s) {
  switch (s) {
    case Side::kLeft: return "left";
    case Side::kRight: return "right";
    default: return "";
  }
}

}  // namespace motiondb::body
