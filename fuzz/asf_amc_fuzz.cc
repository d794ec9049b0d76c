// libFuzzer target: the input is "<asf text>\n@@AMC@@\n<amc text>" (no
// separator: all ASF). ReadAsf and ReadAmc must never crash or hang; on
// success WriteAsf/WriteAmc and a re-read must give the same values bit for bit,
// and WriteBvh of the motion must read back.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "engine/io/import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motiondb;
  io::ImportLimits limits;
  limits.max_joints = 256;
  limits.max_depth = 64;
  limits.max_values = 1 << 20;
  std::string_view input(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSeparator = "\n@@AMC@@\n";
  size_t cut = input.find(kSeparator);
  std::string_view asf = input.substr(0, cut);
  std::string_view amc = cut == std::string_view::npos ? std::string_view() : input.substr(cut + kSeparator.size());
  Skeleton skeleton;
  if (!io::ReadAsf(asf, "fuzz.asf", limits, &skeleton).ok()) return 0;
  Motion m;
  if (!io::ReadAmc(amc, "fuzz.amc", skeleton, limits, &m).ok()) return 0;
  Motion back;
  if (!io::ReadAmc(io::WriteAmc(m, 0, m.frame_count), "written.amc", skeleton, limits, &back).ok())
    std::abort();
  if (back.values.size() != m.values.size()) std::abort();
  if (!m.values.empty() &&
      std::memcmp(back.values.data(), m.values.data(), m.values.size() * sizeof(float)) != 0)
    std::abort();
  Skeleton again;
  if (!io::ReadAsf(io::WriteAsf(skeleton), "written.asf", limits, &again).ok()) std::abort();
  if (again.joints.size() != skeleton.joints.size()) std::abort();
  Motion bvh;
  if (!io::ReadBvh(io::WriteBvh(m, 0, m.frame_count), "written.bvh", limits, &bvh).ok()) std::abort();
  return 0;
}
