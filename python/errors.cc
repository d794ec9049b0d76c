#include "python/errors.h"

#include <array>
#include <string>

namespace motiondb::python {

namespace py = pybind11;

namespace {

struct CodeClass {
  Status::Code code;
  const char* name;
  const char* doc;
};

constexpr std::array<CodeClass, 7> kClasses = {{
    {Status::Code::kNotFound, "NotFound", "A sequence, record or file that does not exist."},
    {Status::Code::kCorruption, "Corruption", "Stored bytes that fail verification."},
    {Status::Code::kInvalidArgument, "InvalidArgument", "Bad input: a malformed capture, a bad option or range."},
    {Status::Code::kIOError, "IOError", "The operating system or LMDB failed (not the builtin IOError)."},
    {Status::Code::kNotSupported, "NotSupported", "A newer or foreign format, an unsupported feature."},
    {Status::Code::kAlreadyExists, "AlreadyExists", "A duplicate capture or name."},
    {Status::Code::kResourceLimit, "ResourceLimit", "Input beyond a documented limit."},
}};

// The classes, created once at import; owned by the module (and kept here).
PyObject* g_base = nullptr;
std::array<PyObject*, kClasses.size()> g_classes{};

PyObject* ClassFor(Status::Code code) {
  for (size_t i = 0; i < kClasses.size(); ++i)
    if (kClasses[i].code == code) return g_classes[i];
  return g_base;
}

const char* CodeName(Status::Code code) {
  for (const CodeClass& c : kClasses)
    if (c.code == code) return c.name;
  return "Error";
}

}  // namespace

py::object ErrorFor(const Status& status) {
  py::object type = py::reinterpret_borrow<py::object>(ClassFor(status.code()));
  py::object error = type(status.message());
  error.attr("code") = CodeName(status.code());
  error.attr("message") = status.message();
  return error;
}

void RegisterErrors(py::module_& m) {
  g_base = PyErr_NewExceptionWithDoc(
      "motiondb.Error",
      "Every motiondb failure: .code names the Status code (\"NotFound\", ...), .message is the one-line "
      "message (files: \"path:line: reason\"). A subclass per code.",
      PyExc_Exception, nullptr);
  m.add_object("Error", py::handle(g_base));
  for (size_t i = 0; i < kClasses.size(); ++i) {
    const std::string qualified = std::string("motiondb.") + kClasses[i].name;
    g_classes[i] = PyErr_NewExceptionWithDoc(qualified.c_str(), kClasses[i].doc, g_base, nullptr);
    m.add_object(kClasses[i].name, py::handle(g_classes[i]));
  }
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const StatusError& e) {
      py::object error = ErrorFor(e.status());
      PyErr_SetObject(error.get_type().ptr(), error.ptr());
    }
  });
}

}  // namespace motiondb::python
