// Fuzz target for ReadMappingFile (and, when it parses, MapSkeleton with the
// result on a small fixed human skeleton): any bytes must give OK or an
// InvalidArgument naming "fuzz.map:<line>", never a crash, hang or leak.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "engine/body/body_map.h"

namespace {

motiondb::Skeleton MakeHuman() {
  using motiondb::Joint;
  motiondb::Skeleton s;
  auto add = [&](const char* name, int parent, double x, double y, double z) {
    Joint j;
    j.name = name;
    j.parent = parent;
    j.offset = {x, y, z};
    j.channels = {motiondb::Channel::kZrotation, motiondb::Channel::kXrotation, motiondb::Channel::kYrotation};
    s.joints.push_back(j);
    return static_cast<int>(s.joints.size()) - 1;
  };
  int hips = add("Hips", -1, 0, 95, 0);
  int spine = add("Spine", hips, 0, 20, 0);
  int chest = add("Chest", spine, 0, 20, 0);
  int neck = add("Neck", chest, 0, 5, 0);
  add("Head", neck, 0, 12, 0);
  for (double x : {1.0, -1.0}) {
    int t = add(x > 0 ? "LeftThigh" : "RightThigh", hips, 9 * x, -5, 0);
    int k = add(x > 0 ? "LeftShin" : "RightShin", t, 0, -43, 0);
    int f = add(x > 0 ? "LeftFoot" : "RightFoot", k, 0, -42, 0);
    add(x > 0 ? "LeftToe" : "RightToe", f, 0, -5, 12);
    int u = add(x > 0 ? "LeftUpperArm" : "RightUpperArm", chest, 18 * x, 5, 0);
    int e = add(x > 0 ? "LeftForeArm" : "RightForeArm", u, 29 * x, 0, 0);
    add(x > 0 ? "LeftHand" : "RightHand", e, 25 * x, 0, 0);
  }
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const motiondb::Skeleton kHuman = MakeHuman();
  std::string_view text(reinterpret_cast<const char*>(data), size);
  motiondb::body::MappingOverride o;
  motiondb::Status st = motiondb::body::ReadMappingFile(text, "fuzz.map", &o);
  if (!st.ok()) {
    if (!st.IsInvalidArgument() || st.message().rfind("fuzz.map:", 0) != 0) std::abort();
    return 0;
  }
  motiondb::body::BodyMap map;
  st = motiondb::body::MapSkeleton(kHuman, &o, &map);
  if (!st.ok() && !st.IsInvalidArgument()) std::abort();
  if (st.ok()) (void)motiondb::body::DescribeMapping(kHuman, map);
  return 0;
}
