// WriteGltf: frames of a Motion -> a skinned, animated glTF (gltf.h).
//
// The file holds one node per joint (rest translation = the joint's offset,
// rest rotation identity, so the bind pose is the skeleton's zero frame, as in
// BVH), a skin over them, a mesh of one box per bone skinned rigidly to the
// bone's joint (viewers show nothing of a bare skeleton), and one animation
// with a key per frame: every joint's local rotation (its channels composed,
// ASF axis frames included) and, for joints with position channels, its local
// translation. motiondb's own extras keep what glTF has no field for: the
// exact frame time (animation extras) and end sites (node extras), which
// ReadGltf reads back.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include <tiny_gltf.h>

#include "engine/core/rotation.h"
#include "engine/io/gltf.h"

namespace motiondb::io {

namespace {

constexpr int kArrayBuffer = 34962;         // bufferView.target of vertex attributes
constexpr int kElementArrayBuffer = 34963;  // of indices

// One buffer; every accessor gets its own view, 4-byte aligned.
class BufferWriter {
 public:
  explicit BufferWriter(tinygltf::Model* model) : model_(model) { model_->buffers.emplace_back(); }

  int Add(const void* bytes, size_t size, int component_type, int type, size_t count, int target,
          std::vector<double> min = {}, std::vector<double> max = {}) {
    std::vector<unsigned char>& data = model_->buffers[0].data;
    data.resize((data.size() + 3) & ~size_t{3}, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = size;
    view.target = target;
    const auto* p = static_cast<const unsigned char*>(bytes);
    data.insert(data.end(), p, p + size);
    model_->bufferViews.push_back(view);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(model_->bufferViews.size()) - 1;
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    a.minValues = std::move(min);
    a.maxValues = std::move(max);
    model_->accessors.push_back(std::move(a));
    return static_cast<int>(model_->accessors.size()) - 1;
  }

  int AddFloats(const std::vector<float>& v, int type, size_t width, int target = 0, bool bounds = false) {
    std::vector<double> min, max;
    if (bounds) {
      min.assign(width, INFINITY);
      max.assign(width, -INFINITY);
      for (size_t i = 0; i < v.size(); ++i) {
        min[i % width] = std::min(min[i % width], static_cast<double>(v[i]));
        max[i % width] = std::max(max[i % width], static_cast<double>(v[i]));
      }
    }
    return Add(v.data(), v.size() * sizeof(float), TINYGLTF_COMPONENT_TYPE_FLOAT, type, v.size() / width, target,
               std::move(min), std::move(max));
  }

 private:
  tinygltf::Model* model_;
};

// The mesh: boxes around bones, each vertex bound to one joint.
struct MeshBuilder {
  std::vector<float> positions, normals, weights;
  std::vector<uint16_t> joints;
  std::vector<uint32_t> indices;

  // A box of half-width w around the segment a -> b, bound to `joint`.
  void Box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double w, int joint) {
    const Eigen::Vector3d d = (b - a).normalized();
    const Eigen::Vector3d helper = std::fabs(d.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d u = helper.cross(d).normalized();
    const Eigen::Vector3d axes[3] = {u, d.cross(u), d};  // right-handed: axes[0] x axes[1] = axes[2]
    const double half[3] = {w, w, (b - a).norm() / 2};
    const Eigen::Vector3d center = (a + b) / 2;
    for (int k = 0; k < 3; ++k)
      for (int sign : {1, -1}) {
        // The face's two in-plane axes, ordered so that their cross product points out.
        const int i = sign > 0 ? (k + 1) % 3 : (k + 2) % 3, j = sign > 0 ? (k + 2) % 3 : (k + 1) % 3;
        const Eigen::Vector3d n = sign * axes[k];
        const Eigen::Vector3d face = center + half[k] * n;
        const auto first = static_cast<uint32_t>(positions.size() / 3);
        for (auto [si, sj] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
          const Eigen::Vector3d p = face + si * half[i] * axes[i] + sj * half[j] * axes[j];
          for (int c = 0; c < 3; ++c) {
            positions.push_back(static_cast<float>(p[c]));
            normals.push_back(static_cast<float>(n[c]));
          }
          joints.insert(joints.end(), {static_cast<uint16_t>(joint), 0, 0, 0});
          weights.insert(weights.end(), {1, 0, 0, 0});
        }
        indices.insert(indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
      }
  }
};

Eigen::Vector3d Vec(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

bool HasRotation(const Joint& j) {
  return std::any_of(j.channels.begin(), j.channels.end(), [](Channel c) { return IsRotation(c); });
}
bool HasPosition(const Joint& j) {
  return std::any_of(j.channels.begin(), j.channels.end(), [](Channel c) { return !IsRotation(c); });
}

// Rest (bind) positions: offsets summed down the tree, scaled.
std::vector<Eigen::Vector3d> RestPositions(const Skeleton& s, double scale) {
  std::vector<Eigen::Vector3d> p(s.joints.size());
  for (size_t j = 0; j < s.joints.size(); ++j) {
    const Eigen::Vector3d o = Vec(s.joints[j].offset) * scale;
    p[j] = s.joints[j].parent < 0 ? o : p[static_cast<size_t>(s.joints[j].parent)] + o;
  }
  return p;
}

void AddMesh(const Skeleton& s, const std::vector<Eigen::Vector3d>& rest, double scale, tinygltf::Model* model,
             BufferWriter* buffer) {
  Eigen::AlignedBox3d box;
  for (const auto& p : rest) box.extend(p);
  const double size = box.isEmpty() || box.diagonal().norm() <= 0 ? 1.0 : box.diagonal().norm();
  MeshBuilder mesh;
  const auto bone = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, int joint) {
    const double length = (b - a).norm();
    if (length < 1e-4 * size) return;
    mesh.Box(a, b, std::clamp(0.15 * length, 0.004 * size, 0.03 * size), joint);
  };
  for (size_t j = 0; j < s.joints.size(); ++j) {
    const int p = s.joints[j].parent;
    if (p >= 0) bone(rest[static_cast<size_t>(p)], rest[j], p);
    if (s.joints[j].end_site) bone(rest[j], rest[j] + Vec(*s.joints[j].end_site) * scale, static_cast<int>(j));
  }
  if (mesh.indices.empty()) {  // a lone joint: a small cube, so there is something to see
    const Eigen::Vector3d h(0, 0.05 * size, 0);
    mesh.Box(rest[0] - h, rest[0] + h, 0.05 * size, 0);
  }
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.material = 0;
  prim.attributes["POSITION"] = buffer->AddFloats(mesh.positions, TINYGLTF_TYPE_VEC3, 3, kArrayBuffer, true);
  prim.attributes["NORMAL"] = buffer->AddFloats(mesh.normals, TINYGLTF_TYPE_VEC3, 3, kArrayBuffer);
  prim.attributes["JOINTS_0"] = buffer->Add(mesh.joints.data(), mesh.joints.size() * sizeof(uint16_t),
                                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4,
                                            mesh.joints.size() / 4, kArrayBuffer);
  prim.attributes["WEIGHTS_0"] = buffer->AddFloats(mesh.weights, TINYGLTF_TYPE_VEC4, 4, kArrayBuffer);
  prim.indices = buffer->Add(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t),
                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, mesh.indices.size(),
                             kElementArrayBuffer);
  tinygltf::Mesh m;
  m.name = "bones";
  m.primitives.push_back(std::move(prim));
  model->meshes.push_back(std::move(m));
  tinygltf::Material material;
  material.name = "bone";
  material.pbrMetallicRoughness.baseColorFactor = {0.72, 0.74, 0.78, 1.0};
  material.pbrMetallicRoughness.metallicFactor = 0;
  material.pbrMetallicRoughness.roughnessFactor = 0.7;
  model->materials.push_back(std::move(material));
}

tinygltf::Value Extras(const char* key, tinygltf::Value value) {
  tinygltf::Value::Object ours;
  ours[key] = std::move(value);
  tinygltf::Value::Object extras;
  extras["motiondb"] = tinygltf::Value(std::move(ours));
  return tinygltf::Value(std::move(extras));
}

void AddAnimation(const Motion& motion, uint32_t begin, uint32_t end, double scale, const std::string& name,
                  tinygltf::Model* model, BufferWriter* buffer) {
  const Skeleton& s = motion.skeleton;
  const uint32_t frames = end - begin;
  std::vector<float> times(frames);
  for (uint32_t f = 0; f < frames; ++f) times[f] = static_cast<float>(f * motion.frame_time);
  const int input = buffer->AddFloats(times, TINYGLTF_TYPE_SCALAR, 1, 0, true);  // samplers need min/max
  tinygltf::Animation anim;
  anim.name = name;
  anim.extras = Extras("frame_time", tinygltf::Value(motion.frame_time));
  const auto channel = [&](int node, const char* path, const std::vector<float>& values, int type, size_t width) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = buffer->AddFloats(values, type, width);
    sampler.interpolation = "LINEAR";
    anim.samplers.push_back(std::move(sampler));
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
    ch.target_node = node;
    ch.target_path = path;
    anim.channels.push_back(std::move(ch));
  };
  for (size_t j = 0; j < s.joints.size(); ++j) {
    const Joint& joint = s.joints[j];
    const size_t at = s.channel_offset(j);
    if (HasRotation(joint) || j == 0) {  // the root always: an animation needs a channel
      std::vector<float> q;
      q.reserve(size_t{4} * frames);
      Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
      for (uint32_t f = begin; f < end; ++f) {
        Eigen::Quaterniond r = LocalRotation(s, joint, motion.frame(f).data() + at);
        if (r.dot(previous) < 0) r.coeffs() = -r.coeffs();  // one hemisphere: no flips between keys
        previous = r;
        q.insert(q.end(), {static_cast<float>(r.x()), static_cast<float>(r.y()), static_cast<float>(r.z()),
                           static_cast<float>(r.w())});
      }
      channel(static_cast<int>(j), "rotation", q, TINYGLTF_TYPE_VEC4, 4);
    }
    if (HasPosition(joint)) {
      std::vector<float> t;
      t.reserve(size_t{3} * frames);
      for (uint32_t f = begin; f < end; ++f) {
        const Eigen::Vector3d v = LocalTranslation(joint, motion.frame(f).data() + at) * scale;
        t.insert(t.end(), {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())});
      }
      channel(static_cast<int>(j), "translation", t, TINYGLTF_TYPE_VEC3, 3);
    }
  }
  model->animations.push_back(std::move(anim));
}

}  // namespace

double GltfAutoScale(const Motion& motion, uint32_t frame) {
  if (motion.source == SourceFormat::kGltf) return 1;
  const Skeleton& s = motion.skeleton;
  if (s.joints.empty()) return 1;
  std::vector<float> zero;
  std::span<const float> values;
  if (frame < motion.frame_count) {
    values = motion.frame(frame);
  } else {
    zero.assign(s.channel_count(), 0.0f);
    values = zero;
  }
  Pose pose;
  ForwardKinematics(s, values, &pose);
  Eigen::AlignedBox3d box;
  for (size_t j = 0; j < s.joints.size(); ++j) {
    box.extend(pose.position[j]);
    box.extend(EndSitePosition(s, pose, static_cast<int>(j)));
  }
  const double extent = box.sizes().maxCoeff();
  if (!(extent > 0) || !std::isfinite(extent)) return 1;
  return std::pow(10.0, -std::floor(std::log10(extent / 0.3)));
}

Status WriteGltf(const Motion& motion, uint32_t begin, uint32_t end, const GltfWriteOptions& options,
                 std::string* out) {
  const Skeleton& s = motion.skeleton;
  if (s.joints.empty()) return Status::InvalidArgument("a motion without joints cannot be written as glTF");
  if (s.joints.size() > 65535) return Status::InvalidArgument("glTF export takes at most 65,535 joints");
  if (begin >= end) return Status::InvalidArgument("no frames to write as glTF");
  if (!(options.scale >= 0) || !std::isfinite(options.scale))
    return Status::InvalidArgument("the glTF scale must be a positive number");
  const double scale = options.scale > 0 ? options.scale : GltfAutoScale(motion, begin);
  const std::vector<Eigen::Vector3d> rest = RestPositions(s, scale);

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "motiondb";
  BufferWriter buffer(&model);
  for (size_t j = 0; j < s.joints.size(); ++j) {
    const Joint& joint = s.joints[j];
    tinygltf::Node node;
    node.name = joint.name;
    const Eigen::Vector3d offset = Vec(joint.offset) * scale;
    if (offset != Eigen::Vector3d::Zero()) node.translation = {offset.x(), offset.y(), offset.z()};
    if (joint.end_site) {
      const Eigen::Vector3d e = Vec(*joint.end_site) * scale;
      node.extras = Extras("end_site", tinygltf::Value(tinygltf::Value::Array{
                                           tinygltf::Value(e.x()), tinygltf::Value(e.y()), tinygltf::Value(e.z())}));
    }
    model.nodes.push_back(std::move(node));
    if (joint.parent >= 0) model.nodes[static_cast<size_t>(joint.parent)].children.push_back(static_cast<int>(j));
  }
  std::vector<float> inverse_bind;
  for (const Eigen::Vector3d& p : rest) {
    Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
    m.block<3, 1>(0, 3) = (-p).cast<float>();
    inverse_bind.insert(inverse_bind.end(), m.data(), m.data() + 16);  // column-major, as glTF
  }
  tinygltf::Skin skin;
  skin.name = "skeleton";
  skin.skeleton = 0;
  for (size_t j = 0; j < s.joints.size(); ++j) skin.joints.push_back(static_cast<int>(j));
  skin.inverseBindMatrices = buffer.AddFloats(inverse_bind, TINYGLTF_TYPE_MAT4, 16);
  model.skins.push_back(std::move(skin));

  AddMesh(s, rest, scale, &model, &buffer);
  tinygltf::Node mesh_node;
  mesh_node.name = "bones";
  mesh_node.mesh = 0;
  mesh_node.skin = 0;
  model.nodes.push_back(std::move(mesh_node));

  AddAnimation(motion, begin, end, scale, options.animation_name, &model, &buffer);
  tinygltf::Scene scene;
  scene.name = options.animation_name;
  scene.nodes = {0, static_cast<int>(model.nodes.size()) - 1};
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;

  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  bool written = false;
  try {
    written = writer.WriteGltfSceneToStream(&model, stream, !options.binary, options.binary);
  } catch (const std::exception& e) {
    return Status::IOError(std::string("the glTF writer failed: ") + e.what());
  }
  if (!written) return Status::IOError("the glTF writer failed");
  *out = std::move(stream).str();
  return Status::OK();
}

}  // namespace motiondb::io
