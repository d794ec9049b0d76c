// The state behind a Database handle (internal).
#pragma once

#include <filesystem>
#include <memory>

#include "engine/store/lmdb_env.h"
#include "engine/store/records.h"
#include "motiondb/database.h"

namespace motiondb {

struct Database::Impl {
  std::filesystem::path path;
  std::unique_ptr<store::Env> env;
  store::Meta meta;  // as of Open: format version and chunk size (counters are re-read by writers)
};

}  // namespace motiondb
