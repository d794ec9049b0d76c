// Small motions built in code for store tests (no files, no importer).
#pragma once

#include <array>
#include <cmath>

#include "motiondb/motion.h"

namespace motiondb::testing {

// A small humanoid (CMU/Mixamo joint names, so it maps onto the body) whose
// values depend on `seed`, so different seeds give different content.
inline Motion MakeTestMotion(uint32_t frames, uint32_t seed = 1) {
  Motion m;
  m.frame_time = 1.0 / 30.0;
  struct Spec {
    const char* name;
    int parent;
    std::array<double, 3> offset;
  };
  const Spec specs[] = {
      {"Hips", -1, {0, 95, 0}},          {"Spine", 0, {0, 10, 0}},          {"Chest", 1, {0, 25, 0}},
      {"Neck", 2, {0, 15, 0}},           {"Head", 3, {0, 10, 0}},           {"LeftShoulder", 2, {4, 12, 0}},
      {"LeftArm", 5, {14, 0, 0}},        {"LeftForeArm", 6, {28, 0, 0}},    {"LeftHand", 7, {25, 0, 0}},
      {"RightShoulder", 2, {-4, 12, 0}}, {"RightArm", 9, {-14, 0, 0}},      {"RightForeArm", 10, {-28, 0, 0}},
      {"RightHand", 11, {-25, 0, 0}},    {"LeftUpLeg", 0, {9, -5, 0}},      {"LeftLeg", 13, {0, -42, 0}},
      {"LeftFoot", 14, {0, -41, 0}},     {"LeftToeBase", 15, {0, -6, 13}},  {"RightUpLeg", 0, {-9, -5, 0}},
      {"RightLeg", 17, {0, -42, 0}},     {"RightFoot", 18, {0, -41, 0}},    {"RightToeBase", 19, {0, -6, 13}},
  };
  for (const Spec& s : specs) {
    Joint j;
    j.name = s.name;
    j.parent = s.parent;
    j.offset = s.offset;
    if (s.parent < 0)
      j.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
    j.channels.insert(j.channels.end(), {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation});
    m.skeleton.joints.push_back(j);
  }
  m.skeleton.joints[4].end_site = std::array<double, 3>{0, 12.5, 0.25};
  m.frame_count = frames;
  const size_t c = m.channel_count();
  m.values.resize(frames * c);
  for (uint32_t f = 0; f < frames; ++f)
    for (size_t k = 0; k < c; ++k)
      m.values[f * c + k] = static_cast<float>(std::sin(0.05 * f * (k % 7 + 1) + seed) * (5 + k % 11) + 0.001 * seed);
  return m;
}

}  // namespace motiondb::testing

#include "motiondb/options.h"

namespace motiondb::testing {

inline IngestOptions Named(std::string name, Tags tags = {}) {
  IngestOptions o;
  o.name = std::move(name);
  o.tags = std::move(tags);
  return o;
}
inline OpenOptions Creating() {
  OpenOptions o;
  o.create_if_missing = true;
  return o;
}
inline OpenOptions ReadOnly() {
  OpenOptions o;
  o.read_only = true;
  return o;
}

}  // namespace motiondb::testing
