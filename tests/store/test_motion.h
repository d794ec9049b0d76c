// Small motions built in code for store tests (no files, no importer).
#pragma once

#include <cmath>

#include "motiondb/motion.h"

namespace motiondb::testing {

// A 3-joint chain (root with 6 channels, two 3-channel joints) whose values
// depend on `seed`, so different seeds give different content.
inline Motion MakeTestMotion(uint32_t frames, uint32_t seed = 1) {
  Motion m;
  m.frame_time = 1.0 / 30.0;
  Joint root;
  root.name = "Hips";
  root.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                   Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  Joint spine;
  spine.name = "Spine";
  spine.parent = 0;
  spine.offset = {0, 10, 0};
  spine.channels = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  Joint head;
  head.name = "Head";
  head.parent = 1;
  head.offset = {0, 12.5, 0.25};
  head.channels = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  head.end_site = std::array<double, 3>{0, 5, 0};
  m.skeleton.joints = {root, spine, head};
  m.frame_count = frames;
  const size_t c = m.channel_count();
  m.values.resize(frames * c);
  for (uint32_t f = 0; f < frames; ++f)
    for (size_t k = 0; k < c; ++k)
      m.values[f * c + k] = static_cast<float>(std::sin(0.05 * f * (k + 1) + seed) * (10 + k) + 0.001 * seed);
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
