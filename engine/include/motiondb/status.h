// Status: the outcome of every fallible motiondb call.
//
// motiondb reports errors as values, never as exceptions across the API. A Status
// is either OK or carries a code and a one-line message that names what failed
// (for input files: "path:line: reason"). Statuses are cheap to copy when OK.
// Status is [[nodiscard]]: a call whose outcome is dropped is a compile warning;
// where ignoring one is right, say why and cast it to void.
//
// Thread safety: a Status is a plain value; distinct objects may be used from
// distinct threads freely.
#pragma once

#include <string>
#include <string_view>
#include <utility>

namespace motiondb {

class [[nodiscard]] Status {
 public:
  // The codes are part of the API (tools map them to exit statuses); they are
  // never persisted.
  enum class Code {
    kOk = 0,
    kNotFound,         // a sequence, record or file that does not exist
    kCorruption,       // stored bytes that fail verification (checksum, schema, references)
    kInvalidArgument,  // bad input: a malformed capture, a bad option, an unknown node
    kIOError,          // the operating system or LMDB failed
    kNotSupported,     // a newer or foreign format, an unsupported feature
    kAlreadyExists,    // a duplicate capture or name
    kResourceLimit,    // input beyond a documented limit (frames, joints, nesting)
  };

  Status() = default;  // OK
  static Status OK() { return Status(); }
  static Status NotFound(std::string msg) { return Status(Code::kNotFound, std::move(msg)); }
  static Status Corruption(std::string msg) { return Status(Code::kCorruption, std::move(msg)); }
  static Status InvalidArgument(std::string msg) {
    return Status(Code::kInvalidArgument, std::move(msg));
  }
  static Status IOError(std::string msg) { return Status(Code::kIOError, std::move(msg)); }
  static Status NotSupported(std::string msg) { return Status(Code::kNotSupported, std::move(msg)); }
  static Status AlreadyExists(std::string msg) {
    return Status(Code::kAlreadyExists, std::move(msg));
  }
  static Status ResourceLimit(std::string msg) {
    return Status(Code::kResourceLimit, std::move(msg));
  }

  bool ok() const { return code_ == Code::kOk; }
  bool IsNotFound() const { return code_ == Code::kNotFound; }
  bool IsCorruption() const { return code_ == Code::kCorruption; }
  bool IsInvalidArgument() const { return code_ == Code::kInvalidArgument; }
  bool IsIOError() const { return code_ == Code::kIOError; }
  bool IsNotSupported() const { return code_ == Code::kNotSupported; }
  bool IsAlreadyExists() const { return code_ == Code::kAlreadyExists; }
  bool IsResourceLimit() const { return code_ == Code::kResourceLimit; }

  Code code() const { return code_; }
  // The message alone, without the code name.
  const std::string& message() const { return message_; }
  // "OK", or "<code name>: <message>".
  std::string ToString() const;

  // Returns a copy whose message is "<prefix>: <message>" (e.g. a file name).
  Status WithContext(std::string_view prefix) const;

 private:
  Status(Code code, std::string msg) : code_(code), message_(std::move(msg)) {}

  Code code_ = Code::kOk;
  std::string message_;
};

// Propagates a non-OK status to the caller.
#define MOTIONDB_RETURN_IF_ERROR(expr)           \
  do {                                           \
    ::motiondb::Status _motiondb_s = (expr);     \
    if (!_motiondb_s.ok()) return _motiondb_s;   \
  } while (0)

}  // namespace motiondb
