// A thin RAII layer over one LMDB environment: the named sub-databases, read and
// write transactions, and a map that grows by itself.
//
// Growth: LMDB fails a write with MDB_MAP_FULL when the map is full. Env::Write
// then aborts the transaction, doubles the map (mdb_env_set_mapsize, which needs
// no transaction of this process to be active — a shared_mutex held by every
// transaction guarantees that) and runs the write function again from the start.
// So a write function must be a pure function of the database: it may be run
// more than once and only the last run commits. A map enlarged by another
// process shows up as MDB_MAP_RESIZED and is adopted the same way.
//
// Thread safety: an Env may be shared by threads. A ReadTxn belongs to one
// thread at a time (MDB_NOTLS lets it move between threads); many may be open at
// once. Writes are serialized by LMDB across threads and processes.
#pragma once

#include <lmdb.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <string>
#include <string_view>

#include "motiondb/status.h"

namespace motiondb::store {

// The named sub-databases. Their names are persisted (FORMAT.md).
enum class Table : int {
  kMeta = 0,
  kSkeletons,
  kSkeletonHashes,
  kSequences,
  kNames,
  kHashes,
  kFrames,
  kSegments,
  kPatterns,
  kPatternLists,
  kPostings,
};
inline constexpr int kTableCount = 11;
std::string_view TableName(Table t);

// Converts an LMDB return code into a Status ("<what>: <mdb_strerror>").
Status LmdbStatus(int rc, std::string_view what);

class Env;

// Operations common to read and write transactions.
class Txn {
 public:
  // Looks up `key`. NotFound when absent. The view points into the map and is
  // valid until the transaction ends or (write txn) the next write.
  Status Get(Table t, std::string_view key, std::string_view* value) const;
  // Calls fn(key, value) for every record of `t` whose key starts with `prefix`,
  // in key order, until fn returns false or a non-OK status stops the walk.
  Status Scan(Table t, std::string_view prefix,
              const std::function<bool(std::string_view, std::string_view)>& fn) const;
  // The record with the greatest key <= `key` among those starting with
  // `prefix` (`key` itself must start with it): NotFound when there is none.
  // The views are valid as for Get.
  Status Floor(Table t, std::string_view prefix, std::string_view key, std::string_view* found_key,
               std::string_view* value) const;
  // Records and bytes of a table (mdb_stat).
  Status TableStat(Table t, MDB_stat* out) const;
  MDB_txn* raw() const { return txn_; }

 protected:
  Txn(Env* env, MDB_txn* txn) : env_(env), txn_(txn) {}
  Env* env_;
  MDB_txn* txn_;
};

class ReadTxn : public Txn {
 public:
  ~ReadTxn();
  ReadTxn(const ReadTxn&) = delete;
  ReadTxn& operator=(const ReadTxn&) = delete;

 private:
  friend class Env;
  ReadTxn(Env* env, MDB_txn* txn, std::shared_lock<std::shared_timed_mutex> lock)
      : Txn(env, txn), lock_(std::move(lock)) {}
  std::shared_lock<std::shared_timed_mutex> lock_;
};

class WriteTxn : public Txn {
 public:
  Status Put(Table t, std::string_view key, std::string_view value);
  // NotFound when absent.
  Status Delete(Table t, std::string_view key);
  // Deletes every record of `t` whose key starts with `prefix`.
  Status DeletePrefix(Table t, std::string_view prefix);
  // Empties a table.
  Status Clear(Table t);

 private:
  friend class Env;
  WriteTxn(Env* env, MDB_txn* txn) : Txn(env, txn) {}
  bool map_full_ = false;  // a Put failed for lack of map space
};

struct EnvOptions {
  bool create_if_missing = false;
  bool read_only = false;
  uint64_t initial_map_bytes = uint64_t{1} << 30;  // grows by doubling when full
};

class Env {
 public:
  // Opens the environment in directory `path`.
  static Status Open(const std::string& path, const EnvOptions& options, std::unique_ptr<Env>* out);
  ~Env();
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;

  // Starts a read transaction (a consistent snapshot).
  Status BeginRead(std::unique_ptr<ReadTxn>* out);

  // Runs `fn` in a write transaction and commits it if fn returns OK; otherwise
  // aborts and returns fn's status. See the file comment on retries.
  Status Write(const std::function<Status(WriteTxn&)>& fn);

  MDB_dbi dbi(Table t) const { return dbis_[static_cast<int>(t)]; }
  const std::string& path() const { return path_; }
  uint64_t map_bytes() const { return map_bytes_; }
  MDB_env* raw() const { return env_; }

 private:
  Env() = default;
  Status Grow(uint64_t new_size);  // new_size 0: adopt another process's size
  Status OpenTables(bool create);

  MDB_env* env_ = nullptr;
  std::array<MDB_dbi, kTableCount> dbis_{};
  std::string path_;
  bool read_only_ = false;
  uint64_t map_bytes_ = 0;
  std::shared_timed_mutex resize_mutex_;  // shared: any open txn; exclusive: resizing
};

}  // namespace motiondb::store
