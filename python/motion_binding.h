// Python classes of the in-memory capture: Joint, Skeleton, Motion (with its
// channels as a float32 numpy array), and world positions as numpy.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <utility>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::python {

void RegisterMotion(pybind11::module_& m);

// Python's frames=(a, b) as given: either side None (0, or every frame to
// the end); None as a whole: all frames. Raises unless each side is a whole
// number in [0, 2^32).
struct FramesArg {
  std::optional<uint32_t> begin, end;
};
FramesArg ParseFrames(const std::optional<pybind11::tuple>& frames);

// Frames [*begin, *end) of a capture of `count` frames, by the CLI's one rule
// (tools/motiondb/cli_args.h): a < b <= count, else InvalidArgument naming the
// capture's frames, never a silently shorter range. Needs no GIL.
Status ResolveFrames(const FramesArg& frames, uint32_t count, uint32_t* begin, uint32_t* end);

// Both, raising: [begin, end) of a motion of `count` frames.
std::pair<uint32_t, uint32_t> FrameRange(const std::optional<pybind11::tuple>& frames, uint32_t count);

// World positions of frames [begin, end), float32 (frames, joints, 3).
// Releases the GIL while computing.
pybind11::array_t<float> Positions(const Motion& motion, uint32_t begin, uint32_t end);

}  // namespace motiondb::python
