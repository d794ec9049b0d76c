// glTF 2.0 in and out: skinned, animated characters <-> Motion.
//
// Reading (ReadGltf): every animation that moves the joints of a skin becomes
// one capture, stored the way a BVH file would be — offsets from the rest
// pose, Euler channels "Zrotation Xrotation Yrotation" in degrees on every
// joint, "Xposition Yposition Zposition" on the root and on any joint whose
// translation is animated — so the rest of motiondb (body map, features,
// BVH export) treats it like any capture. docs/gltf.md says how a glTF
// skeleton becomes a Skeleton (rest pose, scale, nodes between joints), how
// keys are sampled, and what a glTF -> store -> glTF round trip keeps.
//
// Writing (WriteGltf, public: motiondb/gltf.h): frames of any Motion as a
// binary (.glb) or JSON (.gltf) glTF that viewers show.
//
// Errors: as every importer (import.h), a bad file is one line
// "<source>: <reason>" with InvalidArgument, NotSupported (a valid glTF that
// motiondb cannot read: sparse accessors, compressed buffers) or
// ResourceLimit (ImportLimits); nothing crashes, hangs or allocates without
// bound, whatever the bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/import.h"
#include "motiondb/gltf.h"
#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::io {

struct GltfReadOptions {
  ImportLimits limits;
  // Resampling rate for uneven keys; 0: kGltfDefaultResampleFps.
  double resample_fps = 0;
  // Read only this animation (its name, or its index when no animation has
  // that name); empty: every animation that moves a skin.
  std::string animation;
};

// Parses a .glb or .gltf held in `bytes` (told apart by the binary header,
// not the name). `source` names the file in errors; `base_dir` is where a
// .gltf's external buffers are looked up (their sizes count against
// limits.max_file_bytes with the file's own). Appends one capture per
// animation that moves a skin's joints, in the file's animation order; the
// suffix is "" when the file gives one capture, else "#<animation name>"
// ("#<index>" for an animation without a name or with another's name).
Status ReadGltf(std::string_view bytes, std::string_view source, const std::filesystem::path& base_dir,
                const GltfReadOptions& options, std::vector<ImportedCapture>* out);

}  // namespace motiondb::io
