// Internal to the body stage: the landmark joints as the mappers fill them in,
// and the helpers every mapper shares. A LandmarkSet holds a joint index per
// Landmark, -1 where none is known yet.
#pragma once

#include <array>
#include <string>

#include "engine/body/body_map.h"
#include "engine/body/rig.h"

namespace motiondb::body {

using LandmarkSet = std::array<int, kLandmarkCount>;

inline LandmarkSet EmptyLandmarks() {
  LandmarkSet s;
  s.fill(-1);
  return s;
}
inline int& At(LandmarkSet& s, Landmark l) { return s[static_cast<size_t>(l)]; }
inline int At(const LandmarkSet& s, Landmark l) { return s[static_cast<size_t>(l)]; }

// The built-in name tables (name_tables.cc). On a match fills the limb and head
// landmarks (pelvis and chest are derived later) and sets *method to the
// convention's name; returns false when no table covers the skeleton.
bool MatchNameTables(const Rig& rig, LandmarkSet* landmarks, std::string* method);

// Topology plus name cues (topology_mapper.cc). Fills the same landmarks as
// MatchNameTables and sets *how to the method's name ("topology", or how the
// geometry was read when the rest pose does not stand); on failure returns
// InvalidArgument saying what is missing.
Status MapByTopology(const Rig& rig, LandmarkSet* landmarks, std::string* how);

}  // namespace motiondb::body
