#include "motiondb/motion.h"

#include <algorithm>

namespace motiondb {

std::string_view ChannelName(Channel c) {
  static constexpr std::string_view kNames[kChannelKinds] = {
      "Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  return kNames[static_cast<uint8_t>(c) % kChannelKinds];
}

std::string_view SourceFormatName(SourceFormat f) {
  switch (f) {
    case SourceFormat::kBvh: return "bvh";
    case SourceFormat::kAsfAmc: return "asf/amc";
    case SourceFormat::kGltf: return "gltf";
  }
  return "unknown";
}

size_t Skeleton::channel_count() const {
  size_t n = 0;
  for (const Joint& j : joints) n += j.channels.size();
  return n;
}

size_t Skeleton::channel_offset(size_t j) const {
  size_t n = 0;
  for (size_t i = 0; i < j && i < joints.size(); ++i) n += joints[i].channels.size();
  return n;
}

int Skeleton::find(std::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {

using N = Node;
constexpr Node kParents[kNodeCount] = {
    N::kBody,          N::kBody,          N::kBody,                      // body, upper, lower
    N::kUpperBody,     N::kUpperBody,     N::kUpperBody,                 // trunk, l/r arm chain
    N::kLowerBody,     N::kLowerBody,                                    // l/r leg chain
    N::kTrunk,         N::kTrunk,                                        // head, torso
    N::kLeftArmChain,  N::kLeftArmChain,  N::kRightArmChain, N::kRightArmChain,
    N::kLeftLegChain,  N::kLeftLegChain,  N::kRightLegChain, N::kRightLegChain,
};

constexpr std::string_view kNames[kNodeCount] = {
    "body",          "upper_body",     "lower_body",     "trunk",          "left_arm_chain",
    "right_arm_chain", "left_leg_chain", "right_leg_chain", "head",         "torso",
    "left_arm",      "left_hand",      "right_arm",      "right_hand",     "left_leg",
    "left_foot",     "right_leg",      "right_foot",
};

constexpr Node kBodyChildren[] = {N::kUpperBody, N::kLowerBody};
constexpr Node kUpperChildren[] = {N::kTrunk, N::kLeftArmChain, N::kRightArmChain};
constexpr Node kLowerChildren[] = {N::kLeftLegChain, N::kRightLegChain};
constexpr Node kTrunkChildren[] = {N::kHead, N::kTorso};
constexpr Node kLeftArmChildren[] = {N::kLeftArm, N::kLeftHand};
constexpr Node kRightArmChildren[] = {N::kRightArm, N::kRightHand};
constexpr Node kLeftLegChildren[] = {N::kLeftLeg, N::kLeftFoot};
constexpr Node kRightLegChildren[] = {N::kRightLeg, N::kRightFoot};

constexpr Node kAllLeaves[] = {N::kHead,     N::kTorso,     N::kLeftArm,  N::kLeftHand,
                               N::kRightArm, N::kRightHand, N::kLeftLeg,  N::kLeftFoot,
                               N::kRightLeg, N::kRightFoot};

}  // namespace

Node NodeParent(Node n) { return kParents[static_cast<int>(n)]; }

std::span<const Node> NodeChildren(Node n) {
  switch (n) {
    case N::kBody: return kBodyChildren;
    case N::kUpperBody: return kUpperChildren;
    case N::kLowerBody: return kLowerChildren;
    case N::kTrunk: return kTrunkChildren;
    case N::kLeftArmChain: return kLeftArmChildren;
    case N::kRightArmChain: return kRightArmChildren;
    case N::kLeftLegChain: return kLeftLegChildren;
    case N::kRightLegChain: return kRightLegChildren;
    default: return {};
  }
}

std::span<const Node> NodeLeaves(Node n) {
  // Leaves are stored in tree order, so every inner node's leaves are a
  // contiguous run of kAllLeaves.
  const std::span<const Node> all(kAllLeaves);
  switch (n) {
    case N::kBody: return all;
    case N::kUpperBody: return all.subspan(0, 6);
    case N::kLowerBody: return all.subspan(6, 4);
    case N::kTrunk: return all.subspan(0, 2);
    case N::kLeftArmChain: return all.subspan(2, 2);
    case N::kRightArmChain: return all.subspan(4, 2);
    case N::kLeftLegChain: return all.subspan(6, 2);
    case N::kRightLegChain: return all.subspan(8, 2);
    default: return all.subspan(static_cast<int>(n) - kFirstLeaf, 1);
  }
}

std::string_view NodeName(Node n) { return kNames[static_cast<int>(n) % kNodeCount]; }

std::optional<Node> ParseNode(std::string_view name) {
  for (int i = 0; i < kNodeCount; ++i)
    if (kNames[i] == name) return static_cast<Node>(i);
  return std::nullopt;
}

int NodeLayer(Node n) {
  int layer = 1;
  while (n != N::kBody) {
    n = NodeParent(n);
    ++layer;
  }
  return layer;
}

}  // namespace motiondb
