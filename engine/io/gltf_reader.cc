// ReadGltf: a skinned, animated glTF -> one Motion per animation.
//
// The skeleton of a skin is its joints plus every node between them and their
// lowest common ancestor (the root joint). Each frame, every node on that
// chain (and above the root) is posed from its sampled TRS and composed into
// world transforms, so transforms above the root (an "Armature" node, its
// scale, its own animation) and scale anywhere are baked in: the stored
// skeleton is in the scene's world units and its positions are the world
// positions of the joints.
//
// The channels are BVH's, relative to the rest pose (the nodes' own TRS):
// with G_j the world rotation of joint j and G0_j its rest value, the joint's
// frame is re-based to G'_j = G_j G0_j^-1 (identity at rest, like a BVH
// joint); its local rotation is G'_p^-1 G'_j, stored as Z X Y Euler degrees
// continuous from frame to frame, and its local translation is
// G'_p^-1 (p_j - p_p), which is the rest offset unless something moves it
// (then the joint gets position channels). docs/gltf.md has the contract.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include "engine/core/rotation.h"
#include "engine/io/gltf.h"
#include "engine/io/gltf_model.h"
#include "engine/io/gltf_tracks.h"

namespace motiondb::io {

namespace {

using namespace gltf;

// A node's transform: TRS, or (never animated) a matrix.
struct Local {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  bool has_matrix = false;
  Eigen::Affine3d matrix = Eigen::Affine3d::Identity();

  Eigen::Affine3d Affine() const {
    if (has_matrix) return matrix;
    return Eigen::Translation3d(t) * r * Eigen::Scaling(s);
  }
  // The rotation part, scale ignored (of a matrix: its polar rotation).
  Eigen::Quaterniond Rotation() const { return has_matrix ? Eigen::Quaterniond(matrix.rotation()) : r; }
};

Local DefaultLocal(const tinygltf::Node& node) {
  Local l;
  if (node.matrix.size() == 16) {
    l.has_matrix = true;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) l.matrix.matrix()(r, c) = node.matrix[static_cast<size_t>(c * 4 + r)];
    return l;
  }
  if (node.translation.size() == 3) l.t = {node.translation[0], node.translation[1], node.translation[2]};
  if (node.rotation.size() == 4)
    l.r = Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized();
  if (node.scale.size() == 3) l.s = {node.scale[0], node.scale[1], node.scale[2]};
  return l;
}

// A skin as a motiondb skeleton: joint i is node nodes[i], depth-first from
// the root; chain holds the root's ancestors (top down) and then nodes, so a
// node's chain parent always comes first.
struct Rig {
  std::vector<int> nodes;
  std::vector<int> parent;        // skeleton parent of joint i (-1 for the root)
  std::vector<int> chain;         // node indices
  std::vector<int> chain_parent;  // index into chain, -1 for the top
  size_t first_joint = 0;         // chain index of joint 0
  std::vector<int> sorted_chain;  // chain, sorted: the nodes whose animation moves a joint

  bool Moves(int node) const { return std::binary_search(sorted_chain.begin(), sorted_chain.end(), node); }
};

int CommonAncestor(const NodeTree& tree, int a, int b) {
  while (a >= 0 && b >= 0 && a != b) {
    if (tree.depth[static_cast<size_t>(a)] >= tree.depth[static_cast<size_t>(b)]) a = tree.parent[static_cast<size_t>(a)];
    else b = tree.parent[static_cast<size_t>(b)];
  }
  return a == b ? a : -1;
}

// Per-node scratch shared by the skins of a file, so that a file of many
// skins costs the size of their skeletons, not skins x nodes. Entries are
// back at -1 between uses.
struct RigScratch {
  std::vector<int> joint_of;  // node -> joint index while a rig is built; -2: a member not yet numbered
};

Status BuildRig(const tinygltf::Model& model, const NodeTree& tree, size_t skin, std::string_view source,
                const ImportLimits& limits, RigScratch* scratch, Rig* rig) {
  const std::vector<int>& joints = model.skins[skin].joints;
  const std::string what = "skin " + std::to_string(skin);
  if (joints.empty()) return Invalid(source, what + " has no joints");
  if (joints.size() > limits.max_joints)
    return Status::ResourceLimit(std::string(source) + ": " + what + " has more than " +
                                 std::to_string(limits.max_joints) + " joints");
  int root = joints[0];
  for (int j : joints) {
    root = CommonAncestor(tree, root, j);
    if (root < 0) return Invalid(source, what + ": its joints are in separate trees (no common ancestor)");
  }
  std::vector<int>& joint_of = scratch->joint_of;
  std::vector<int> members = {root};
  joint_of[static_cast<size_t>(root)] = -2;
  Status status;
  for (int j : joints) {
    for (int n = j; status.ok() && joint_of[static_cast<size_t>(n)] == -1; n = tree.parent[static_cast<size_t>(n)]) {
      joint_of[static_cast<size_t>(n)] = -2;
      members.push_back(n);
      if (members.size() > limits.max_joints)
        status = Status::ResourceLimit(std::string(source) + ": " + what + " has more than " +
                                       std::to_string(limits.max_joints) + " joints");
    }
  }
  *rig = Rig();
  if (status.ok()) {
    for (int n = tree.parent[static_cast<size_t>(root)]; n >= 0; n = tree.parent[static_cast<size_t>(n)])
      rig->chain.push_back(n);
    std::reverse(rig->chain.begin(), rig->chain.end());
    for (size_t i = 0; i < rig->chain.size(); ++i) rig->chain_parent.push_back(static_cast<int>(i) - 1);
    rig->first_joint = rig->chain.size();
    std::vector<int> stack = {root};
    while (!stack.empty()) {  // depth-first, children in file order
      const int n = stack.back();
      stack.pop_back();
      const int p = n == root ? -1 : joint_of[static_cast<size_t>(tree.parent[static_cast<size_t>(n)])];
      joint_of[static_cast<size_t>(n)] = static_cast<int>(rig->nodes.size());
      rig->nodes.push_back(n);
      rig->parent.push_back(p);
      rig->chain_parent.push_back(static_cast<int>(rig->first_joint) + p);  // p = -1: the root's parent
      rig->chain.push_back(n);
      const auto& kids = model.nodes[static_cast<size_t>(n)].children;
      for (auto k = kids.rbegin(); k != kids.rend(); ++k)
        if (joint_of[static_cast<size_t>(*k)] == -2) stack.push_back(*k);
    }
    rig->sorted_chain = rig->chain;
    std::sort(rig->sorted_chain.begin(), rig->sorted_chain.end());
  }
  for (int n : members) joint_of[static_cast<size_t>(n)] = -1;
  return status;
}

// Joint names: the node's, with blanks and control characters as '_' (BVH,
// which every capture can be exported to, splits names at blanks);
// "node<index>" when it has none, "<name>.<index>" when another joint of the
// skeleton has it too.
std::string CleanName(std::string name) {
  for (char& c : name)
    if (static_cast<unsigned char>(c) <= 0x20 || c == 0x7f) c = '_';
  return name;
}

std::vector<std::string> JointNames(const tinygltf::Model& model, const Rig& rig) {
  std::map<std::string, int> uses;
  for (int n : rig.nodes) ++uses[CleanName(model.nodes[static_cast<size_t>(n)].name)];
  std::vector<std::string> names;
  for (int n : rig.nodes) {
    const std::string name = CleanName(model.nodes[static_cast<size_t>(n)].name);
    if (name.empty()) names.push_back("node" + std::to_string(n));
    else if (uses[name] > 1) names.push_back(name + "." + std::to_string(n));
    else names.push_back(name);
  }
  return names;
}

// extras {"motiondb": {key: ...}} of a node or an animation, as motiondb's
// exporter writes them; null when absent.
const tinygltf::Value* MotiondbExtra(const tinygltf::Value& extras, const char* key) {
  if (!extras.IsObject() || !extras.Has("motiondb")) return nullptr;
  const tinygltf::Value& ours = extras.Get("motiondb");
  if (!ours.IsObject() || !ours.Has(key)) return nullptr;
  return &ours.Get(key);
}

double FrameTimeHint(const tinygltf::Animation& anim) {
  const tinygltf::Value* v = MotiondbExtra(anim.extras, "frame_time");
  if (v == nullptr || !v->IsNumber()) return 0;
  const double t = v->GetNumberAsDouble();
  return std::isfinite(t) && t > 0 ? t : 0;
}

std::optional<Eigen::Vector3d> EndSite(const tinygltf::Node& node) {
  const tinygltf::Value* v = MotiondbExtra(node.extras, "end_site");
  if (v == nullptr || !v->IsArray() || v->ArrayLen() != 3) return std::nullopt;
  Eigen::Vector3d e;
  for (int c = 0; c < 3; ++c) {
    const tinygltf::Value& x = v->Get(c);
    if (!x.IsNumber() || !std::isfinite(x.GetNumberAsDouble())) return std::nullopt;
    e[c] = x.GetNumberAsDouble();
  }
  return e;
}

// Poses the chain at one time: world transforms and rotations (scale left
// out of the rotations) of every chain node.
class ChainPoser {
 public:
  ChainPoser(const tinygltf::Model& model, const Rig& rig, const std::vector<Track>& tracks)
      : rig_(rig), tracks_(tracks), cursors_(tracks.size(), 0) {
    for (int n : rig.chain) defaults_.push_back(DefaultLocal(model.nodes[static_cast<size_t>(n)]));
    std::vector<int> chain_index(model.nodes.size(), -1);
    for (size_t i = 0; i < rig.chain.size(); ++i) chain_index[static_cast<size_t>(rig.chain[i])] = static_cast<int>(i);
    for (const Track& t : tracks) track_chain_.push_back(static_cast<size_t>(chain_index[static_cast<size_t>(t.node)]));
    world_.resize(rig.chain.size());
    rotation_.resize(rig.chain.size());
  }

  // t < 0 poses the rest pose (the nodes' own TRS).
  void Pose(double t) {
    std::vector<Local> local = defaults_;
    if (t >= 0)
      for (size_t k = 0; k < tracks_.size(); ++k) {
        double v[4];
        Sample(tracks_[k], t, &cursors_[k], v);
        Local& l = local[track_chain_[k]];
        if (tracks_[k].path == Path::kTranslation) l.t = {v[0], v[1], v[2]};
        else if (tracks_[k].path == Path::kScale) l.s = {v[0], v[1], v[2]};
        else l.r = Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
      }
    for (size_t i = 0; i < rig_.chain.size(); ++i) {
      const int p = rig_.chain_parent[i];
      world_[i] = p < 0 ? local[i].Affine() : world_[static_cast<size_t>(p)] * local[i].Affine();
      rotation_[i] = p < 0 ? local[i].Rotation() : rotation_[static_cast<size_t>(p)] * local[i].Rotation();
    }
  }
  void Rewind() { std::fill(cursors_.begin(), cursors_.end(), 0); }

  Eigen::Vector3d JointPosition(size_t j) const { return world_[rig_.first_joint + j].translation(); }
  Eigen::Quaterniond JointRotation(size_t j) const { return rotation_[rig_.first_joint + j]; }
  const Eigen::Affine3d& JointWorld(size_t j) const { return world_[rig_.first_joint + j]; }

 private:
  const Rig& rig_;
  const std::vector<Track>& tracks_;
  std::vector<size_t> cursors_;
  std::vector<Local> defaults_;
  std::vector<size_t> track_chain_;
  std::vector<Eigen::Affine3d> world_;
  std::vector<Eigen::Quaterniond> rotation_;
};

// The joints' re-based local transforms at the poser's current pose.
struct RebasedPose {
  std::vector<Eigen::Quaterniond> rotation;  // G'_p^-1 G'_j (the root's: G'_0)
  std::vector<Eigen::Vector3d> translation;  // G'_p^-1 (p_j - p_p) (the root's: p_0)
};

void Rebase(const ChainPoser& poser, const Rig& rig, const std::vector<Eigen::Quaterniond>& rest_rotation,
            RebasedPose* out) {
  const size_t n = rig.nodes.size();
  out->rotation.resize(n);
  out->translation.resize(n);
  std::vector<Eigen::Quaterniond> rebased(n);
  for (size_t j = 0; j < n; ++j) {
    rebased[j] = (poser.JointRotation(j) * rest_rotation[j].conjugate()).normalized();
    const int p = rig.parent[j];
    if (p < 0) {
      out->rotation[j] = rebased[j];
      out->translation[j] = poser.JointPosition(j);
    } else {
      const Eigen::Quaterniond inv = rebased[static_cast<size_t>(p)].conjugate();
      out->rotation[j] = (inv * rebased[j]).normalized();
      out->translation[j] = inv * (poser.JointPosition(j) - poser.JointPosition(static_cast<size_t>(p)));
    }
  }
}

struct CaptureContext {
  const tinygltf::Model& model;
  std::string_view source;
  double resample_fps;
  uint64_t* values_left;  // ImportLimits::max_values shared by the file's captures
};

Status ConvertAnimation(const CaptureContext& cx, size_t animation, const Rig& rig, Motion* out) {
  const tinygltf::Model& model = cx.model;
  const std::string what = "animation " + std::to_string(animation);
  std::vector<Track> tracks;
  MOTIONDB_RETURN_IF_ERROR(ReadTracks(
      model, animation, [&](int node) { return rig.Moves(node); }, cx.source,
      *cx.values_left, &tracks));
  for (const Track& t : tracks)
    if (model.nodes[static_cast<size_t>(t.node)].matrix.size() == 16)
      return Invalid(cx.source, what + " animates node " + std::to_string(t.node) + ", which has a matrix");
  const FrameGrid grid = ChooseGrid(tracks, cx.resample_fps, FrameTimeHint(model.animations[animation]));

  // The rest pose: offsets, rest rotations and the size that sets the tolerance.
  ChainPoser poser(model, rig, tracks);
  poser.Pose(-1);
  const size_t n = rig.nodes.size();
  std::vector<Eigen::Quaterniond> rest_rotation(n);
  Skeleton& skeleton = out->skeleton;
  skeleton = Skeleton();
  const std::vector<std::string> names = JointNames(model, rig);
  double extent = 0;
  for (size_t j = 0; j < n; ++j) {
    rest_rotation[j] = poser.JointRotation(j);
    Joint joint;
    joint.name = names[j];
    joint.parent = rig.parent[j];
    const Eigen::Vector3d offset = joint.parent < 0 ? poser.JointPosition(j)
                                                    : Eigen::Vector3d(poser.JointPosition(j) -
                                                                      poser.JointPosition(static_cast<size_t>(joint.parent)));
    joint.offset = {offset.x(), offset.y(), offset.z()};
    if (auto e = EndSite(model.nodes[static_cast<size_t>(rig.nodes[j])])) {
      const Eigen::Vector3d site = poser.JointWorld(j).linear() * *e;
      joint.end_site = std::array<double, 3>{site.x(), site.y(), site.z()};
    }
    extent = std::max(extent, (poser.JointPosition(j) - poser.JointPosition(0)).norm());
    skeleton.joints.push_back(std::move(joint));
  }

  // Which joints move off their offsets (and so get position channels). The
  // frames are bounded first by the fewest channels the skeleton can have.
  const double frames = grid.frames;
  const auto too_many = [&](double channels) {
    return frames > std::numeric_limits<uint32_t>::max() || frames * channels > static_cast<double>(*cx.values_left);
  };
  const auto refuse = [&] {
    char count[32];
    std::snprintf(count, sizeof count, "%.0f", frames);
    return Status::ResourceLimit(std::string(cx.source) + ": " + what + " has " + count +
                                 " frames, beyond the limit of " + std::to_string(*cx.values_left) + " values");
  };
  if (too_many(3.0 * n + 3)) return refuse();
  const double tolerance = 1e-6 * std::max(extent, 1e-6);
  std::vector<char> moves(n, 0);
  moves[0] = 1;
  RebasedPose pose;
  for (double f = 0; f < frames; ++f) {
    poser.Pose(grid.start + f * grid.step);
    Rebase(poser, rig, rest_rotation, &pose);
    for (size_t j = 1; j < n; ++j) {
      const auto& o = skeleton.joints[j].offset;
      if ((pose.translation[j] - Eigen::Vector3d(o[0], o[1], o[2])).cwiseAbs().maxCoeff() > tolerance) moves[j] = 1;
    }
  }
  for (size_t j = 0; j < n; ++j) {
    if (moves[j]) skeleton.joints[j].channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
    for (Channel c : {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation})
      skeleton.joints[j].channels.push_back(c);
  }

  if (too_many(static_cast<double>(skeleton.channel_count()))) return refuse();
  out->source = SourceFormat::kGltf;
  out->frame_time = grid.frame_time;
  out->frame_count = static_cast<uint32_t>(frames);
  out->values.clear();
  out->values.reserve(static_cast<size_t>(frames) * skeleton.channel_count());
  *cx.values_left -= static_cast<uint64_t>(frames) * skeleton.channel_count();
  // Rotations as Z X Y degrees, each the Euler solution nearest the previous
  // frame's (RotationChannelsFor), so channels do not jump at +-180.
  const size_t width = skeleton.channel_count();
  std::vector<float> frame(width, 0.0f), previous(width, 0.0f);
  poser.Rewind();
  bool finite = true;
  for (const Joint& j : skeleton.joints)
    for (double o : j.offset) finite = finite && std::isfinite(static_cast<float>(o));
  for (uint32_t f = 0; f < out->frame_count; ++f) {
    poser.Pose(grid.start + f * grid.step);
    Rebase(poser, rig, rest_rotation, &pose);
    size_t at = 0;
    for (size_t j = 0; j < n; ++j) {
      const Joint& joint = skeleton.joints[j];
      if (moves[j])
        for (size_t a = 0; a < 3; ++a) frame[at + a] = static_cast<float>(pose.translation[j][static_cast<int>(a)]);
      RotationChannelsFor(skeleton, joint, pose.rotation[j], previous.data() + at, frame.data() + at);
      at += joint.channels.size();
    }
    out->values.insert(out->values.end(), frame.begin(), frame.end());
    previous.swap(frame);
  }
  for (float v : out->values) finite = finite && std::isfinite(v);
  if (!finite) return Invalid(cx.source, what + ": transforms too large (a position is not finite in float32)");
  return Status::OK();
}

// Animation `selector` names (or, when no animation has that name, numbers).
Status FindAnimation(const tinygltf::Model& model, const std::string& selector, std::string_view source,
                     size_t* out) {
  for (size_t a = 0; a < model.animations.size(); ++a)
    if (model.animations[a].name == selector) return *out = a, Status::OK();
  if (!selector.empty() && selector.size() < 10 &&
      std::all_of(selector.begin(), selector.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const size_t index = std::stoul(selector);
    if (index < model.animations.size()) return *out = index, Status::OK();
  }
  std::string names;
  for (size_t a = 0; a < model.animations.size() && a < 8; ++a)
    names += (a ? ", " : "") + (model.animations[a].name.empty() ? std::to_string(a) : model.animations[a].name);
  if (model.animations.size() > 8) names += ", ...";
  return Status::NotFound(std::string(source) + ": no animation '" + selector + "' (it has " +
                          (names.empty() ? "none" : names) + ")");
}

// The skin whose chain the animation moves most (ties: the first), or -1.
int SkinMovedBy(const tinygltf::Animation& anim, const std::vector<Rig>& rigs, const std::vector<Status>& built) {
  int best = -1;
  size_t best_count = 0;
  for (size_t s = 0; s < rigs.size(); ++s) {
    if (!built[s].ok()) continue;
    size_t count = 0;
    for (const auto& ch : anim.channels)
      if (rigs[s].Moves(ch.target_node) &&
          (ch.target_path == "translation" || ch.target_path == "rotation" || ch.target_path == "scale"))
        ++count;
    if (count > best_count) best = static_cast<int>(s), best_count = count;
  }
  return best;
}

std::string Suffix(const tinygltf::Model& model, size_t animation) {
  const std::string& name = model.animations[animation].name;
  size_t same = 0;
  for (const auto& a : model.animations) same += a.name == name;
  return "#" + (name.empty() || same > 1 ? std::to_string(animation) : name);
}

}  // namespace

Status ReadGltf(std::string_view bytes, std::string_view source, const std::filesystem::path& base_dir,
                const GltfReadOptions& options, std::vector<ImportedCapture>* out) {
  const double fps = options.resample_fps == 0 ? kGltfDefaultResampleFps : options.resample_fps;
  if (!(fps > 0 && fps <= 10000))
    return Status::InvalidArgument(std::string(source) + ": the glTF resampling rate must be in (0, 10000] fps");
  tinygltf::Model model;
  MOTIONDB_RETURN_IF_ERROR(LoadModel(bytes, source, base_dir, options.limits, &model));
  NodeTree tree;
  MOTIONDB_RETURN_IF_ERROR(BuildNodeTree(model, source, options.limits, &tree));
  MOTIONDB_RETURN_IF_ERROR(CheckNodesAndSkins(model, source));
  if (model.skins.empty()) return NotSupported(source, "no skin (motiondb reads skinned characters)");
  if (model.animations.empty()) return Invalid(source, "no animation");

  std::vector<Rig> rigs(model.skins.size());
  std::vector<Status> built(model.skins.size());
  RigScratch scratch;
  scratch.joint_of.assign(model.nodes.size(), -1);
  for (size_t s = 0; s < model.skins.size(); ++s)
    built[s] = BuildRig(model, tree, s, source, options.limits, &scratch, &rigs[s]);
  std::vector<size_t> animations;
  if (options.animation.empty()) {
    for (size_t a = 0; a < model.animations.size(); ++a) animations.push_back(a);
  } else {
    size_t a = 0;
    MOTIONDB_RETURN_IF_ERROR(FindAnimation(model, options.animation, source, &a));
    animations.push_back(a);
  }
  uint64_t values_left = options.limits.max_values;
  const CaptureContext cx{model, source, fps, &values_left};
  std::vector<ImportedCapture> captures;
  std::vector<size_t> captured;
  for (size_t a : animations) {
    const int skin = SkinMovedBy(model.animations[a], rigs, built);
    if (skin < 0) continue;
    ImportedCapture capture;
    MOTIONDB_RETURN_IF_ERROR(ConvertAnimation(cx, a, rigs[static_cast<size_t>(skin)], &capture.motion));
    captures.push_back(std::move(capture));
    captured.push_back(a);
  }
  if (captures.empty()) {
    for (const Status& s : built)
      if (!s.ok()) return s;
    return Invalid(source, options.animation.empty() ? "no animation moves the joints of a skin"
                                                     : "animation '" + options.animation + "' moves no skin's joints");
  }
  for (size_t i = 0; i < captures.size(); ++i)
    captures[i].suffix = captures.size() == 1 && options.animation.empty() ? "" : Suffix(model, captured[i]);
  for (auto& c : captures) out->push_back(std::move(c));
  return Status::OK();
}

}  // namespace motiondb::io
