// LoadModel, BuildNodeTree, CheckNodesAndSkins, ReadAccessor: the checks that
// make a tinygltf::Model safe to walk (gltf_model.h).
#include "engine/io/gltf_model.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>

namespace motiondb::io::gltf {

namespace fs = std::filesystem;

namespace {

std::string Str(size_t v) { return std::to_string(v); }

// The first line of a tinygltf message, without its trailing punctuation
// and whitespace (tinygltf joins several problems with newlines).
std::string FirstLine(const std::string& text) {
  size_t begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "not a valid glTF file";
  std::string line = text.substr(begin, text.find_first_of("\r\n", begin) - begin);
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '.')) line.pop_back();
  return line;
}

// The deepest nesting of [ and { in JSON text, outside strings.
int JsonNesting(std::string_view json) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

uint32_t Le32(std::string_view bytes, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<size_t>(i)]);
  return v;
}

bool IsGlb(std::string_view bytes) { return bytes.size() >= 4 && bytes.substr(0, 4) == "glTF"; }

// The JSON chunk of a GLB container (tinygltf checks the rest of the layout).
Status GlbJson(std::string_view bytes, std::string_view source, std::string_view* json) {
  if (bytes.size() < 20) return Invalid(source, "GLB file shorter than its 20-byte header");
  if (Le32(bytes, 4) != 2) return NotSupported(source, "GLB version " + Str(Le32(bytes, 4)) + " (motiondb reads glTF 2.0)");
  const uint64_t json_length = Le32(bytes, 12);
  if (Le32(bytes, 16) != 0x4E4F534Au) return Invalid(source, "GLB's first chunk is not JSON");
  if (20 + json_length > bytes.size()) return Invalid(source, "GLB's JSON chunk runs past the end of the file");
  *json = bytes.substr(20, json_length);
  return Status::OK();
}

// File access for tinygltf: regular files under the glTF's own folder only,
// whose sizes are counted against what the limits leave.
struct FileBudget {
  std::string prefix;      // "<base_dir>/": tinygltf also tries "./<uri>", which is refused
  uint64_t remaining = 0;  // bytes that may still be read
};

bool FileExists(const std::string& path, void* user) {
  const auto* budget = static_cast<const FileBudget*>(user);
  struct stat st {};
  return path.rfind(budget->prefix, 0) == 0 && ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string ExpandFilePath(const std::string& path, void*) { return path; }  // no ~ or $VAR expansion

bool ReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto* budget = static_cast<FileBudget*>(user);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    *err = "not a regular file";
    return false;
  }
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  if (size > budget->remaining) {
    *err = "beyond the file size limit with the glTF's other files";
    return false;
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    *err = std::strerror(errno);
    return false;
  }
  out->resize(static_cast<size_t>(size));
  const size_t got = size > 0 ? std::fread(out->data(), 1, out->size(), f) : 0;
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  out->resize(got);
  budget->remaining -= got;
  if (failed) *err = "read failed";
  return !failed;
}

bool WriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  *err = "motiondb's glTF reader never writes";
  return false;
}

bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
               void*) {
  return true;  // motiondb reads skeletons and animations; images are not decoded
}

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

int ComponentBytes(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

int Components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

const char* TypeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "an unknown type";
  }
}

// One component at `p` as the glTF spec reads it (normalized integers map to
// [0, 1] or [-1, 1]).
float Component(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0f : *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0f : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return static_cast<float>(v);
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

}  // namespace

Status Invalid(std::string_view source, std::string_view reason) {
  return Status::InvalidArgument(std::string(source) + ": " + std::string(reason));
}

Status NotSupported(std::string_view source, std::string_view reason) {
  return Status::NotSupported(std::string(source) + ": " + std::string(reason));
}

Status LoadModel(std::string_view bytes, std::string_view source, const fs::path& base_dir,
                 const ImportLimits& limits, tinygltf::Model* model) {
  if (bytes.size() > std::numeric_limits<unsigned int>::max())
    return Status::ResourceLimit(std::string(source) + ": glTF files of 4 GiB or more are not supported");
  const bool binary = IsGlb(bytes);
  std::string_view json = bytes;
  if (binary) MOTIONDB_RETURN_IF_ERROR(GlbJson(bytes, source, &json));
  if (JsonNesting(json) > kMaxJsonNesting)
    return Status::ResourceLimit(std::string(source) + ": JSON nested deeper than " + Str(kMaxJsonNesting) +
                                 " levels");

  FileBudget budget;
  const std::string dir = base_dir.empty() ? std::string(".") : base_dir.string();
  budget.prefix = dir.back() == '/' ? dir : dir + "/";
  budget.remaining = limits.max_file_bytes > bytes.size() ? limits.max_file_bytes - bytes.size() : 0;
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&FileExists, &ExpandFilePath, &ReadWholeFile, &WriteWholeFile, &budget});
  loader.SetImageLoader(&SkipImage, nullptr);
  std::string err, warn;
  const auto size = static_cast<unsigned int>(bytes.size());
  bool ok = false;
  try {  // tinygltf throws on a few inputs (a GLB buffer of byteLength 0: vector::at)
    ok = binary ? loader.LoadBinaryFromMemory(model, &err, &warn,
                                              reinterpret_cast<const unsigned char*>(bytes.data()), size, dir)
                : loader.LoadASCIIFromString(model, &err, &warn, bytes.data(), size, dir);
  } catch (const std::bad_alloc&) {
    return Status::ResourceLimit(std::string(source) + ": out of memory while parsing");
  } catch (const std::exception& e) {
    return Invalid(source, std::string("malformed glTF (") + e.what() + ")");
  }
  if (!ok) return Invalid(source, FirstLine(err));
  if (model->asset.version.rfind("2.", 0) != 0)
    return NotSupported(source, "glTF version " + model->asset.version + " (motiondb reads glTF 2.0)");
  for (const std::string& ext : model->extensionsRequired)
    if (ext == "EXT_meshopt_compression" || ext == "KHR_meshopt_compression")
      return NotSupported(source, "requires " + ext + " (compressed buffers)");
  return Status::OK();
}

bool NodeTree::IsAncestorOrSelf(int ancestor, int node) const {
  while (node >= 0 && node != ancestor) node = parent[static_cast<size_t>(node)];
  return node == ancestor && node >= 0;
}

Status BuildNodeTree(const tinygltf::Model& model, std::string_view source, const ImportLimits& limits,
                     NodeTree* out) {
  const size_t n = model.nodes.size();
  out->parent.assign(n, -1);
  out->depth.assign(n, -1);
  for (size_t i = 0; i < n; ++i) {
    for (int c : model.nodes[i].children) {
      if (c < 0 || static_cast<size_t>(c) >= n)
        return Invalid(source, "node " + Str(i) + " has child " + std::to_string(c) + ", beyond the " + Str(n) + " nodes");
      if (static_cast<size_t>(c) == i) return Invalid(source, "node " + Str(i) + " is its own child");
      int& p = out->parent[static_cast<size_t>(c)];
      if (p >= 0) return Invalid(source, "node " + std::to_string(c) + " has two parents (" + std::to_string(p) + " and " + Str(i) + ")");
      p = static_cast<int>(i);
    }
  }
  // Depths from the roots down, iteratively; a node never reached is on a cycle.
  std::vector<int> stack;
  for (size_t i = 0; i < n; ++i)
    if (out->parent[i] < 0) {
      out->depth[i] = 0;
      stack.push_back(static_cast<int>(i));
    }
  while (!stack.empty()) {
    const int node = stack.back();
    stack.pop_back();
    const int d = out->depth[static_cast<size_t>(node)] + 1;
    for (int c : model.nodes[static_cast<size_t>(node)].children) {
      if (static_cast<uint64_t>(d) > limits.max_depth)
        return Status::ResourceLimit(std::string(source) + ": nodes nested deeper than " +
                                     std::to_string(limits.max_depth) + " levels");
      out->depth[static_cast<size_t>(c)] = d;
      stack.push_back(c);
    }
  }
  for (size_t i = 0; i < n; ++i)
    if (out->depth[i] < 0) return Invalid(source, "node " + Str(i) + " is in a cycle of the node tree");
  return Status::OK();
}

Status CheckNodesAndSkins(const tinygltf::Model& model, std::string_view source) {
  for (size_t i = 0; i < model.nodes.size(); ++i) {
    const tinygltf::Node& node = model.nodes[i];
    const std::string what = "node " + Str(i);
    if (!node.translation.empty() && node.translation.size() != 3) return Invalid(source, what + ": translation is not 3 numbers");
    if (!node.rotation.empty() && node.rotation.size() != 4) return Invalid(source, what + ": rotation is not 4 numbers");
    if (!node.scale.empty() && node.scale.size() != 3) return Invalid(source, what + ": scale is not 3 numbers");
    if (!node.matrix.empty() && node.matrix.size() != 16) return Invalid(source, what + ": matrix is not 16 numbers");
    if (!AllFinite(node.translation) || !AllFinite(node.rotation) || !AllFinite(node.scale) || !AllFinite(node.matrix))
      return Invalid(source, what + ": a transform holds a non-finite number");
    if (node.rotation.size() == 4) {
      double norm = 0;
      for (double c : node.rotation) norm += c * c;
      if (!(norm > 1e-12)) return Invalid(source, what + ": rotation is a zero quaternion");
    }
  }
  for (size_t s = 0; s < model.skins.size(); ++s) {
    std::vector<int> joints = model.skins[s].joints;
    for (int j : joints)
      if (j < 0 || static_cast<size_t>(j) >= model.nodes.size())
        return Invalid(source, "skin " + Str(s) + " names joint node " + std::to_string(j) + ", beyond the " +
                                   Str(model.nodes.size()) + " nodes");
    std::sort(joints.begin(), joints.end());
    if (std::adjacent_find(joints.begin(), joints.end()) != joints.end())
      return Invalid(source, "skin " + Str(s) + " lists a joint twice");
  }
  return Status::OK();
}

Status ReadAccessor(const tinygltf::Model& model, int index, int type, std::string_view source,
                    uint64_t max_values, std::vector<float>* out) {
  if (index < 0 || static_cast<size_t>(index) >= model.accessors.size())
    return Invalid(source, "accessor " + std::to_string(index) + " does not exist (" + Str(model.accessors.size()) +
                               " accessors)");
  const tinygltf::Accessor& a = model.accessors[static_cast<size_t>(index)];
  const std::string what = "accessor " + std::to_string(index);
  if (a.type != type) return Invalid(source, what + " is " + TypeName(a.type) + ", expected " + TypeName(type));
  if (a.sparse.isSparse) return NotSupported(source, what + " is sparse (not supported)");
  const int comp_bytes = ComponentBytes(a.componentType);
  if (comp_bytes == 0) return Invalid(source, what + " has component type " + std::to_string(a.componentType));
  if (a.count == 0) return Invalid(source, what + " is empty");
  if (a.bufferView < 0) return NotSupported(source, what + " has no buffer view (not supported)");
  if (static_cast<size_t>(a.bufferView) >= model.bufferViews.size())
    return Invalid(source, what + " refers to buffer view " + std::to_string(a.bufferView) + ", which does not exist");
  const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(a.bufferView)];
  if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size())
    return Invalid(source, "buffer view " + std::to_string(a.bufferView) + " refers to buffer " +
                               std::to_string(view.buffer) + ", which does not exist");
  const std::vector<unsigned char>& data = model.buffers[static_cast<size_t>(view.buffer)].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
    return Invalid(source, "buffer view " + std::to_string(a.bufferView) + " runs past the end of its buffer");
  const size_t components = static_cast<size_t>(Components(type));
  const size_t element = components * static_cast<size_t>(comp_bytes);
  const size_t stride = view.byteStride == 0 ? element : view.byteStride;
  if (stride < element) return Invalid(source, "buffer view " + std::to_string(a.bufferView) + " has a stride smaller than an element of " + what);
  // The last element must end inside the view: offset + stride * (count - 1) + element <= length.
  if (a.byteOffset > view.byteLength || element > view.byteLength - a.byteOffset ||
      a.count - 1 > (view.byteLength - a.byteOffset - element) / stride)
    return Invalid(source, what + " (" + Str(a.count) + " elements) runs past the end of its buffer view");
  if (a.count > max_values / components)
    return Status::ResourceLimit(std::string(source) + ": " + what + " holds " + Str(a.count) + " x " +
                                 Str(components) + " values, beyond the " + std::to_string(max_values) +
                                 " the value limit leaves");
  out->resize(a.count * components);
  const unsigned char* base = data.data() + view.byteOffset + a.byteOffset;
  for (size_t e = 0; e < a.count; ++e)
    for (size_t c = 0; c < components; ++c) {
      const float v = Component(base + e * stride + c * static_cast<size_t>(comp_bytes), a.componentType, a.normalized);
      if (!std::isfinite(v)) return Invalid(source, what + " holds a non-finite value at element " + Str(e));
      (*out)[e * components + c] = v;
    }
  return Status::OK();
}

}  // namespace motiondb::io::gltf
