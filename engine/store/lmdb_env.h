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
// Damage (data_file.h, lmdb_guard.h): Open checks data.mdb before LMDB maps
// it (meta pages, file size, table directory), and a writable Open walks every
// page of the snapshot once, so no write starts on a damaged file. Every LMDB
// call that reads pages is guarded, and every key and value LMDB hands back
// is checked to lie inside the file. Damage met at any time — an LMDB
// assertion or fault, MDB_CORRUPTED, MDB_PAGE_NOTFOUND, a value past the end
// of the file — is a Corruption status "database damaged: <file>: ..." and
// marks the Env damaged: from then on it refuses every write.
//
// Readers: stale reader slots (a process that died holding a read
// transaction pins the pages it saw, and the file grows) are cleared at Open
// and before every write transaction (mdb_reader_check).
//
// Read-only use: a read-only Open of a database whose lock file this user
// cannot write (or create) opens without it (MDB_NOLOCK): LMDB then records no
// reader, so a writer in another process may reuse pages this one is reading.
// The checksum of every record catches what such a reader would see torn;
// the caveat is in the README.
//
// Thread safety: an Env may be shared by threads. A ReadTxn belongs to one
// thread at a time (MDB_NOTLS lets it move between threads); many may be open at
// once. Writes are serialized by LMDB across threads and processes.
#pragma once

#include <lmdb.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <string>
#include <string_view>
#include <mutex>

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
  kSignatures,
  kSummaries,
  // The second set of the six index tables, in the order of the first
  // (kSegments ...): a build writes the set the index is not in, in bounded
  // transactions, and then points meta/index_slot at it (FORMAT.md, "Index
  // slots").
  kSegments1,
  kPatterns1,
  kPatternLists1,
  kPostings1,
  kSignatures1,
  kSummaries1,
};
inline constexpr int kTableCount = 19;
std::string_view TableName(Table t);

// The index tables come in two slots. Code names the slot-0 table (kSegments
// ...); a transaction reads and writes the one of its slot (Txn::index_slot).
inline constexpr int kIndexSlots = 2;
inline constexpr int kIndexTableCount = 6;
inline constexpr std::array<Table, kIndexTableCount> kIndexTables = {
    Table::kSegments, Table::kPatterns, Table::kPatternLists, Table::kPostings, Table::kSignatures, Table::kSummaries};
// The table `t` (a slot-0 index table, or any other) stands for in `slot`.
inline Table InIndexSlot(Table t, int slot) {
  const int i = static_cast<int>(t);
  const int first = static_cast<int>(Table::kSegments);
  if (slot == 0 || i < first || i >= first + kIndexTableCount) return t;
  return static_cast<Table>(static_cast<int>(Table::kSegments1) + (i - first));
}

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
  // Records and bytes of a table (mdb_stat), in this transaction's index slot
  // or, for TableStatIn, in `slot`.
  Status TableStat(Table t, MDB_stat* out) const { return TableStatIn(t, index_slot_, out); }
  Status TableStatIn(Table t, int slot, MDB_stat* out) const;
  // The id of the snapshot this transaction reads (mdb_txn_id).
  uint64_t id() const;
  MDB_txn* raw() const { return txn_; }
  // The slot of the index tables this transaction reads and writes: the one
  // meta/index_slot names as of its snapshot (0 when absent), unless set.
  int index_slot() const { return index_slot_; }
  // Reads and writes the index tables of `slot` from now on: the build
  // writing the slot readers do not use, verify looking at it.
  void UseIndexSlot(int slot) { index_slot_ = slot; }

 protected:
  Txn(Env* env, MDB_txn* txn);
  // Runs an LMDB call under the guard (lmdb_guard.h) and turns a failure into
  // a Status naming `what`; an earlier failure of this transaction is
  // reported instead of the MDB_BAD_TXN that LMDB gives every later call.
  template <typename Call>
  Status Run(std::string_view what, Call&& call) const;
  // Corruption when a view LMDB returned reaches past the end of the file.
  Status CheckInFile(Table t, const MDB_val& key, const MDB_val& value) const;
  // The table `t` names in this transaction's index slot.
  Table Resolve(Table t) const { return InIndexSlot(t, index_slot_); }
  // Sets index_slot from meta/index_slot (Env, as the transaction begins).
  Status LoadIndexSlot();

  Env* env_;
  MDB_txn* txn_;
  const char* file_end_;  // the map address past the snapshot's last page
  mutable Status first_error_;
  int index_slot_ = 0;
};

class ReadTxn : public Txn {
 public:
  ~ReadTxn();
  ReadTxn(const ReadTxn&) = delete;
  ReadTxn& operator=(const ReadTxn&) = delete;

 private:
  friend class Env;
  ReadTxn(Env* env, MDB_txn* txn, std::shared_lock<std::shared_timed_mutex> lock);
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
  WriteTxn(Env* env, MDB_txn* txn);
  bool map_full_ = false;  // a Put failed for lack of map space
};

struct EnvOptions {
  bool create_if_missing = false;
  bool read_only = false;
  uint64_t initial_map_bytes = uint64_t{1} << 30;  // grows by doubling when full
};

// Converts an LMDB or errno return code of environment `path` into a Status:
// a full disk (ENOSPC, or EIO — LMDB's code for a short write — while the
// filesystem is all but full) is "no space left on device (DB <path>)",
// ENOMEM is ResourceLimit, MDB_CORRUPTED and MDB_PAGE_NOTFOUND are damage.
Status LmdbError(int rc, const std::string& path, std::string_view what);

class Env {
 public:
  // Opens the environment in directory `path`, after the checks of
  // data_file.h (and, unless read-only, the walk of every page): a damaged
  // file is Corruption "database damaged: <path>/data.mdb: ...".
  static Status Open(const std::string& path, const EnvOptions& options, std::unique_ptr<Env>* out);
  ~Env();
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;

  // Starts a read transaction (a consistent snapshot).
  Status BeginRead(std::unique_ptr<ReadTxn>* out);

  // Runs `fn` in a write transaction and commits it if fn returns OK; otherwise
  // aborts and returns fn's status. See the file comment on retries. Refused
  // (Corruption) once the environment is marked damaged.
  Status Write(const std::function<Status(WriteTxn&)>& fn);

  // Writes a compacted copy of the database into directory `dir` (which must
  // exist and hold no data.mdb) from one read snapshot (mdb_env_copy2 with
  // MDB_CP_COMPACT), while writers go on. The caller checks the source first
  // (LMDB's copy walks every page and is not guarded).
  Status CopyCompacted(const std::string& dir);

  // Clears reader slots left by processes that died (mdb_reader_check);
  // *cleared (may be null) gets their number.
  Status ClearStaleReaders(int* cleared = nullptr);

  // Unmaps from this process the file's pages it has read (madvise
  // MADV_DONTNEED on the map): they stay in the page cache, and the next
  // read of one maps it again. A pass over the whole database (index build)
  // calls it as it goes, so its resident set holds the pages of the last
  // stretch it read, not the file's. Safe while transactions read: the map
  // is shared and read-only, so no data lives only in it.
  void DropMappedPages();

  // Damage met by this environment (see the file comment), or OK.
  Status damage() const;
  bool damaged() const { return damaged_.load(std::memory_order_acquire); }
  // Marks the environment damaged (the first finding is kept) and returns it.
  Status NoteDamage(const Status& s);
  // Converts a failed LMDB code of a call on this environment (see LmdbError;
  // kTripped and damage codes mark it damaged).
  Status Failure(int rc, std::string_view what, const std::string& trip = {});

  MDB_dbi dbi(Table t) const { return dbis_[static_cast<int>(t)]; }
  // False for a table a later motiondb added that this database, opened
  // read-only, does not have yet: reads see it empty.
  bool has(Table t) const { return dbis_[static_cast<int>(t)] != kAbsentTable; }
  static constexpr MDB_dbi kAbsentTable = ~MDB_dbi{0};
  bool tables_open() const { return tables_open_; }
  const std::string& path() const { return path_; }
  const std::string& data_path() const { return data_path_; }
  uint64_t map_bytes() const { return map_bytes_; }
  bool lockless() const { return lockless_; }
  MDB_env* raw() const { return env_; }
  // The map (for the guard) and where the file's pages end in it.
  uintptr_t map_begin() const { return map_begin_.load(std::memory_order_acquire); }
  uintptr_t map_end() const { return map_end_.load(std::memory_order_acquire); }
  const char* file_end() const;

 private:
  Env() = default;
  Status Grow(uint64_t new_size);  // new_size 0: adopt another process's size
  Status OpenTables(bool create);
  Status CheckAllPages();
  void UpdateMapRange();

  MDB_env* env_ = nullptr;
  std::array<MDB_dbi, kTableCount> dbis_{};
  std::string path_, data_path_;
  bool read_only_ = false;
  bool lockless_ = false;
  bool tables_open_ = false;  // OpenTables done: transactions before it read no table
  uint64_t map_bytes_ = 0;
  uint32_t page_size_ = 4096;
  std::atomic<uintptr_t> map_begin_{0}, map_end_{0};
  std::shared_timed_mutex resize_mutex_;  // shared: any open txn; exclusive: resizing
  std::atomic<bool> damaged_{false};
  mutable std::mutex damage_mutex_;
  Status damage_;
};

}  // namespace motiondb::store
