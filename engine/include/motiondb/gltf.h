// glTF 2.0 out: any capture (or frames of one) as a skinned, animated glTF
// that Blender and three.js open. Reading glTF is ImportFile's (.glb, .gltf;
// "clips.glb#run" for one animation of a file). docs/gltf.md is the contract:
// how a glTF skeleton becomes a motiondb Skeleton, how keys become frames,
// and what a round trip keeps.
//
//   std::string bytes;
//   motiondb::Status s = motiondb::io::WriteGltf(motion, 0, motion.frame_count, {}, &bytes);
//
// Thread safety: pure functions of their arguments.
#pragma once

#include <cstdint>
#include <string>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::io {

// The rate at which animations with uneven keys (or keys that differ between
// channels) are resampled when ImportOptions::gltf_frames_per_second is 0.
// 30 fps is the rate the index analyses every capture at (engine/features), so
// a higher rate only adds storage; it is also the usual rate of keyed
// animation (Mixamo, game clips). docs/gltf.md.
inline constexpr double kGltfDefaultResampleFps = 30;

struct GltfWriteOptions {
  bool binary = true;  // .glb; false: .gltf JSON with the buffer as a data: URI
  // Lengths are multiplied by this; 0: 1 for a capture read from glTF (already
  // metres), else the power of ten that brings the first frame's extent into
  // [0.3, 3) (glTF viewers expect metres; BVH files are often in centimetres).
  double scale = 0;
  std::string animation_name;  // the animation's (and the scene's) name
};

// Writes frames [begin, end) of `motion` into *out (the bytes of the file):
// one node per joint (rest rotation identity, so the bind pose is the zero
// frame), a skin, a mesh of one box per bone, one animation with a key per
// frame, and the exact frame time and end sites in motiondb's extras.
// InvalidArgument for an empty range or a motion with no joints.
// REQUIRES: begin <= end <= motion.frame_count.
Status WriteGltf(const Motion& motion, uint32_t begin, uint32_t end, const GltfWriteOptions& options,
                 std::string* out);

// The length scale WriteGltf applies when options.scale is 0.
double GltfAutoScale(const Motion& motion, uint32_t frame);

}  // namespace motiondb::io
