// Helpers for the glTF tests: building glTF models in code, GLB containers
// taken apart and put back together, and world positions of a Motion.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "engine/core/rotation.h"
#include "motiondb/motion.h"

namespace motiondb::testing {

// Appends float data to buffer 0 of `model` as one accessor in its own view.
inline int AddFloatAccessor(tinygltf::Model* model, const std::vector<float>& values, int type, size_t width) {
  if (model->buffers.empty()) model->buffers.emplace_back();
  auto& data = model->buffers[0].data;
  data.resize((data.size() + 3) & ~size_t{3});
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = values.size() * sizeof(float);
  const auto* p = reinterpret_cast<const unsigned char*>(values.data());
  data.insert(data.end(), p, p + view.byteLength);
  model->bufferViews.push_back(view);
  tinygltf::Accessor a;
  a.bufferView = static_cast<int>(model->bufferViews.size()) - 1;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = values.size() / width;
  if (type == TINYGLTF_TYPE_SCALAR) {
    a.minValues = {*std::min_element(values.begin(), values.end())};
    a.maxValues = {*std::max_element(values.begin(), values.end())};
  }
  model->accessors.push_back(a);
  return static_cast<int>(model->accessors.size()) - 1;
}

// Adds channel (node, path) to animation `anim` with the given keys.
inline void AddChannel(tinygltf::Model* model, size_t anim, int node, const std::string& path,
                       const std::vector<float>& times, const std::vector<float>& values,
                       const std::string& interpolation = "LINEAR") {
  tinygltf::Animation& a = model->animations[anim];
  tinygltf::AnimationSampler s;
  s.input = AddFloatAccessor(model, times, TINYGLTF_TYPE_SCALAR, 1);
  const bool rotation = path == "rotation";
  s.output = AddFloatAccessor(model, values, rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, rotation ? 4 : 3);
  s.interpolation = interpolation;
  a.samplers.push_back(s);
  tinygltf::AnimationChannel c;
  c.sampler = static_cast<int>(a.samplers.size()) - 1;
  c.target_node = node;
  c.target_path = path;
  a.channels.push_back(c);
}

inline std::string ToGlb(const tinygltf::Model& model) {
  std::ostringstream out;
  tinygltf::TinyGLTF().WriteGltfSceneToStream(&model, out, false, true);
  return out.str();
}

inline tinygltf::Model FromGlb(const std::string& bytes) {
  tinygltf::Model model;
  std::string err, warn;
  tinygltf::TinyGLTF().LoadBinaryFromMemory(&model, &err, &warn,
                                            reinterpret_cast<const unsigned char*>(bytes.data()),
                                            static_cast<unsigned int>(bytes.size()));
  return model;
}

// A GLB container's JSON and binary chunks, and one made of them.
struct GlbParts {
  std::string json, bin;
};

inline uint32_t Le32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

inline GlbParts SplitGlb(const std::string& glb) {
  GlbParts p;
  const uint32_t json_length = Le32(glb, 12);
  p.json = glb.substr(20, json_length);
  if (glb.size() > 28 + json_length) p.bin = glb.substr(28 + json_length, Le32(glb, 20 + json_length));
  while (!p.json.empty() && p.json.back() == ' ') p.json.pop_back();
  return p;
}

inline std::string MakeGlb(std::string json, std::string bin) {
  while (json.size() % 4) json.push_back(' ');
  while (bin.size() % 4) bin.push_back('\0');
  std::string out;
  const auto put = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  out = "glTF";
  put(2);
  put(static_cast<uint32_t>(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
  put(static_cast<uint32_t>(json.size()));
  put(0x4E4F534Au);
  out += json;
  if (!bin.empty()) {
    put(static_cast<uint32_t>(bin.size()));
    put(0x004E4942u);
    out += bin;
  }
  return out;
}

// World positions of every joint of frame f, times `scale`.
inline std::vector<Eigen::Vector3d> WorldPositions(const Motion& m, uint32_t f, double scale = 1) {
  Pose pose;
  ForwardKinematics(m.skeleton, m.frame(f), &pose);
  for (auto& p : pose.position) p *= scale;
  return pose.position;
}

// The largest distance between corresponding joints of two motions over all
// frames (same skeleton shape required).
inline double MaxPositionError(const Motion& a, double scale_a, const Motion& b) {
  double worst = 0;
  for (uint32_t f = 0; f < a.frame_count && f < b.frame_count; ++f) {
    const auto pa = WorldPositions(a, f, scale_a), pb = WorldPositions(b, f);
    for (size_t j = 0; j < pa.size() && j < pb.size(); ++j) worst = std::max(worst, (pa[j] - pb[j]).norm());
  }
  return worst;
}

}  // namespace motiondb::testing
