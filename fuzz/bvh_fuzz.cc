// libFuzzer target: ReadBvh on arbitrary bytes must never crash, hang or
// allocate without bound; on success WriteBvh and a re-read must give the same
// values bit for bit (and the same skeleton shape).
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "engine/io/import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motiondb;
  // Small limits keep each run fast; the bounds logic is what is under test.
  io::ImportLimits limits;
  limits.max_joints = 256;
  limits.max_depth = 64;
  limits.max_values = 1 << 20;
  std::string_view text(reinterpret_cast<const char*>(data), size);
  Motion m;
  if (!io::ReadBvh(text, "fuzz.bvh", limits, &m).ok()) return 0;
  std::string written = io::WriteBvh(m, 0, m.frame_count);
  Motion back;
  Status s = io::ReadBvh(written, "written.bvh", limits, &back);
  if (!s.ok()) std::abort();
  if (back.skeleton.joints.size() != m.skeleton.joints.size()) std::abort();
  if (back.frame_count != m.frame_count || back.frame_time != m.frame_time) std::abort();
  if (back.values.size() != m.values.size()) std::abort();
  if (!m.values.empty() &&
      std::memcmp(back.values.data(), m.values.data(), m.values.size() * sizeof(float)) != 0)
    std::abort();
  for (size_t j = 0; j < m.skeleton.joints.size(); ++j) {
    if (back.skeleton.joints[j].name != m.skeleton.joints[j].name) std::abort();
    if (back.skeleton.joints[j].offset != m.skeleton.joints[j].offset) std::abort();
    if (back.skeleton.joints[j].channels != m.skeleton.joints[j].channels) std::abort();
  }
  return 0;
}
