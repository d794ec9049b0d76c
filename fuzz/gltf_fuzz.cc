// libFuzzer target: ReadGltf on arbitrary bytes (GLB or glTF JSON) must never
// crash, hang or allocate without bound; what it accepts must be a sane
// Motion (values finite, frames x channels of them), and writing its first
// frames with WriteGltf and reading them back must give the same skeleton
// and frame count. External buffers are never found (the base directory does
// not exist), so every run depends on the input bytes alone.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "engine/io/gltf.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motiondb;
  // Small limits keep each run fast; the bounds logic is what is under test.
  // Posing costs frames x joints twice, and frames x channels may reach
  // max_values: at 2^18 an animation of ~30 joints took 1 s under the
  // sanitizers (a timeout); 2^16 keeps the worst input near a quarter of it.
  io::GltfReadOptions options;
  options.limits.max_file_bytes = 1 << 20;
  options.limits.max_joints = 256;
  options.limits.max_depth = 64;
  options.limits.max_values = 1 << 16;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::vector<io::ImportedCapture> captures;
  if (!io::ReadGltf(bytes, "fuzz.glb", "/nonexistent/motiondb-fuzz", options, &captures).ok()) return 0;
  if (captures.empty()) std::abort();
  for (const io::ImportedCapture& c : captures) {
    const Motion& m = c.motion;
    if (m.skeleton.joints.empty() || m.frame_count == 0) std::abort();
    if (m.values.size() != size_t{m.frame_count} * m.channel_count()) std::abort();
    for (float v : m.values)
      if (!std::isfinite(v)) std::abort();
    if (!(m.frame_time > 0) || !std::isfinite(m.frame_time)) std::abort();
    std::string written;
    io::GltfWriteOptions write;
    write.scale = 1;
    const uint32_t frames = m.frame_count < 16 ? m.frame_count : 16;
    if (!io::WriteGltf(m, 0, frames, write, &written).ok()) std::abort();
    std::vector<io::ImportedCapture> back;
    if (!io::ReadGltf(written, "written.glb", "", io::GltfReadOptions(), &back).ok()) std::abort();
    if (back.size() != 1 || back[0].motion.frame_count != frames) std::abort();
    if (back[0].motion.skeleton.joints.size() != m.skeleton.joints.size()) std::abort();
  }
  return 0;
}
