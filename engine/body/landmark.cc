// Landmark names and the leaf each landmark belongs to.
#include <array>

#include "engine/body/body_map.h"

namespace motiondb::body {

namespace {

struct LandmarkInfo {
  std::string_view name;
  bool optional;
  Node leaf;
};

using N = Node;
constexpr std::array<LandmarkInfo, kLandmarkCount> kInfo = {{
    {"pelvis", false, N::kTorso},          {"spine", true, N::kTorso},
    {"chest", false, N::kTorso},           {"neck", true, N::kHead},
    {"head", false, N::kHead},             {"left_clavicle", true, N::kLeftArm},
    {"left_upper_arm", false, N::kLeftArm}, {"left_forearm", false, N::kLeftHand},
    {"left_hand", false, N::kLeftHand},    {"right_clavicle", true, N::kRightArm},
    {"right_upper_arm", false, N::kRightArm}, {"right_forearm", false, N::kRightHand},
    {"right_hand", false, N::kRightHand},  {"left_thigh", false, N::kLeftLeg},
    {"left_shin", false, N::kLeftFoot},    {"left_foot", false, N::kLeftFoot},
    {"left_toe", true, N::kLeftFoot},      {"right_thigh", false, N::kRightLeg},
    {"right_shin", false, N::kRightFoot},  {"right_foot", false, N::kRightFoot},
    {"right_toe", true, N::kRightFoot},
}};

const LandmarkInfo& Info(Landmark l) { return kInfo[static_cast<size_t>(l) % kLandmarkCount]; }

}  // namespace

bool IsOptional(Landmark l) { return Info(l).optional; }
std::string_view LandmarkName(Landmark l) { return Info(l).name; }
Node LandmarkLeaf(Landmark l) { return Info(l).leaf; }

std::optional<Landmark> ParseLandmark(std::string_view name) {
  for (size_t i = 0; i < kInfo.size(); ++i)
    if (kInfo[i].name == name) return static_cast<Landmark>(i);
  return std::nullopt;
}

}  // namespace motiondb::body
