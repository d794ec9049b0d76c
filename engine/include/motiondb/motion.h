// Motion: a capture as motiondb holds it in memory — a skeleton, a frame rate and
// the raw channel values of every frame, exactly as the source file gave them.
//
// The values are kept as float32 in the file's own channel order, so a motion
// exported from the database gives back the numbers that were ingested, bit for
// bit. Everything derived (positions, features, segments) is computed from this.
//
// Also here: the 18 nodes of the body hierarchy that queries and indexes name.
//
// Thread safety: plain values; const access from many threads is safe.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace motiondb {

// A channel of a joint. Persisted: DO NOT CHANGE THESE VALUES.
enum class Channel : uint8_t {
  kXposition = 0,
  kYposition = 1,
  kZposition = 2,
  kXrotation = 3,
  kYrotation = 4,
  kZrotation = 5,
};
inline constexpr int kChannelKinds = 6;
inline bool IsRotation(Channel c) { return static_cast<uint8_t>(c) >= 3; }
// Axis 0 = X, 1 = Y, 2 = Z.
inline int ChannelAxis(Channel c) { return static_cast<uint8_t>(c) % 3; }
// "Xposition" ... "Zrotation" (BVH spelling).
std::string_view ChannelName(Channel c);

// Where a motion came from. Persisted: DO NOT CHANGE THESE VALUES.
enum class SourceFormat : uint8_t {
  kBvh = 0,
  kAsfAmc = 1,
  kGltf = 2,  // glTF 2.0, re-expressed as BVH channels (docs/gltf.md)
};
inline constexpr SourceFormat kLastSourceFormat = SourceFormat::kGltf;
// "bvh", "asf/amc", "gltf".
std::string_view SourceFormatName(SourceFormat f);

struct Joint {
  std::string name;
  // Index of the parent in Skeleton::joints; -1 for the root. Parents always
  // come before their children.
  int32_t parent = -1;
  // Rest translation from the parent joint, in the parent's frame, file units.
  std::array<double, 3> offset{};
  // The joint's channels in the order the file gives them (may be empty).
  std::vector<Channel> channels;
  // Rotation channels are composed in channel order: for "Z X Y" the local
  // rotation is Rz * Rx * Ry (BVH convention, column vectors).
  //
  // ASF/AMC only: the bone's axis frame C, as Euler angles in the skeleton's
  // angle unit applied in axis_order (a permutation of "XYZ"). The local
  // rotation is then C * R(channels) * C^-1. For BVH, axis is zero.
  std::array<double, 3> axis{};
  std::string axis_order = "XYZ";
  // The end of a leaf bone (BVH "End Site", ASF direction * length of a leaf).
  std::optional<std::array<double, 3>> end_site;
};

struct Skeleton {
  std::string name;            // ASF ":name"; empty for BVH
  std::vector<Joint> joints;   // joints[0] is the root
  bool angles_in_radians = false;  // AMC ":units angle rad"; BVH is degrees
  double length_unit = 1.0;    // ASF ":units length" (file length = metres... as written)

  size_t channel_count() const;
  // Index of the first channel of joint j within a frame.
  size_t channel_offset(size_t j) const;
  // Index of the joint named `name`, or -1.
  int find(std::string_view name) const;
};

struct Motion {
  SourceFormat source = SourceFormat::kBvh;
  Skeleton skeleton;
  double frame_time = 1.0 / 30.0;  // seconds per frame, as written in the file
  uint32_t frame_count = 0;
  // frame_count * skeleton.channel_count() values, frame-major.
  std::vector<float> values;

  size_t channel_count() const { return skeleton.channel_count(); }
  std::span<const float> frame(size_t f) const {
    return {values.data() + f * channel_count(), channel_count()};
  }
  std::span<float> frame(size_t f) { return {values.data() + f * channel_count(), channel_count()}; }
  double fps() const { return frame_time > 0 ? 1.0 / frame_time : 0.0; }
};

// The 18 nodes of the body hierarchy (docs/design.md#the-body-hierarchy). Persisted: DO NOT CHANGE THESE
// VALUES. Leaves are kHead..kRightFoot.
enum class Node : uint8_t {
  kBody = 0,
  kUpperBody = 1,
  kLowerBody = 2,
  kTrunk = 3,
  kLeftArmChain = 4,
  kRightArmChain = 5,
  kLeftLegChain = 6,
  kRightLegChain = 7,
  kHead = 8,
  kTorso = 9,
  kLeftArm = 10,
  kLeftHand = 11,
  kRightArm = 12,
  kRightHand = 13,
  kLeftLeg = 14,
  kLeftFoot = 15,
  kRightLeg = 16,
  kRightFoot = 17,
};
inline constexpr int kNodeCount = 18;
inline constexpr int kLeafCount = 10;
inline constexpr int kFirstLeaf = 8;
inline bool IsLeaf(Node n) { return static_cast<int>(n) >= kFirstLeaf; }
// The parent of a node; kBody is its own parent.
Node NodeParent(Node n);
// The node's children in the tree (empty for leaves).
std::span<const Node> NodeChildren(Node n);
// The leaves under a node (the node itself for a leaf).
std::span<const Node> NodeLeaves(Node n);
// "body", "upper_body", ..., "right_foot".
std::string_view NodeName(Node n);
// Parses a node name; nullopt when unknown.
std::optional<Node> ParseNode(std::string_view name);
// Layer 1..4 in the tree.
int NodeLayer(Node n);

}  // namespace motiondb
