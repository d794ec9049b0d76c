// motiondb.open, motiondb.Database, Sequence, Hit and VerifyReport.
#pragma once

#include <pybind11/pybind11.h>

#include <optional>
#include <string>

#include "motiondb/motion.h"

namespace motiondb::python {

void RegisterDatabase(pybind11::module_& m);

// Writes frames of `motion` to `path` as BVH or glTF (`format`, else the
// extension); `name` names a glTF's animation. Releases the GIL.
void WriteMotionFile(const Motion& motion, const std::string& path, const std::optional<pybind11::tuple>& frames,
                     std::optional<std::string> format, std::optional<double> scale, const std::string& name);

}  // namespace motiondb::python
