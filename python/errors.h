// motiondb.Error and its subclasses, one per Status code: how a failed call
// reaches Python. Every binding turns a non-OK Status into a C++ StatusError
// (ThrowIfError); the translator registered by RegisterErrors raises the
// Python exception of its code, with .code (the code's name) and .message.
#pragma once

#include <pybind11/pybind11.h>

#include <stdexcept>

#include "motiondb/status.h"

namespace motiondb::python {

class StatusError : public std::runtime_error {
 public:
  explicit StatusError(Status status) : std::runtime_error(status.message()), status_(std::move(status)) {}
  const Status& status() const { return status_; }

 private:
  Status status_;
};

inline void ThrowIfError(const Status& s) {
  if (!s.ok()) throw StatusError(s);
}

// Creates motiondb.Error, NotFound, Corruption, InvalidArgument, IOError,
// NotSupported, AlreadyExists, ResourceLimit in `m` and the translator.
void RegisterErrors(pybind11::module_& m);

// The exception object for `status` (for callers that raise it themselves,
// with more attributes).
pybind11::object ErrorFor(const Status& status);

}  // namespace motiondb::python
