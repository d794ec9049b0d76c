// The state behind a Database handle (internal).
#pragma once

#include <filesystem>
#include <memory>

#include <mutex>
#include <string>
#include <vector>

#include "engine/index/index_store.h"
#include "engine/store/lmdb_env.h"
#include "engine/store/records.h"
#include "motiondb/database.h"

namespace motiondb {

struct Database::Impl {
  std::filesystem::path path;
  std::unique_ptr<store::Env> env;
  store::Meta meta;  // as of Open: format version and chunk size (counters are re-read by writers)

  // Pattern libraries for queries, by index generation.
  index::LibraryCache read_libraries;
  // The writer's libraries, valid for index generation `writer_generation`
  // (0: must be reloaded). Only touched inside write transactions, which LMDB
  // serializes, but guarded anyway so a failed write can invalidate it.
  std::mutex writer_mutex;
  std::vector<pattern::PatternLibrary> writer_libraries;
  uint64_t writer_generation = 0;
};

// A Node's byte can hold any value and the engine indexes arrays by it, so
// every entry point that takes a node checks it first.
inline Status CheckNode(Node node) {
  if (static_cast<int>(node) < kNodeCount) return Status::OK();
  return Status::InvalidArgument("node " + std::to_string(static_cast<int>(node)) + " is not one of the " +
                                 std::to_string(kNodeCount) + " nodes");
}

}  // namespace motiondb
