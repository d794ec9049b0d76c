// Joint, Skeleton and Motion for Python (motion_binding.h).
#include "python/motion_binding.h"

#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "motiondb/kinematics.h"
#include "python/errors.h"

namespace motiondb::python {

namespace py = pybind11;

namespace {

Channel ParseChannel(const std::string& name) {
  for (int c = 0; c < kChannelKinds; ++c)
    if (ChannelName(static_cast<Channel>(c)) == name) return static_cast<Channel>(c);
  throw StatusError(Status::InvalidArgument("unknown channel '" + name + "' (Xposition ... Zrotation)"));
}

std::vector<std::string> ChannelNames(const std::vector<Channel>& channels) {
  std::vector<std::string> out;
  for (Channel c : channels) out.emplace_back(ChannelName(c));
  return out;
}

std::vector<Channel> ParseChannels(const std::vector<std::string>& names) {
  std::vector<Channel> out;
  for (const std::string& n : names) out.push_back(ParseChannel(n));
  return out;
}

void CheckShape(const Motion& m) {
  if (m.values.size() != static_cast<size_t>(m.frame_count) * m.channel_count())
    throw StatusError(Status::InvalidArgument("the motion holds " + std::to_string(m.values.size()) +
                                              " values, its skeleton needs " + std::to_string(m.channel_count()) +
                                              " per frame"));
}

// (frames, channels) float32 over the motion's own values; `owner` keeps it alive.
py::array_t<float> ChannelsView(Motion& m, py::handle owner) {
  CheckShape(m);
  const auto c = static_cast<py::ssize_t>(m.channel_count());
  return py::array_t<float>({static_cast<py::ssize_t>(m.frame_count), c},
                            {static_cast<py::ssize_t>(sizeof(float)) * c, static_cast<py::ssize_t>(sizeof(float))},
                            m.values.data(), owner);
}

void SetChannels(Motion& m, const py::array_t<float, py::array::c_style | py::array::forcecast>& values) {
  const size_t c = m.channel_count();
  if (values.ndim() != 2 || static_cast<size_t>(values.shape(1)) != c)
    throw StatusError(Status::InvalidArgument("channels must be an array of shape (frames, " + std::to_string(c) +
                                              ") for this skeleton"));
  if (values.shape(0) > static_cast<py::ssize_t>(UINT32_MAX))
    throw StatusError(Status::InvalidArgument("more than 2^32 - 1 frames"));
  m.frame_count = static_cast<uint32_t>(values.shape(0));
  m.values.assign(values.data(), values.data() + values.size());
}

std::string Repr(const Motion& m) {
  return "<motiondb.Motion " + std::to_string(m.frame_count) + " frames at " + std::to_string(m.fps()) + " fps, " +
         std::to_string(m.skeleton.joints.size()) + " joints, " + std::to_string(m.channel_count()) + " channels>";
}

}  // namespace

FramesArg ParseFrames(const std::optional<py::tuple>& frames) {
  FramesArg out;
  if (!frames) return out;
  if (frames->size() != 2) throw StatusError(Status::InvalidArgument("frames must be a pair (begin, end)"));
  const auto bound = [](py::handle h) -> std::optional<uint32_t> {
    if (h.is_none()) return std::nullopt;
    const long long v = h.cast<long long>();
    if (v < 0 || v > static_cast<long long>(UINT32_MAX))
      throw StatusError(Status::InvalidArgument("frame " + std::to_string(v) + " is out of range"));
    return static_cast<uint32_t>(v);
  };
  out.begin = bound((*frames)[0]);
  out.end = bound((*frames)[1]);
  if (out.begin && out.end && *out.begin >= *out.end)
    throw StatusError(Status::InvalidArgument("frames " + std::to_string(*out.begin) + ":" + std::to_string(*out.end) +
                                              " select no frames (begin must be less than end)"));
  return out;
}

Status ResolveFrames(const FramesArg& frames, uint32_t count, uint32_t* begin, uint32_t* end) {
  *begin = frames.begin.value_or(0);
  *end = frames.end.value_or(count);
  if (!frames.begin && !frames.end) return Status::OK();  // every frame, even of an empty capture
  if (*begin >= *end || *end > count)
    return Status::InvalidArgument("frames " + std::to_string(*begin) + ":" + std::to_string(*end) +
                                   " are outside the capture, which has frames 0:" + std::to_string(count));
  return Status::OK();
}

std::pair<uint32_t, uint32_t> FrameRange(const std::optional<py::tuple>& frames, uint32_t count) {
  uint32_t begin = 0, end = count;
  if (!frames) return {begin, end};
  const Status s = ResolveFrames(ParseFrames(frames), count, &begin, &end);
  if (!s.ok()) throw StatusError(s);
  return {begin, end};
}

py::array_t<float> Positions(const Motion& motion, uint32_t begin, uint32_t end) {
  auto xyz = std::make_unique<std::vector<float>>();
  Status s;
  {
    py::gil_scoped_release release;
    s = JointPositions(motion, begin, std::min(end, motion.frame_count), xyz.get());
  }
  ThrowIfError(s);
  const float* data = xyz->data();
  const size_t values = xyz->size();
  py::capsule owner(xyz.release(), [](void* p) { delete static_cast<std::vector<float>*>(p); });
  const auto joints = static_cast<py::ssize_t>(motion.skeleton.joints.size());
  const auto frames = static_cast<py::ssize_t>(values / (3 * std::max<size_t>(1, motion.skeleton.joints.size())));
  return py::array_t<float>({frames, joints, py::ssize_t{3}}, data, owner);
}

void RegisterMotion(py::module_& m) {
  py::class_<Joint>(m, "Joint", "One joint of a skeleton: its name, parent index, offset and channels.")
      .def(py::init([](std::string name, int32_t parent, std::array<double, 3> offset,
                       std::vector<std::string> channels, std::optional<std::array<double, 3>> end_site) {
             Joint j;
             j.name = std::move(name);
             j.parent = parent;
             j.offset = offset;
             j.channels = ParseChannels(channels);
             j.end_site = end_site;
             return j;
           }),
           py::arg("name"), py::arg("parent") = -1, py::arg("offset") = std::array<double, 3>{},
           py::arg("channels") = std::vector<std::string>{}, py::arg("end_site") = py::none())
      .def_readwrite("name", &Joint::name)
      .def_readwrite("parent", &Joint::parent, "Index of the parent joint; -1 for the root.")
      .def_readwrite("offset", &Joint::offset, "Rest translation from the parent, in the parent's frame.")
      .def_property(
          "channels", [](const Joint& j) { return ChannelNames(j.channels); },
          [](Joint& j, const std::vector<std::string>& names) { j.channels = ParseChannels(names); },
          "Channel names in file order (\"Xposition\" ... \"Zrotation\").")
      .def_readwrite("end_site", &Joint::end_site)
      .def_readwrite("axis", &Joint::axis, "ASF/AMC only: the bone's axis frame (Euler angles).")
      .def_readwrite("axis_order", &Joint::axis_order)
      .def("__repr__", [](const Joint& j) {
        return "<motiondb.Joint " + j.name + " parent=" + std::to_string(j.parent) + " channels=" +
               std::to_string(j.channels.size()) + ">";
      });

  py::class_<Skeleton>(m, "Skeleton", "Joints, parents before children; joint 0 is the root.")
      .def(py::init([](std::vector<Joint> joints, bool angles_in_radians) {
             Skeleton s;
             s.joints = std::move(joints);
             s.angles_in_radians = angles_in_radians;
             return s;
           }),
           py::arg("joints"), py::arg("angles_in_radians") = false)
      .def_readwrite("joints", &Skeleton::joints, "A copy of the joints (assign a list to change them).")
      .def_readwrite("name", &Skeleton::name)
      .def_readwrite("angles_in_radians", &Skeleton::angles_in_radians)
      .def_property_readonly("joint_names",
                             [](const Skeleton& s) {
                               std::vector<std::string> names;
                               for (const Joint& j : s.joints) names.push_back(j.name);
                               return names;
                             })
      .def_property_readonly("channel_names",
                             [](const Skeleton& s) {
                               std::vector<std::string> names;
                               for (const Joint& j : s.joints)
                                 for (Channel c : j.channels) names.push_back(j.name + "." + std::string(ChannelName(c)));
                               return names;
                             },
                             "\"<joint>.<channel>\" for every column of Motion.channels.")
      .def_property_readonly("channel_count", &Skeleton::channel_count)
      .def("find", &Skeleton::find, py::arg("name"), "Index of the joint named `name`, or -1.")
      .def("__len__", [](const Skeleton& s) { return s.joints.size(); })
      .def("__repr__", [](const Skeleton& s) {
        return "<motiondb.Skeleton " + std::to_string(s.joints.size()) + " joints, " +
               std::to_string(s.channel_count()) + " channels>";
      });

  py::class_<Motion, std::shared_ptr<Motion>>(
      m, "Motion",
      "A capture in memory: a skeleton, a frame rate and every frame's channel values (float32, "
      "frames x channels, degrees for rotations unless the skeleton says radians).")
      .def(py::init([](Skeleton skeleton, const py::array_t<float, py::array::c_style | py::array::forcecast>& channels,
                       double fps) {
             if (!(fps > 0)) throw StatusError(Status::InvalidArgument("fps must be positive"));
             auto motion = std::make_shared<Motion>();
             motion->skeleton = std::move(skeleton);
             motion->frame_time = 1.0 / fps;
             SetChannels(*motion, channels);
             return motion;
           }),
           py::arg("skeleton"), py::arg("channels"), py::arg("fps") = 30.0)
      .def_readwrite("skeleton", &Motion::skeleton)
      .def_property(
          "channels", [](py::object self) { return ChannelsView(self.cast<Motion&>(), self); },
          [](Motion& motion, const py::array_t<float, py::array::c_style | py::array::forcecast>& v) {
            SetChannels(motion, v);
          },
          "float32 array (frames, channels) over the motion's values; writable. Assigning an array "
          "of another frame count changes the frame count.")
      .def_readwrite("frame_time", &Motion::frame_time, "Seconds per frame.")
      .def_property(
          "fps", &Motion::fps,
          [](Motion& motion, double fps) {
            if (!(fps > 0)) throw StatusError(Status::InvalidArgument("fps must be positive"));
            motion.frame_time = 1.0 / fps;
          })
      .def_property_readonly("frames", [](const Motion& motion) { return motion.frame_count; })
      .def_property_readonly("source", [](const Motion& motion) { return std::string(SourceFormatName(motion.source)); })
      .def(
          "positions",
          [](const Motion& motion, std::optional<py::tuple> frames) {
            auto [begin, end] = FrameRange(frames, motion.frame_count);
            return Positions(motion, begin, end);
          },
          py::arg("frames") = py::none(),
          "World positions of every joint: float32 (frames, joints, 3), in the capture's length units.")
      .def("__len__", [](const Motion& motion) { return motion.frame_count; })
      .def("__repr__", &Repr);
}

}  // namespace motiondb::python
