// DescribeMapping: the table `motiondb skeleton FILE` prints.
#include <sstream>

#include "engine/body/body_map.h"
#include "engine/body/joint_names.h"
#include "motiondb/printable.h"

namespace motiondb::body {

namespace {

std::string Pad(std::string_view s, size_t width) {
  std::string out(s);
  if (out.size() < width) out.append(width - out.size(), ' ');
  return out;
}

// Joint names are the file's bytes: escaped so that none can act on a terminal.
std::string NameOf(const Skeleton& s, int j) { return Printable(s.joints[static_cast<size_t>(j)].name); }

}  // namespace

std::string DescribeMapping(const Skeleton& skeleton, const BodyMap& map) {
  std::ostringstream os;
  os << "method: " << map.method << "\n\n" << Pad("leaf", 12) << "joints\n";
  for (int i = 0; i < kLeafCount; ++i) {
    const auto& joints = map.leaf_joints[static_cast<size_t>(i)];
    os << Pad(NodeName(static_cast<Node>(i + kFirstLeaf)), 12);
    for (size_t k = 0; k < joints.size(); ++k) os << (k ? ", " : "") << NameOf(skeleton, joints[k]);
    os << (joints.empty() ? "(none)\n" : "\n");
  }
  os << '\n' << Pad("landmark", 17) << "joint\n";
  for (int i = 0; i < kLandmarkCount; ++i) {
    int j = map.landmarks[static_cast<size_t>(i)];
    os << Pad(LandmarkName(static_cast<Landmark>(i)), 17) << (j >= 0 ? NameOf(skeleton, j) : "(none)")
       << '\n';
  }
  os << "\nignored (" << map.ignored.size() << ")";
  for (size_t k = 0; k < map.ignored.size(); ++k) {
    const std::string name = NameOf(skeleton, map.ignored[k]);
    JointName cue = AnalyzeJointName(skeleton.joints[static_cast<size_t>(map.ignored[k])].name);
    os << (k ? ", " : ": ") << name;
    if (!cue.why.empty()) os << " (" << cue.why << ")";
  }
  os << '\n';
  return os.str();
}

}  // namespace motiondb::body
