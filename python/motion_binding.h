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

namespace motiondb::python {

void RegisterMotion(pybind11::module_& m);

// [begin, end) of a sequence or motion of `frames` frames from Python's
// frames=(a, b) (either may be None; None as a whole: all frames).
std::pair<uint32_t, uint32_t> FrameRange(const std::optional<pybind11::tuple>& frames, uint32_t count);

// World positions of frames [begin, end), float32 (frames, joints, 3).
// Releases the GIL while computing.
pybind11::array_t<float> Positions(const Motion& motion, uint32_t begin, uint32_t end);

}  // namespace motiondb::python
