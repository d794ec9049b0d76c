#include "engine/io/asf_to_bvh.h"

#include <algorithm>

#include "engine/core/rotation.h"

namespace motiondb::io {

namespace {

bool HasPosition(const Joint& j) {
  return std::any_of(j.channels.begin(), j.channels.end(), [](Channel c) { return !IsRotation(c); });
}
bool HasRotation(const Joint& j) {
  return std::any_of(j.channels.begin(), j.channels.end(), [](Channel c) { return IsRotation(c); });
}

}  // namespace

Motion ConvertAsfToBvhConvention(const Motion& motion, uint32_t begin, uint32_t end) {
  const Skeleton& src = motion.skeleton;
  Motion out;
  out.source = SourceFormat::kBvh;
  out.frame_time = motion.frame_time;
  out.frame_count = end - begin;
  out.skeleton.name = src.name;
  out.skeleton.length_unit = src.length_unit;
  out.skeleton.angles_in_radians = false;
  for (const Joint& j : src.joints) {
    Joint b;
    b.name = j.name;
    b.parent = j.parent;
    b.offset = j.offset;
    b.end_site = j.end_site;
    if (HasPosition(j))
      b.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
    if (HasRotation(j)) {
      for (Channel c : {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation})
        b.channels.push_back(c);
    }
    out.skeleton.joints.push_back(std::move(b));
  }
  out.values.reserve(static_cast<size_t>(out.frame_count) * out.channel_count());
  for (uint32_t f = begin; f < end; ++f) {
    const float* frame = motion.frame(f).data();
    for (const Joint& j : src.joints) {
      if (HasPosition(j)) {
        Eigen::Vector3d t = LocalTranslation(j, frame);
        for (int a = 0; a < 3; ++a) out.values.push_back(static_cast<float>(t[a]));
      }
      if (HasRotation(j)) {
        std::array<double, 3> e = EulerZxyDegrees(LocalRotation(src, j, frame));
        for (int a : {2, 0, 1}) out.values.push_back(static_cast<float>(e[static_cast<size_t>(a)]));
      }
      frame += j.channels.size();
    }
  }
  return out;
}

}  // namespace motiondb::io
