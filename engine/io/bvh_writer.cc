// WriteBvh: Motion -> BVH text.
//
// Joints are written depth-first from the root, children in index order; when
// the skeleton's own order is not that order (a generator listing joints
// breadth-first, say) each frame's values are permuted to match, so the text is
// always a valid BVH of the same motion. Numbers are printed shortest
// round-trip (number_text.h), which makes ReadBvh(WriteBvh(m)) bit-exact.
//
// ASF/AMC motions cannot be written channel for channel: BVH has no axis frames
// and composes Euler angles the other way round. They are first converted by
// ConvertAsfToBvhConvention (asf_to_bvh.h), which changes the values; WriteAmc
// and WriteAsf are the lossless export.
#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include "engine/io/asf_to_bvh.h"
#include "engine/io/import.h"
#include "engine/io/number_text.h"

namespace motiondb::io {

namespace {

// Joint indices in depth-first preorder; `closes[i]` is how many blocks end
// after the i-th joint written (its own and those of ancestors it finishes).
struct WriteOrder {
  std::vector<int> joints;
  std::vector<int> depth;
  bool identity = true;
};

WriteOrder DepthFirstOrder(const Skeleton& skeleton) {
  const int n = static_cast<int>(skeleton.joints.size());
  std::vector<std::vector<int>> children(static_cast<size_t>(n));
  std::vector<int> roots;
  for (int j = 0; j < n; ++j) {
    int p = skeleton.joints[static_cast<size_t>(j)].parent;
    if (p >= 0 && p < n && p != j) children[static_cast<size_t>(p)].push_back(j);
    else roots.push_back(j);
  }
  WriteOrder order;
  std::vector<std::pair<int, int>> stack;  // (joint, depth), iterative: no recursion limit
  for (auto r = roots.rbegin(); r != roots.rend(); ++r) stack.push_back({*r, 0});
  while (!stack.empty()) {
    auto [j, d] = stack.back();
    stack.pop_back();
    order.joints.push_back(j);
    order.depth.push_back(d);
    const auto& kids = children[static_cast<size_t>(j)];
    for (auto k = kids.rbegin(); k != kids.rend(); ++k) stack.push_back({*k, d + 1});
  }
  for (size_t i = 0; i < order.joints.size(); ++i)
    if (order.joints[i] != static_cast<int>(i)) order.identity = false;
  return order;
}

// Indentation is for people; past human-scale depth it would make the text
// quadratic in the depth (10^5 nested joints = 10^10 tabs), so it stops growing.
constexpr int kMaxIndent = 32;

void Indent(std::string* out, int depth) {
  out->append(static_cast<size_t>(std::min(depth, kMaxIndent)), '\t');
}

void AppendTriple(std::string* out, const std::array<double, 3>& v) {
  for (double x : v) {
    out->push_back(' ');
    AppendDouble(out, x);
  }
}

void WriteJointHeader(std::string* out, const Joint& joint, int depth) {
  Indent(out, depth);
  out->append(depth == 0 ? "ROOT " : "JOINT ");
  out->append(joint.name);
  out->push_back('\n');
  Indent(out, depth);
  out->append("{\n");
  Indent(out, depth + 1);
  out->append("OFFSET");
  AppendTriple(out, joint.offset);
  out->push_back('\n');
  Indent(out, depth + 1);
  out->append("CHANNELS ");
  out->append(std::to_string(joint.channels.size()));
  for (Channel c : joint.channels) {
    out->push_back(' ');
    out->append(ChannelName(c));
  }
  out->push_back('\n');
}

void WriteJointFooter(std::string* out, const Joint& joint, int depth) {
  if (joint.end_site) {
    Indent(out, depth + 1);
    out->append("End Site\n");
    Indent(out, depth + 1);
    out->append("{\n");
    Indent(out, depth + 2);
    out->append("OFFSET");
    AppendTriple(out, *joint.end_site);
    out->push_back('\n');
    Indent(out, depth + 1);
    out->append("}\n");
  }
  Indent(out, depth);
  out->append("}\n");
}

void WriteHierarchy(std::string* out, const Skeleton& skeleton, const WriteOrder& order) {
  out->append("HIERARCHY\n");
  std::vector<int> open;  // indices into order of the joints whose block is open
  for (size_t i = 0; i < order.joints.size(); ++i) {
    while (!open.empty() && order.depth[static_cast<size_t>(open.back())] >= order.depth[i]) {
      size_t o = static_cast<size_t>(open.back());
      WriteJointFooter(out, skeleton.joints[static_cast<size_t>(order.joints[o])], order.depth[o]);
      open.pop_back();
    }
    WriteJointHeader(out, skeleton.joints[static_cast<size_t>(order.joints[i])], order.depth[i]);
    open.push_back(static_cast<int>(i));
  }
  while (!open.empty()) {
    size_t o = static_cast<size_t>(open.back());
    WriteJointFooter(out, skeleton.joints[static_cast<size_t>(order.joints[o])], order.depth[o]);
    open.pop_back();
  }
}

// For each written channel, its index in the motion's frame.
std::vector<size_t> ChannelPermutation(const Skeleton& skeleton, const WriteOrder& order) {
  std::vector<size_t> perm;
  perm.reserve(skeleton.channel_count());
  for (int j : order.joints) {
    size_t first = skeleton.channel_offset(static_cast<size_t>(j));
    for (size_t c = 0; c < skeleton.joints[static_cast<size_t>(j)].channels.size(); ++c)
      perm.push_back(first + c);
  }
  return perm;
}

std::string WriteBvhChannels(const Motion& motion, uint32_t begin, uint32_t end) {
  const Skeleton& skeleton = motion.skeleton;
  WriteOrder order = DepthFirstOrder(skeleton);
  std::string out;
  const size_t n = motion.channel_count();
  // About 10 bytes per value ("-123.4567 "); one reservation avoids regrowth.
  out.reserve(1024 + skeleton.joints.size() * 96 + static_cast<size_t>(end - begin) * n * 10);
  WriteHierarchy(&out, skeleton, order);
  out.append("MOTION\nFrames: ");
  out.append(std::to_string(end - begin));
  out.append("\nFrame Time: ");
  AppendDouble(&out, motion.frame_time);
  out.push_back('\n');
  std::vector<size_t> perm;
  if (!order.identity) perm = ChannelPermutation(skeleton, order);
  for (uint32_t f = begin; f < end; ++f) {
    std::span<const float> frame = motion.frame(f);
    for (size_t c = 0; c < n; ++c) {
      if (c > 0) out.push_back(' ');
      AppendFloat(&out, frame[order.identity ? c : perm[c]]);
    }
    out.push_back('\n');
  }
  return out;
}

}  // namespace

std::string WriteBvh(const Motion& motion, uint32_t begin, uint32_t end) {
  if (motion.source == SourceFormat::kAsfAmc) {
    Motion converted = ConvertAsfToBvhConvention(motion, begin, end);
    return WriteBvhChannels(converted, 0, converted.frame_count);
  }
  return WriteBvhChannels(motion, begin, end);
}

}  // namespace motiondb::io
