// WriteAsf / WriteAmc: the lossless export of ASF/AMC captures (import.h).
//
// Everything ReadAsf stored reversed (rotation channel and axis orders,
// acclaim.h) is reversed back, so the files list dofs and orders as the
// original did. A bone's direction and length come back from the offset its
// children share (or its end site): equal geometry, not the original digits.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/io/acclaim.h"
#include "engine/io/import.h"
#include "engine/io/number_text.h"

namespace motiondb::io {

namespace {

void AppendNumbers(std::string* out, std::span<const double> v) {
  for (double x : v) {
    out->push_back(' ');
    AppendDouble(out, x);
  }
}

void AppendChannels(std::string* out, const std::vector<Channel>& stored, bool upper) {
  for (Channel c : ReverseRotationOrder(stored)) {
    out->push_back(' ');
    out->append(AcclaimChannelName(c, upper));
  }
}

// The vector from joint j to the end of its bone.
std::array<double, 3> BoneVector(const Skeleton& skeleton, size_t j) {
  for (size_t k = j + 1; k < skeleton.joints.size(); ++k)
    if (skeleton.joints[k].parent == static_cast<int>(j)) return skeleton.joints[k].offset;
  return skeleton.joints[j].end_site.value_or(std::array<double, 3>{});
}

void WriteBone(std::string* out, const Skeleton& skeleton, size_t j) {
  const Joint& joint = skeleton.joints[j];
  std::array<double, 3> v = BoneVector(skeleton, j);
  // Scaled so that squaring cannot overflow for lengths near DBL_MAX.
  double scale = std::max({std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])});
  double length = 0;
  if (scale > 0) {
    double x = v[0] / scale, y = v[1] / scale, z = v[2] / scale;
    length = scale * std::sqrt(x * x + y * y + z * z);
    // Past DBL_MAX / sqrt(3) the unit-direction form cannot be written; a
    // non-unit direction keeps direction * length equal.
    if (!std::isfinite(length)) length = scale;
  }
  std::array<double, 3> direction{};
  if (length > 0) direction = {v[0] / length, v[1] / length, v[2] / length};
  out->append("  begin\n    id ");
  out->append(std::to_string(j));
  out->append("\n    name ");
  out->append(joint.name);
  out->append("\n    direction");
  AppendNumbers(out, direction);
  out->append("\n    length ");
  AppendDouble(out, length);
  out->append("\n    axis");
  AppendNumbers(out, joint.axis);
  out->push_back(' ');
  out->append(ReverseAxisOrder(joint.axis_order));
  out->push_back('\n');
  if (!joint.channels.empty()) {
    out->append("    dof");
    AppendChannels(out, joint.channels, false);
    out->push_back('\n');
  }
  out->append("  end\n");
}

}  // namespace

std::string WriteAsf(const Skeleton& skeleton) {
  std::string out = "# written by motiondb\n:version 1.10\n:name ";
  out.append(skeleton.name.empty() ? "motiondb" : skeleton.name);
  out.append("\n:units\n  mass 1.0\n  length ");
  AppendDouble(&out, skeleton.length_unit);
  out.append(skeleton.angles_in_radians ? "\n  angle rad\n" : "\n  angle deg\n");
  if (skeleton.joints.empty()) return out;
  const Joint& root = skeleton.joints[0];
  out.append(":root\n  order");
  AppendChannels(&out, root.channels, true);
  out.append("\n  axis ");
  out.append(ReverseAxisOrder(root.axis_order));
  out.append("\n  position");
  AppendNumbers(&out, root.offset);
  out.append("\n  orientation");
  AppendNumbers(&out, root.axis);
  out.append("\n:bonedata\n");
  for (size_t j = 1; j < skeleton.joints.size(); ++j) WriteBone(&out, skeleton, j);
  out.append(":hierarchy\n  begin\n");
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    std::string line = "    " + skeleton.joints[j].name;
    bool any = false;
    for (size_t k = j + 1; k < skeleton.joints.size(); ++k) {
      if (skeleton.joints[k].parent != static_cast<int>(j)) continue;
      line += ' ' + skeleton.joints[k].name;
      any = true;
    }
    if (any) out.append(line + "\n");
  }
  out.append("  end\n");
  return out;
}

std::string WriteAmc(const Motion& motion, uint32_t begin, uint32_t end) {
  const Skeleton& skeleton = motion.skeleton;
  std::string out = "# written by motiondb\n:FULLY-SPECIFIED\n";
  out.append(skeleton.angles_in_radians ? ":RADIANS\n" : ":DEGREES\n");
  // Only a rate other than the AMC default needs saying (and readers that do
  // not know the keyword are spared it for CMU captures).
  if (motion.frame_time > 0 && std::fabs(1.0 / motion.frame_time - kDefaultAmcFramesPerSecond) > 1e-9) {
    out.append(":SAMPLES-PER-SECOND ");
    AppendDouble(&out, 1.0 / motion.frame_time);
    out.push_back('\n');
  }
  // Per joint: its file-order value i is stored at slot[i].
  std::vector<std::vector<size_t>> slots(skeleton.joints.size());
  for (size_t j = 0; j < skeleton.joints.size(); ++j)
    slots[j] = AcclaimSlots(ReverseRotationOrder(skeleton.joints[j].channels));
  for (uint32_t f = begin; f < end; ++f) {
    out.append(std::to_string(f - begin + 1));
    out.push_back('\n');
    const float* frame = motion.frame(f).data();
    for (size_t j = 0; j < skeleton.joints.size(); ++j) {
      const Joint& joint = skeleton.joints[j];
      if (!joint.channels.empty()) {
        out.append(joint.name);
        for (size_t slot : slots[j]) {
          out.push_back(' ');
          AppendFloat(&out, frame[slot]);
        }
        out.push_back('\n');
      }
      frame += joint.channels.size();
    }
  }
  return out;
}

}  // namespace motiondb::io
