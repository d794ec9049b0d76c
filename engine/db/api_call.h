// The boundary of every public Database call: no exception crosses it, and a
// damaged database is reported as such.
#pragma once

#include <exception>
#include <filesystem>
#include <new>
#include <string>
#include <string_view>

#include "engine/store/data_file.h"
#include "motiondb/status.h"

namespace motiondb {

// The Status for the exception being handled (call it from a catch block):
// std::bad_alloc is ResourceLimit, anything else IOError, naming `data_file`.
// If even the message cannot be allocated, a message short enough for the
// string's own buffer stands in.
inline Status CurrentExceptionStatus(std::string_view data_file) noexcept {
  try {
    try {
      throw;
    } catch (const std::bad_alloc&) {
      return Status::ResourceLimit("out of memory (" + std::string(data_file) + ")");
    } catch (const std::exception& e) {
      return Status::IOError(std::string(data_file) + ": unexpected error: " + e.what());
    } catch (...) {
      return Status::IOError(std::string(data_file) + ": unexpected error");
    }
  } catch (...) {
    return Status::ResourceLimit("out of memory");
  }
}

// Runs `body` (returning a Status) for a call on the database whose LMDB file
// is `data_file`: a Corruption becomes "database damaged: <data_file>: ..."
// (store::AsDamage), and an exception becomes a Status, so callers get a
// Status whatever happens inside.
template <typename Body>
Status ApiCall(std::string_view data_file, Body&& body) noexcept {
  try {
    return store::AsDamage(body(), data_file);
  } catch (...) {
    return CurrentExceptionStatus(data_file);
  }
}

// The same for a call that names the database by its directory (the name of
// its file is made inside, where a failed allocation is caught too).
template <typename Body>
Status ApiCallAt(const std::filesystem::path& dir, Body&& body) noexcept {
  try {
    const std::string data_file = (dir / "data.mdb").string();
    return ApiCall(data_file, std::forward<Body>(body));
  } catch (...) {
    return CurrentExceptionStatus("data.mdb");
  }
}

// Removes a database directory a call was writing unless the call kept it
// (also when an exception unwinds past it).
struct RemoveUnlessKept {
  std::filesystem::path dir;
  bool keep = false;
  ~RemoveUnlessKept() {
    std::error_code ec;
    if (!keep) std::filesystem::remove_all(dir, ec);
  }
};

}  // namespace motiondb
