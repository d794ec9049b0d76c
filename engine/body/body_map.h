// The body model: a skeleton's joints mapped onto the 10 leaves of the 18-node
// tree (motion.h, docs/design.md#the-body-hierarchy), plus the landmark joints that features are built
// from.
//
// Mapping tries, in order: a user mapping file (--map), the built-in name tables
// of known conventions (CMU BVH and ASF, DAZ, Bandai Namco, Mixamo with any
// "mixamorig*:" prefix, LaFAN), and finally topology plus name cues (side markers,
// the chains that leave the hips and the chest), so unknown conventions map too.
// Names and bone lengths decide wherever they can; what they leave open (which
// chest branch is the neck, which limb is the left one) is read from a
// standing pose: the rest pose when it is one, else the capture's own frames
// (MapMotion), so rigs whose joint frames are rotated in the rest pose map too
// (engine/body/README.md). A rig that is not a human body is refused with the
// list of unmapped leaves.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::body {

// Joints that features are built from. Required ones must be found for a
// skeleton to map; optional ones (marked) improve features when present.
enum class Landmark : uint8_t {
  kPelvis,          // the root of the body (hips)
  kSpine,           // optional: a joint between pelvis and chest
  kChest,           // the top of the spine, where arms and neck branch
  kNeck,            // optional
  kHead,
  kLeftClavicle,    // optional
  kLeftUpperArm,    // the shoulder joint
  kLeftForearm,     // the elbow
  kLeftHand,        // the wrist
  kRightClavicle,   // optional
  kRightUpperArm,
  kRightForearm,
  kRightHand,
  kLeftThigh,       // the hip joint
  kLeftShin,        // the knee
  kLeftFoot,        // the ankle
  kLeftToe,         // optional
  kRightThigh,
  kRightShin,
  kRightFoot,
  kRightToe,        // optional
};
inline constexpr int kLandmarkCount = 21;
bool IsOptional(Landmark l);
std::string_view LandmarkName(Landmark l);  // "pelvis", "left_upper_arm", ...
// Parses a landmark name; nullopt when unknown.
std::optional<Landmark> ParseLandmark(std::string_view name);
// The leaf a landmark's joint belongs to (pelvis/spine/chest -> torso,
// left_upper_arm -> left_arm, left_forearm -> left_hand, left_shin -> left_foot...).
Node LandmarkLeaf(Landmark l);

struct BodyMap {
  // Joint indices of each leaf, indexed by static_cast<int>(leaf) - kFirstLeaf.
  std::array<std::vector<int>, kLeafCount> leaf_joints;
  // Joint index of each landmark, or -1 (only optional ones may be -1).
  std::array<int, kLandmarkCount> landmarks;
  // Joints deliberately left out (fingers, face, helpers, props).
  std::vector<int> ignored;
  // How it was found: "mapping file", "cmu", "bandai", "mixamo", ..., "topology".
  std::string method;

  int landmark(Landmark l) const { return landmarks[static_cast<int>(l)]; }
  const std::vector<int>& leaf(Node n) const {
    return leaf_joints[static_cast<int>(n) - kFirstLeaf];
  }
};

// A user's mapping (--map FILE): joint name -> landmark or leaf, overriding the
// built-in rules for the joints it names.
struct MappingOverride {
  std::vector<std::pair<std::string, Landmark>> landmarks;
  std::vector<std::pair<std::string, Node>> leaves;   // joint name -> leaf node
  std::vector<std::string> ignored;
};

// Parses a mapping file (format in engine/body/README.md). Errors are
// InvalidArgument("<source>:<line>: <reason>"); on error *out is unspecified.
Status ReadMappingFile(std::string_view text, std::string_view source, MappingOverride* out);

// Maps `skeleton` onto the body. `override` may be null; its joint names that
// the skeleton lacks are skipped (one file may serve several rigs). On failure
// returns InvalidArgument naming the unmapped leaves/landmarks, and *out is
// unspecified. Every required landmark of a successful map is set, and a
// present landmark never sits at its predecessor's rest position (zero-length
// helpers are skipped). O(joints) time. Reads geometry from the rest pose
// only: a rig whose rest pose does not stand maps only if its names make the
// body clear.
Status MapSkeleton(const Skeleton& skeleton, const MappingOverride* override, BodyMap* out);

// As MapSkeleton for motion.skeleton, reading geometry from up to
// kPoseSamples (rig.h) evenly spaced frames of the capture when the rest pose
// does not stand. Deterministic: the same motion always maps the same way.
// InvalidArgument also when motion.values does not fit the skeleton.
// O(joints * kPoseSamples) time.
Status MapMotion(const Motion& motion, const MappingOverride* override, BodyMap* out);

// A human-readable table of the mapping (for `motiondb skeleton FILE`).
std::string DescribeMapping(const Skeleton& skeleton, const BodyMap& map);

}  // namespace motiondb::body
