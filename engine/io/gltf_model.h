// Loading a glTF file into a tinygltf::Model that the rest of the reader can
// trust: sizes within ImportLimits, every index in range, a node forest
// without cycles, and accessors read with their bounds checked.
//
// tinygltf parses the JSON and loads the buffers; it checks little beyond
// that (indices, accessor bounds and the node tree are left to the caller),
// so everything here is checked before anything is dereferenced.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <tiny_gltf.h>

#include "engine/io/import.h"
#include "motiondb/status.h"

namespace motiondb::io::gltf {

// JSON nesting deeper than this is refused before tinygltf sees it: its
// conversion of `extras` into Values recurses once per level. glTF itself
// nests about 6 levels; 64 leaves room for any extras a tool writes.
inline constexpr int kMaxJsonNesting = 64;

// "<source>: <reason>" as InvalidArgument (the form of every reader error).
Status Invalid(std::string_view source, std::string_view reason);
// "<source>: <reason>" as NotSupported: valid glTF that motiondb cannot read.
Status NotSupported(std::string_view source, std::string_view reason);

// Parses `bytes` (a GLB container or glTF JSON) into *model. External buffers
// are read from `base_dir` through callbacks that accept regular files only
// and count their bytes, with the file's own, against limits.max_file_bytes.
// Images are not decoded.
Status LoadModel(std::string_view bytes, std::string_view source, const std::filesystem::path& base_dir,
                 const ImportLimits& limits, tinygltf::Model* model);

// The node forest: every node has at most one parent, no node is its own
// ancestor, and no node is deeper than limits.max_depth.
struct NodeTree {
  std::vector<int> parent;  // -1 for a root
  std::vector<int> depth;   // 0 for a root
  // True when `ancestor` is `node` or above it.
  bool IsAncestorOrSelf(int ancestor, int node) const;
};
Status BuildNodeTree(const tinygltf::Model& model, std::string_view source, const ImportLimits& limits,
                     NodeTree* out);

// Checks every node's TRS / matrix (sizes 0 or 3 / 4 / 3 / 16, finite values),
// and every skin's joint list (indices in range, no repeats).
Status CheckNodesAndSkins(const tinygltf::Model& model, std::string_view source);

// Reads accessor `index`, which must be of `type` (TINYGLTF_TYPE_SCALAR,
// _VEC3, _VEC4), as floats: `count * components` of them, integer components
// converted as the glTF spec says (normalized or not). Checks the accessor
// against its buffer view and buffer, refuses sparse accessors
// (NotSupported) and non-finite values; ResourceLimit when it holds more than
// `max_values` floats.
Status ReadAccessor(const tinygltf::Model& model, int index, int type, std::string_view source,
                    uint64_t max_values, std::vector<float>* out);

}  // namespace motiondb::io::gltf
