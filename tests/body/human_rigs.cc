#include "body/human_rigs.h"

#include <stdexcept>

namespace motiondb::body::testing {

int RigBuilder::Add(const std::string& name, const std::string& parent, Eigen::Vector3d pos) {
  return Add(name, parent.empty() ? -1 : index_.at(parent), pos);
}

int RigBuilder::Add(const std::string& name, int parent, Eigen::Vector3d pos) {
  Joint j;
  j.name = name;
  j.parent = parent;
  Eigen::Vector3d off = parent < 0 ? pos : Eigen::Vector3d(pos - world_[static_cast<size_t>(parent)]);
  j.offset = {off.x(), off.y(), off.z()};
  if (parent < 0)
    j.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                  Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  else
    j.channels = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  int id = static_cast<int>(skeleton_.joints.size());
  skeleton_.joints.push_back(std::move(j));
  world_.push_back(pos);
  index_[name] = id;
  return id;
}

void RigBuilder::EndSite(const std::string& joint, Eigen::Vector3d pos) {
  int id = index_.at(joint);
  Eigen::Vector3d off = pos - world_[static_cast<size_t>(id)];
  skeleton_.joints[static_cast<size_t>(id)].end_site = std::array<double, 3>{off.x(), off.y(), off.z()};
}

Eigen::Vector3d RigBuilder::Pos(const std::string& joint) const { return world_[static_cast<size_t>(index_.at(joint))]; }

Eigen::Vector3d Orient(Eigen::Vector3d p, Facing facing) {
  switch (facing) {
    case Facing::kPlusZ: return p;
    case Facing::kMinusZ: return {-p.x(), p.y(), -p.z()};        // turned 180 degrees about Y
    case Facing::kZUp: return {p.x(), -p.z(), p.y()};            // Y-up rotated to Z-up
  }
  return p;
}

void Sided(std::string out[2], const std::string& left, const std::string& right, const std::string& stem,
           bool suffix) {
  out[0] = suffix ? stem + left : left + stem;
  out[1] = suffix ? stem + right : right + stem;
}

RigBuilder BuildHuman(const HumanNames& n, Facing facing) {
  RigBuilder b;
  auto at = [&](double x, double y, double z) { return Orient({x, y, z}, facing); };
  int parent = -1;
  for (const std::string& name : n.above_pelvis) parent = b.Add(name, parent, at(0, 0, 0));
  int pelvis = b.Add(n.pelvis, parent, at(0, 95, 0));
  int up = pelvis;
  const double spine_step = 40.0 / static_cast<double>(n.spine.size() + 1);
  for (size_t i = 0; i < n.spine.size(); ++i)
    up = b.Add(n.spine[i], up, at(0, 95 + spine_step * static_cast<double>(i + 1), -1));
  int chest = b.Add(n.chest, up, at(0, 135, 0));
  int neck = chest;
  const double neck_step = 14.0 / static_cast<double>(n.neck.size() + 1);
  for (size_t i = 0; i < n.neck.size(); ++i)
    neck = b.Add(n.neck[i], neck, at(0, 137 + neck_step * static_cast<double>(i), 1));
  b.Add(n.head, neck, at(0, 152, 1));
  b.EndSite(n.head, at(0, 172, 1));
  for (int s = 0; s < 2; ++s) {
    const double x = s == 0 ? 1 : -1;
    int hip_parent = pelvis;
    if (!n.hip_helper[s].empty()) hip_parent = b.Add(n.hip_helper[s], pelvis, at(0, 95, 0));
    int t = b.Add(n.thigh[s], hip_parent, at(9 * x, 90, 0));
    int k = b.Add(n.shin[s], t, at(9 * x, 47, 1));
    int f = b.Add(n.foot[s], k, at(9 * x, 6, 0));
    if (!n.toe[s].empty()) {
      b.Add(n.toe[s], f, at(9 * x, 1, 12));
      b.EndSite(n.toe[s], at(9 * x, 1, 18));
    } else {
      b.EndSite(n.foot[s], at(9 * x, 1, 14));
    }
    int arm_parent = chest;
    if (!n.clavicle[s].empty()) arm_parent = b.Add(n.clavicle[s], chest, at(3 * x, 138, 2));
    int sh = b.Add(n.upper_arm[s], arm_parent, at(18 * x, 140, 0));
    int el = b.Add(n.forearm[s], sh, at(47 * x, 140, -1));
    b.Add(n.hand[s], el, at(72 * x, 140, 0));
    b.EndSite(n.hand[s], at(90 * x, 140, 0));
  }
  return b;
}

}  // namespace motiondb::body::testing
