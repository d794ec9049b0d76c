#include "engine/body/rig.h"

#include <algorithm>
#include <string>

#include "engine/core/rotation.h"

namespace motiondb::body {

namespace {

// Offsets are printed with about five significant digits; a bone shorter than
// a thousandth of the body (about 2 mm on a 1.8 m actor) is a zero-length
// helper such as CMU's LHipJoint, never an anatomical segment.
constexpr double kCoincideFraction = 1e-3;

Status CheckParents(const Skeleton& s) {
  if (s.joints.empty()) return Status::InvalidArgument("skeleton has no joints");
  for (size_t j = 0; j < s.joints.size(); ++j) {
    int p = s.joints[j].parent;
    bool ok = j == 0 ? p == -1 : (p >= 0 && static_cast<size_t>(p) < j);
    if (!ok)
      return Status::InvalidArgument("joint '" + s.joints[j].name + "' has an invalid parent " +
                                     std::to_string(p));
  }
  return Status::OK();
}

// Zero rotations, position channels set to the joint's own offset.
std::vector<float> RestFrame(const Skeleton& s) {
  std::vector<float> frame;
  frame.reserve(s.channel_count());
  for (const Joint& j : s.joints)
    for (Channel c : j.channels)
      frame.push_back(IsRotation(c) ? 0.0f : static_cast<float>(j.offset[static_cast<size_t>(ChannelAxis(c))]));
  return frame;
}

void EulerTour(Rig* rig) {
  const int n = rig->size();
  rig->enter.assign(static_cast<size_t>(n), 0);
  rig->leave.assign(static_cast<size_t>(n), 0);
  int clock = 0;
  std::vector<std::pair<int, size_t>> stack = {{0, 0}};
  rig->enter[0] = clock++;
  while (!stack.empty()) {
    auto& [j, next] = stack.back();
    const auto& kids = rig->children[static_cast<size_t>(j)];
    if (next < kids.size()) {
      int c = kids[next++];
      rig->enter[static_cast<size_t>(c)] = clock++;
      stack.push_back({c, 0});
    } else {
      rig->leave[static_cast<size_t>(j)] = clock++;
      stack.pop_back();
    }
  }
}

Status CheckValues(const Motion& m) {
  const size_t channels = m.skeleton.channel_count();
  if (m.values.size() != static_cast<size_t>(m.frame_count) * channels)
    return Status::InvalidArgument("motion has " + std::to_string(m.values.size()) + " values, not " +
                                   std::to_string(m.frame_count) + " frames x " + std::to_string(channels) +
                                   " channels");
  return Status::OK();
}

// kPoseSamples frames spread evenly over the take, first and last included.
std::vector<Pose> SampleFrames(const Motion& m) {
  std::vector<Pose> poses;
  if (m.frame_count == 0) return poses;
  const uint32_t n = std::min<uint32_t>(m.frame_count, kPoseSamples);
  poses.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t f = n == 1 ? 0 : static_cast<uint32_t>(uint64_t{i} * (m.frame_count - 1) / (n - 1));
    ForwardKinematics(m.skeleton, m.frame(f), &poses[i]);
  }
  return poses;
}

}  // namespace

int Rig::Lca(int a, int b) const {
  while (!IsAncestor(a, b)) a = parent(a);
  return a;
}

double Rig::TreeDistance(int a, int b) const {
  const auto d = [&](int j) { return root_distance[static_cast<size_t>(j)]; };
  return d(a) + d(b) - 2 * d(Lca(a, b));
}

std::vector<int> Rig::PathBetween(int top, int bottom) const {
  std::vector<int> path;
  for (int j = bottom; j >= 0 && j != top; j = parent(j)) path.push_back(j);
  if (!path.empty()) path.erase(path.begin());  // drop `bottom` itself
  std::reverse(path.begin(), path.end());
  return path;
}

Status BuildRig(const Skeleton& skeleton, const Motion* motion, Rig* out) {
  MOTIONDB_RETURN_IF_ERROR(CheckParents(skeleton));
  if (motion != nullptr) MOTIONDB_RETURN_IF_ERROR(CheckValues(*motion));
  const size_t n = skeleton.joints.size();
  Rig& rig = *out;
  rig = Rig();
  rig.skeleton = &skeleton;
  rig.children.resize(n);
  rig.depth.assign(n, 0);
  rig.names.resize(n);
  rig.excluded.assign(n, false);
  for (size_t j = 0; j < n; ++j) {
    rig.names[j] = AnalyzeJointName(skeleton.joints[j].name);
    int p = skeleton.joints[j].parent;
    bool ignored = rig.names[j].cls == NameClass::kIgnoredSubtree;
    if (p >= 0) {
      rig.children[static_cast<size_t>(p)].push_back(static_cast<int>(j));
      rig.depth[j] = rig.depth[static_cast<size_t>(p)] + 1;
      ignored = ignored || rig.excluded[static_cast<size_t>(p)];
    }
    rig.excluded[j] = ignored;
  }
  EulerTour(&rig);

  ForwardKinematics(skeleton, RestFrame(skeleton), &rig.rest_pose);
  rig.rest = rig.rest_pose.position;
  if (motion != nullptr) rig.frames = SampleFrames(*motion);

  // A bone's length is the same in every pose; parents come first.
  rig.bone.assign(n, 0.0);
  rig.root_distance.assign(n, 0.0);
  for (size_t j = 1; j < n; ++j) {
    const size_t p = static_cast<size_t>(skeleton.joints[j].parent);
    rig.bone[j] = (rig.rest[j] - rig.rest[p]).norm();
    rig.root_distance[j] = rig.root_distance[p] + rig.bone[j];
  }
  // Parents come before children, so one backward sweep computes reach.
  rig.reach.assign(n, 0.0);
  for (size_t j = n; j-- > 1;) {
    if (rig.excluded[j]) continue;
    size_t p = static_cast<size_t>(skeleton.joints[j].parent);
    rig.reach[p] = std::max(rig.reach[p], rig.BranchLength(static_cast<int>(j)));
  }
  int branch = 0;
  for (;;) {
    int body_kids = 0, only = -1;
    for (int c : rig.children[static_cast<size_t>(branch)])
      if (!rig.excluded[static_cast<size_t>(c)]) ++body_kids, only = c;
    if (body_kids != 1) break;
    branch = only;
  }
  rig.scale = rig.reach[static_cast<size_t>(branch)];
  rig.coincide_tolerance = kCoincideFraction * rig.scale;
  return Status::OK();
}

}  // namespace motiondb::body
