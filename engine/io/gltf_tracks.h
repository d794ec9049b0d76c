// The keys of a glTF animation, and sampling them on a frame grid.
//
// A Track is one animation channel (one TRS property of one node) with its
// keys read and checked. ChooseGrid decides where the frames are: at the
// file's own key times when every track keys one uniform grid, else every
// 1/fps seconds (docs/gltf.md). Sample evaluates a track at any time with the
// glTF interpolations: LINEAR (lerp, slerp for rotations), STEP and
// CUBICSPLINE (Hermite with the file's tangents).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include <tiny_gltf.h>

#include "motiondb/status.h"

namespace motiondb::io::gltf {

enum class Path : uint8_t { kTranslation, kRotation, kScale };
enum class Interpolation : uint8_t { kLinear, kStep, kCubicSpline };

struct Track {
  int node = -1;
  Path path = Path::kTranslation;
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<float> times;   // seconds, non-decreasing
  // width() floats per key (rotations x y z w); for CUBICSPLINE three groups
  // per key: in-tangent, value, out-tangent.
  std::vector<float> values;

  size_t width() const { return path == Path::kRotation ? 4 : 3; }
  // The value of key k (not its tangents).
  const float* key(size_t k) const {
    return values.data() + (interpolation == Interpolation::kCubicSpline ? 3 * k + 1 : k) * width();
  }
};

// Reads the channels of animation `animation` whose target node satisfies
// `wanted` (other nodes, and "weights" channels, are skipped). Checks every
// index, accessor type and count, key order, and that no two channels share a
// target. At most `max_values` key floats are read in all (ResourceLimit).
Status ReadTracks(const tinygltf::Model& model, size_t animation, const std::function<bool(int)>& wanted,
                  std::string_view source, uint64_t max_values, std::vector<Track>* out);

struct FrameGrid {
  double start = 0;         // the time of frame 0, seconds
  double step = 0;          // seconds between the times sampled
  double frame_time = 0;    // seconds per frame as stored (step, or the exact rate it approximates)
  double frames = 0;        // frame count (a double: the caller checks it against its limits)
  bool resampled = false;   // keys were uneven or on different grids
};

// The frames of an animation. When every track with two or more keys has them
// on one uniform grid (each key within 1 % of a frame of it) of at least 10
// keys per second (or resample_fps if lower), frames are at those keys; else
// every 1/resample_fps seconds from the first key to the last. `hint` is the exact frame time a motiondb export records: it is the
// frame time when it agrees with the keys; otherwise a rate within 1e-4 of a
// whole number of frames per second is taken as that number.
FrameGrid ChooseGrid(const std::vector<Track>& tracks, double resample_fps, double hint);

// The value of `track` at time `t` (before the first key: the first; after
// the last: the last). Rotations come out as unit quaternions x y z w.
// `cursor` (0 at first) makes a pass over increasing times linear.
void Sample(const Track& track, double t, size_t* cursor, double out[4]);

}  // namespace motiondb::io::gltf
