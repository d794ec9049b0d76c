// The state behind a Database and a Snapshot handle (internal), and the one
// way engine code reaches it from a handle: internal::Access. The public
// headers declare Database::Impl and Snapshot::Impl without defining them, so
// nothing outside the engine can see an LMDB transaction or a cache.
#pragma once

#include <filesystem>
#include <memory>

#include <mutex>
#include <string>
#include <vector>

#include "engine/db/api_call.h"
#include "engine/index/index_store.h"
#include "engine/query/query_engine.h"
#include "engine/store/lmdb_env.h"
#include "engine/store/records.h"
#include "motiondb/database.h"

namespace motiondb {

struct Database::Impl {
  std::filesystem::path path;
  std::unique_ptr<store::Env> env;
  store::Meta meta;  // as of Open: format version and chunk size (counters are re-read by writers)

  // What queries keep between them: pattern libraries by index generation,
  // and every sequence's signature summary by snapshot (query/hot_index.h).
  query::QueryCaches query_caches;
  // The writer's libraries, valid for index generation `writer_generation`
  // (0: must be reloaded). Only touched inside write transactions, which LMDB
  // serializes, but guarded anyway so a failed write can invalidate it.
  std::mutex writer_mutex;
  std::vector<pattern::PatternLibrary> writer_libraries;
  uint64_t writer_generation = 0;

  std::string data_file;  // path / "data.mdb", named by every damage report

  // Runs the body of a public call through ApiCall (api_call.h).
  template <typename Body>
  Status Call(Body&& body) const noexcept {
    return ApiCall(data_file, std::forward<Body>(body));
  }
};

struct Snapshot::Impl {
  const Database* db = nullptr;
  std::unique_ptr<store::ReadTxn> txn;
};

namespace internal {

// Friend of Database and Snapshot: engine code that needs a handle's state
// (a query against a snapshot, the evaluation reading stored rows) asks here.
struct Access {
  static Database::Impl& Of(const Database& db) { return *db.impl_; }
  static store::ReadTxn& Txn(const Snapshot& snapshot) { return *snapshot.impl_->txn; }
};

}  // namespace internal

// The LMDB read transaction behind `snapshot`, valid while the snapshot lives.
inline store::ReadTxn& SnapshotTxn(const Snapshot& snapshot) { return internal::Access::Txn(snapshot); }

// A Node's byte can hold any value and the engine indexes arrays by it, so
// every entry point that takes a node checks it first.
inline Status CheckNode(Node node) {
  if (static_cast<int>(node) < kNodeCount) return Status::OK();
  return Status::InvalidArgument("node " + std::to_string(static_cast<int>(node)) + " is not one of the " +
                                 std::to_string(kNodeCount) + " nodes");
}

}  // namespace motiondb
