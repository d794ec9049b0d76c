// The motiondb Python module: the database, its captures as numpy arrays,
// queries. Built on the public C++ API (engine/include/motiondb/) only; the
// README's Python section shows a session.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "motiondb/import.h"
#include "motiondb/version.h"
#include "python/database_binding.h"
#include "python/errors.h"
#include "python/motion_binding.h"

namespace py = pybind11;
using namespace motiondb;
using namespace motiondb::python;

PYBIND11_MODULE(motiondb, m) {
  m.doc() =
      "motiondb: an embedded database for human motion capture.\n\n"
      "    with motiondb.open('db', create=True) as db:\n"
      "        db.ingest(['captures/'], tags={'studio': 'x'})\n"
      "        db.build_index()\n"
      "        hits = db.query(seq='walk.bvh', frames=(0, 90), node='left_arm_chain')\n";
  m.attr("__version__") = MOTIONDB_VERSION_STRING;
  RegisterErrors(m);
  RegisterMotion(m);
  RegisterDatabase(m);
  py::tuple nodes(kNodeCount);
  for (int n = 0; n < kNodeCount; ++n) nodes[static_cast<size_t>(n)] = std::string(NodeName(static_cast<Node>(n)));
  m.attr("NODES") = nodes;
  m.def(
      "read",
      [](const py::object& path, std::optional<double> gltf_fps) {
        const std::string p = py::module_::import("os").attr("fspath")(path).cast<std::string>();
        io::ImportOptions options;
        if (gltf_fps) options.gltf_frames_per_second = *gltf_fps;
        auto motion = std::make_shared<Motion>();
        Status s;
        {
          py::gil_scoped_release release;
          s = io::ImportFile(p, options, motion.get());
        }
        ThrowIfError(s);
        return motion;
      },
      py::arg("path"), py::kw_only(), py::arg("gltf_fps") = py::none(),
      "Reads a capture file (.bvh, .amc, .gltf, .glb; 'clips.glb#run' for one animation) as a Motion.");
  m.def(
      "write",
      [](const Motion& motion, const py::object& path, std::optional<py::tuple> frames, std::optional<std::string> format,
         std::optional<double> scale) {
        const std::string p = py::module_::import("os").attr("fspath")(path).cast<std::string>();
        WriteMotionFile(motion, p, frames, format, scale, "motion");
      },
      py::arg("motion"), py::arg("path"), py::arg("frames") = py::none(), py::kw_only(),
      py::arg("format") = py::none(), py::arg("scale") = py::none(),
      "Writes a Motion (or frames=(begin, end) of it) as .bvh, .glb or .gltf.");
}
