// Skeletons built in code for the body-model tests: a builder that takes
// world rest positions (so tests read like a drawing), and a human template
// in centimetres — Y up, facing +Z, the actor's left at +X — that any naming
// convention can be poured into. Nothing here comes from ../shared/data.
#pragma once

#include <Eigen/Core>
#include <string>
#include <unordered_map>
#include <vector>

#include "motiondb/motion.h"

namespace motiondb::body::testing {

class RigBuilder {
 public:
  // Adds a joint at world rest position `pos` under `parent` ("" for the
  // root); returns its index. The root gets 6 channels, the others 3.
  int Add(const std::string& name, const std::string& parent, Eigen::Vector3d pos);
  int Add(const std::string& name, int parent, Eigen::Vector3d pos);
  void EndSite(const std::string& joint, Eigen::Vector3d pos);
  Eigen::Vector3d Pos(const std::string& joint) const;
  const Skeleton& skeleton() const { return skeleton_; }
  Skeleton Take() { return std::move(skeleton_); }

 private:
  Skeleton skeleton_;
  std::vector<Eigen::Vector3d> world_;
  std::unordered_map<std::string, int> index_;
};

// Names for the human template; empty optional names are left out.
struct HumanNames {
  std::vector<std::string> above_pelvis;  // root chain above the pelvis (may be empty)
  std::string pelvis;
  std::vector<std::string> spine;         // pelvis -> chest, exclusive
  std::string chest;
  std::vector<std::string> neck;          // chest -> head, exclusive
  std::string head;
  // Per side, index 0 = left, 1 = right.
  std::string hip_helper[2];              // zero-length joint at the pelvis (CMU)
  std::string thigh[2], shin[2], foot[2], toe[2];
  std::string clavicle[2], upper_arm[2], forearm[2], hand[2];
};

enum class Facing { kPlusZ, kMinusZ, kZUp };

// Builds the template with `names`. Bones: pelvis (0,95,0); thighs at x=±9;
// knees 43 below; ankles 42 below knees; toes 12 forward; chest 40 above the
// pelvis; arms in T-pose: shoulder ±18, elbow ±47, wrist ±72 at y=140.
RigBuilder BuildHuman(const HumanNames& names, Facing facing = Facing::kPlusZ);

// The rest position `p` of the template as seen in `facing`.
Eigen::Vector3d Orient(Eigen::Vector3d p, Facing facing);

// Convenience: "Left"/"Right" prefixed names of one family, e.g.
// Sided("Left", "Right", "UpLeg") -> {"LeftUpLeg", "RightUpLeg"}.
void Sided(std::string out[2], const std::string& left, const std::string& right,
           const std::string& stem, bool suffix = false);

// prefix followed by the number ("s" + 12 -> "s12"); spelled out because
// g++ 12 warns falsely (-Wrestrict) on "literal" + std::to_string(i).
inline std::string Numbered(std::string prefix, int i) {
  prefix += std::to_string(i);
  return prefix;
}

}  // namespace motiondb::body::testing
