#include "engine/store/lmdb_env.h"

#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "engine/store/data_file.h"
#include "engine/store/lmdb_guard.h"
#include "engine/store/records.h"
#include "format/keys.h"

namespace motiondb::store {

namespace {

constexpr std::string_view kTableNames[kTableCount] = {
    "meta",    "skeletons", "skeleton_hashes", "sequences",     "names",   "hashes",
    "frames",  "segments",  "patterns",        "pattern_lists", "postings",      "signatures",
    "summaries", "segments.1", "patterns.1", "pattern_lists.1", "postings.1", "signatures.1",
    "summaries.1",
};

// Tables added after the first databases were made: a writable open creates
// one that is missing, a read-only open reads it as empty (FORMAT.md, "Tables").
bool AddedLater(int table) {
  const Table t = static_cast<Table>(table);
  return t == Table::kSignatures || t == Table::kSummaries || InIndexSlot(Table::kSegments, 1) <= t;
}

// How long a writer that needs a bigger map waits for this process's readers to
// finish. Long enough for any query; short enough to report a stuck reader.
constexpr auto kResizeWait = std::chrono::seconds(30);

// A fault this far past the end of the map is still LMDB reading a damaged
// page near the end (a node's offset and its key size each reach 64 KiB).
constexpr uintptr_t kFaultSlack = 256 * 1024;

// LMDB reports a short write as EIO, and a short write is how a full disk
// shows: EIO while the filesystem has less than this left is a full disk.
// One MiB is far below what any filesystem keeps free in normal use, far
// above the few blocks a failed write leaves.
constexpr uint64_t kFullDiskBytes = 1 << 20;

MDB_val Val(std::string_view s) { return MDB_val{s.size(), const_cast<char*>(s.data())}; }
std::string_view View(const MDB_val& v) { return {static_cast<const char*>(v.mv_data), v.mv_size}; }

// Closes a cursor however the scope ends (a callback may throw).
struct CursorCloser {
  MDB_cursor*& cursor;
  ~CursorCloser() {
    if (cursor) mdb_cursor_close(cursor);
  }
};

bool FilesystemAlmostFull(const std::string& path) {
  struct statvfs st;
  if (statvfs(path.c_str(), &st) != 0) return false;
  const uint64_t blocks = geteuid() == 0 ? st.f_bfree : st.f_bavail;  // root may use the reserve
  return blocks * st.f_frsize < kFullDiskBytes;
}

// Where LMDB mapped `data_path` in this process (it does not say: mdb_env_info's
// me_mapaddr is only the fixed address of MDB_FIXEDMAP). The mapping of that
// file's device and inode `map_bytes` long; {0, 0} when /proc cannot tell.
std::pair<uintptr_t, uintptr_t> FindMap(const std::string& data_path, uint64_t map_bytes) {
  struct stat st;
  if (stat(data_path.c_str(), &st) != 0) return {0, 0};
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    unsigned long long begin = 0, end = 0, offset = 0, inode = 0;
    unsigned major = 0, minor = 0;
    char perms[8] = {};
    if (std::sscanf(line.c_str(), "%llx-%llx %7s %llx %x:%x %llu", &begin, &end, perms, &offset, &major, &minor,
                    &inode) != 7)
      continue;
    if (inode == st.st_ino && makedev(major, minor) == st.st_dev && offset == 0 && end - begin == map_bytes)
      return {static_cast<uintptr_t>(begin), static_cast<uintptr_t>(end)};
  }
  return {0, 0};
}

}  // namespace

std::string_view TableName(Table t) { return kTableNames[static_cast<int>(t)]; }

Status LmdbError(int rc, const std::string& path, std::string_view what) {
  const std::string where = path + ": " + std::string(what);
  switch (rc) {
    case MDB_SUCCESS: return Status::OK();
    case MDB_NOTFOUND: return Status::NotFound(where + ": not found");
    case MDB_CORRUPTED:
    case MDB_PAGE_NOTFOUND: return Damaged(path + "/data.mdb", std::string(what) + ": " + mdb_strerror(rc));
    case MDB_INVALID: return Status::NotSupported(path + ": not a motiondb database (" + mdb_strerror(rc) + ")");
    case MDB_VERSION_MISMATCH: return Status::NotSupported(where + ": " + mdb_strerror(rc));
    case MDB_PANIC:
      return Status::IOError(where + ": an earlier write of this process failed fatally (MDB_PANIC); "
                             "close and reopen the database");
    case MDB_READERS_FULL: return Status::IOError(where + ": every reader slot is taken (MDB_READERS_FULL)");
    case ENOSPC: return Status::IOError("no space left on device (DB " + path + ")");
    case EDQUOT: return Status::IOError("disk quota exceeded (DB " + path + ")");
    case EIO:
      if (FilesystemAlmostFull(path)) return Status::IOError("no space left on device (DB " + path + ")");
      return Status::IOError("I/O error (DB " + path + "): " + std::string(what) + ": " + std::strerror(EIO));
    case ENOMEM: return Status::ResourceLimit("out of memory (DB " + path + "): " + std::string(what));
    default: return Status::IOError(where + ": " + mdb_strerror(rc));
  }
}

// ---- Txn ----

Txn::Txn(Env* env, MDB_txn* txn) : env_(env), txn_(txn), file_end_(env->file_end()) {}

uint64_t Txn::id() const { return mdb_txn_id(txn_); }

template <typename Call>
Status Txn::Run(std::string_view what, Call&& call) const {
  std::string trip;
  const uintptr_t begin = env_->map_begin(), end = env_->map_end();
  const int rc = Guarded(begin, end ? end + kFaultSlack : 0, &trip, call);
  if (rc == MDB_SUCCESS) return Status::OK();
  if (rc == MDB_NOTFOUND) return Status::NotFound(std::string(what) + ": no such key");
  if (rc == MDB_BAD_TXN && !first_error_.ok()) return first_error_;
  Status s = env_->Failure(rc, what, trip);
  if (first_error_.ok()) first_error_ = s;
  return s;
}

Status Txn::CheckInFile(Table t, const MDB_val& key, const MDB_val& value) const {
  const uintptr_t begin = env_->map_begin(), end = env_->map_end();
  const uintptr_t limit = reinterpret_cast<uintptr_t>(file_end_);
  for (const MDB_val* v : {&key, &value}) {
    const uintptr_t p = reinterpret_cast<uintptr_t>(v->mv_data);
    if (p < begin || p >= end) continue;  // not in the map: a page this write transaction made
    if (p > limit || v->mv_size > limit - p) {
      Status s = env_->NoteDamage(Damaged(env_->data_path(), "table '" + std::string(TableName(t)) + "': a " +
                                                                 std::to_string(v->mv_size) +
                                                                 "-byte value reaches past the end of the file"));
      if (first_error_.ok()) first_error_ = s;
      return s;
    }
  }
  return Status::OK();
}

Status Txn::LoadIndexSlot() {
  if (!env_->tables_open()) return Status::OK();  // Open's own page walk
  std::string_view value;
  Status s = Get(Table::kMeta, format::kIndexSlotKey, &value);
  if (s.IsNotFound()) return index_slot_ = 0, Status::OK();
  MOTIONDB_RETURN_IF_ERROR(s);
  uint64_t slot = 0;
  MOTIONDB_RETURN_IF_ERROR(DecodeIdRef(format::RecordType::kIndexSlot, format::kIndexSlotKey, value, &slot));
  if (slot >= kIndexSlots)
    return env_->NoteDamage(Damaged(env_->data_path(), "meta/index_slot names slot " + std::to_string(slot)));
  index_slot_ = static_cast<int>(slot);
  return Status::OK();
}

Status Txn::Get(Table t, std::string_view key, std::string_view* value) const {
  t = Resolve(t);
  if (!env_->has(t)) return Status::NotFound(std::string(TableName(t)) + ": no such key");
  MDB_val k = Val(key), v{0, nullptr};
  Status s = Run(TableName(t), [&] { return mdb_get(txn_, env_->dbi(t), &k, &v); });
  if (!s.ok()) return s;
  MOTIONDB_RETURN_IF_ERROR(CheckInFile(t, k, v));
  *value = View(v);
  return Status::OK();
}

Status Txn::Scan(Table t, std::string_view prefix,
                 const std::function<bool(std::string_view, std::string_view)>& fn) const {
  t = Resolve(t);
  if (!env_->has(t)) return Status::OK();
  MDB_cursor* cursor = nullptr;
  CursorCloser closer{cursor};
  Status s = Run(TableName(t), [&] { return mdb_cursor_open(txn_, env_->dbi(t), &cursor); });
  if (!s.ok()) return s;
  MDB_val k = Val(prefix), v{0, nullptr};
  MDB_cursor_op op = prefix.empty() ? MDB_FIRST : MDB_SET_RANGE;
  for (;;) {
    s = Run(TableName(t), [&] { return mdb_cursor_get(cursor, &k, &v, op); });
    if (!s.ok()) break;
    if (s = CheckInFile(t, k, v); !s.ok()) break;
    std::string_view key = View(k);
    if (key.substr(0, prefix.size()) != prefix) break;
    if (!fn(key, View(v))) break;
    op = MDB_NEXT;
  }
  return s.IsNotFound() ? Status::OK() : s;
}

Status Txn::Floor(Table t, std::string_view prefix, std::string_view key, std::string_view* found_key,
                  std::string_view* value) const {
  t = Resolve(t);
  if (!env_->has(t)) return Status::NotFound(std::string(TableName(t)) + ": no key at or below");
  MDB_cursor* cursor = nullptr;
  CursorCloser closer{cursor};
  Status s = Run(TableName(t), [&] { return mdb_cursor_open(txn_, env_->dbi(t), &cursor); });
  if (!s.ok()) return s;
  MDB_val k = Val(key), v{0, nullptr};
  // The first key >= `key`; unless it is `key` itself, the floor is the one before.
  s = Run(TableName(t), [&] { return mdb_cursor_get(cursor, &k, &v, MDB_SET_RANGE); });
  if (s.IsNotFound()) s = Run(TableName(t), [&] { return mdb_cursor_get(cursor, &k, &v, MDB_LAST); });
  else if (s.ok() && View(k) != key) s = Run(TableName(t), [&] { return mdb_cursor_get(cursor, &k, &v, MDB_PREV); });
  if (s.IsNotFound()) return Status::NotFound(std::string(TableName(t)) + ": no key at or below");
  MOTIONDB_RETURN_IF_ERROR(s);
  MOTIONDB_RETURN_IF_ERROR(CheckInFile(t, k, v));
  // MDB_LAST and MDB_PREV may land on a key that is <= `key` but outside the prefix.
  if (View(k) > key || View(k).substr(0, prefix.size()) != prefix)
    return Status::NotFound(std::string(TableName(t)) + ": no key at or below");
  *found_key = View(k), *value = View(v);
  return Status::OK();
}

Status Txn::TableStatIn(Table t, int slot, MDB_stat* out) const {
  t = InIndexSlot(t, slot);
  if (!env_->has(t)) return *out = MDB_stat{}, Status::OK();
  return Run(TableName(t), [&] { return mdb_stat(txn_, env_->dbi(t), out); });
}

ReadTxn::ReadTxn(Env* env, MDB_txn* txn, std::shared_lock<std::shared_timed_mutex> lock)
    : Txn(env, txn), lock_(std::move(lock)) {}

ReadTxn::~ReadTxn() { mdb_txn_abort(txn_); }

// ---- WriteTxn ----

WriteTxn::WriteTxn(Env* env, MDB_txn* txn) : Txn(env, txn) {}

Status WriteTxn::Put(Table t, std::string_view key, std::string_view value) {
  t = Resolve(t);
  MDB_val k = Val(key), v = Val(value);
  int rc = MDB_SUCCESS;
  Status s = Run(TableName(t), [&] { return rc = mdb_put(txn_, env_->dbi(t), &k, &v, 0); });
  if (rc == MDB_MAP_FULL) map_full_ = true;
  return s;
}

Status WriteTxn::Delete(Table t, std::string_view key) {
  t = Resolve(t);
  MDB_val k = Val(key);
  Status s = Run(TableName(t), [&] { return mdb_del(txn_, env_->dbi(t), &k, nullptr); });
  if (s.IsNotFound()) return Status::NotFound(std::string(TableName(t)) + ": no such key");
  return s;
}

Status WriteTxn::DeletePrefix(Table t, std::string_view prefix) {
  t = Resolve(t);
  MDB_cursor* cursor = nullptr;
  CursorCloser closer{cursor};
  Status s = Run(TableName(t), [&] { return mdb_cursor_open(txn_, env_->dbi(t), &cursor); });
  if (!s.ok()) return s;
  MDB_val k = Val(prefix), v{0, nullptr};
  s = Run(TableName(t), [&] { return mdb_cursor_get(cursor, &k, &v, prefix.empty() ? MDB_FIRST : MDB_SET_RANGE); });
  while (s.ok() && View(k).substr(0, prefix.size()) == prefix) {
    s = Run(TableName(t), [&] { return mdb_cursor_del(cursor, 0); });
    if (!s.ok()) break;
    // After a delete the cursor sits on the next record, or past the last.
    s = Run(TableName(t), [&] {
      const int rc = mdb_cursor_get(cursor, &k, &v, MDB_GET_CURRENT);
      return rc == EINVAL ? MDB_NOTFOUND : rc;
    });
    if (s.IsNotFound()) s = Run(TableName(t), [&] { return mdb_cursor_get(cursor, &k, &v, MDB_NEXT); });
  }
  return s.IsNotFound() ? Status::OK() : s;
}

Status WriteTxn::Clear(Table t) {
  t = Resolve(t);
  return Run(TableName(t), [&] { return mdb_drop(txn_, env_->dbi(t), 0); });
}

// ---- Env ----

Status Env::Open(const std::string& path, const EnvOptions& options, std::unique_ptr<Env>* out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(path, ec)) {
    if (!options.create_if_missing || options.read_only)
      return Status::NotFound(path + ": no such database directory");
    fs::create_directories(path, ec);
    if (ec) return Status::IOError(path + ": cannot create directory: " + ec.message());
  }
  std::unique_ptr<Env> env(new Env());
  env->path_ = path;
  env->data_path_ = (fs::path(path) / "data.mdb").string();
  env->read_only_ = options.read_only;
  // Before LMDB reads a byte of an existing file (data_file.h says why).
  const bool existed = fs::exists(env->data_path_, ec);
  if (existed) MOTIONDB_RETURN_IF_ERROR(CheckAtOpen(env->data_path_));
  InstallFaultHandlers();
  unsigned flags = MDB_NOTLS | (options.read_only ? MDB_RDONLY : 0);
  int rc = MDB_SUCCESS;
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (env->env_) mdb_env_close(env->env_), env->env_ = nullptr;
    rc = mdb_env_create(&env->env_);
    if (rc != MDB_SUCCESS) return LmdbError(rc, path, "create environment");
    mdb_env_set_maxdbs(env->env_, kTableCount);
    mdb_env_set_maxreaders(env->env_, 512);
    mdb_env_set_assert(env->env_, LmdbAssertHook);
    // A database smaller than the initial map keeps its own size (the map never
    // shrinks below the file); mdb_env_info tells the size in force after open.
    mdb_env_set_mapsize(env->env_, options.initial_map_bytes);
    rc = mdb_env_open(env->env_, path.c_str(), flags, 0644);
    // A reader who may not write the lock file (or create it) reads without it.
    if ((rc == EACCES || rc == EPERM) && options.read_only && existed && !(flags & MDB_NOLOCK)) {
      flags |= MDB_NOLOCK;
      env->lockless_ = true;
      continue;
    }
    break;
  }
  if (rc == EACCES || rc == EPERM || rc == EROFS)
    return Status::IOError(path + ": " + (options.read_only ? "cannot be read" : "cannot be opened for writing") +
                           " by this user (" + std::strerror(rc) + ")" +
                           (options.read_only ? "" : "; commands that only read still work"));
  if (rc != MDB_SUCCESS) {
    if (rc == MDB_INVALID || rc == MDB_VERSION_MISMATCH)
      return Status::NotSupported(path + ": not a motiondb database (" + mdb_strerror(rc) + ")");
    return LmdbError(rc, path, "open");
  }
  MDB_envinfo info;
  mdb_env_info(env->env_, &info);
  env->map_bytes_ = info.me_mapsize;
  MDB_stat st;
  if (mdb_env_stat(env->env_, &st) == MDB_SUCCESS) env->page_size_ = st.ms_psize;
  env->UpdateMapRange();
  if (!env->lockless_) MOTIONDB_RETURN_IF_ERROR(env->ClearStaleReaders());
  if (existed && !options.read_only) MOTIONDB_RETURN_IF_ERROR(env->CheckAllPages());
  MOTIONDB_RETURN_IF_ERROR(env->OpenTables(options.create_if_missing && !options.read_only));
  *out = std::move(env);
  return Status::OK();
}

// A writer walks every page once, holding a read transaction so that the
// snapshot it walks cannot be reused under it (data_file.h, WalkSnapshot).
Status Env::CheckAllPages() {
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::unique_ptr<ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(BeginRead(&txn));
    PageWalkOptions options;
    PageWalkReport report;
    bool found = false;
    Status s = WalkSnapshot(data_path_, txn->id(), options, &report, &found);
    txn.reset();
    MOTIONDB_RETURN_IF_ERROR(s);
    if (!found) continue;  // two commits since the transaction began: take a newer one
    if (report.ok()) return Status::OK();
    return NoteDamage(Damaged(data_path_, report.problems.front() +
                                              (report.problem_count > 1 ? " (and " +
                                                                              std::to_string(report.problem_count - 1) +
                                                                              " more problems; see motiondb verify)"
                                                                        : std::string())));
  }
  return Status::IOError(path_ + ": the database kept changing while it was checked");
}

void Env::UpdateMapRange() {
  const auto [begin, end] = FindMap(data_path_, map_bytes_);
  map_begin_.store(begin, std::memory_order_release);
  map_end_.store(end, std::memory_order_release);
}

const char* Env::file_end() const {
  MDB_envinfo info;
  mdb_env_info(env_, &info);
  return reinterpret_cast<const char*>(map_begin()) + (info.me_last_pgno + 1) * page_size_;
}

Status Env::OpenTables(bool create) {
  MDB_txn* txn = nullptr;
  int rc = mdb_txn_begin(env_, nullptr, read_only_ ? MDB_RDONLY : 0, &txn);
  if (rc == MDB_MAP_RESIZED) {
    mdb_env_set_mapsize(env_, 0);
    rc = mdb_txn_begin(env_, nullptr, read_only_ ? MDB_RDONLY : 0, &txn);
  }
  if (rc != MDB_SUCCESS) return LmdbError(rc, path_, "begin");
  // Aborts the transaction if an allocation below throws.
  struct Aborter {
    MDB_txn*& txn;
    ~Aborter() {
      if (txn) mdb_txn_abort(txn);
    }
  } aborter{txn};
  std::string trip;
  for (int i = 0; i < kTableCount; ++i) {
    // kTableNames' views each end at a literal's terminating NUL.
    const char* name = kTableNames[i].data();
    const bool create_table = create || (AddedLater(i) && !read_only_);
    rc = Guarded(map_begin(), map_end() ? map_end() + kFaultSlack : 0, &trip,
                 [&] { return mdb_dbi_open(txn, name, create_table ? MDB_CREATE : 0, &dbis_[i]); });
    if (rc == MDB_NOTFOUND && AddedLater(i) && read_only_) {
      dbis_[i] = kAbsentTable;
      continue;
    }
    if (rc != MDB_SUCCESS) {
      mdb_txn_abort(txn);
      txn = nullptr;
      if (rc == MDB_NOTFOUND)
        return Status::NotSupported(path_ + ": not a motiondb database (no '" + name + "' table)");
      if (rc == MDB_INCOMPATIBLE) return Status::NotSupported(path_ + ": table '" + name + "' is not motiondb's");
      return Failure(rc, std::string("open table '") + name + "'", trip);
    }
  }
  // Committing keeps the handles open for the life of the environment.
  rc = Guarded(map_begin(), map_end() ? map_end() + kFaultSlack : 0, &trip, [&] { return mdb_txn_commit(txn); });
  if (rc != kTripped) txn = nullptr;  // a commit frees it, also when it fails
  if (rc != MDB_SUCCESS) return Failure(rc, "open tables", trip);
  tables_open_ = true;
  return Status::OK();
}

Env::~Env() {
  if (env_) mdb_env_close(env_);
}

void Env::DropMappedPages() {
  // Not while the map is being moved (Grow); skipped rather than waited for.
  std::shared_lock<std::shared_timed_mutex> lock(resize_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  const uintptr_t begin = map_begin();
  const uintptr_t end = reinterpret_cast<uintptr_t>(file_end());
  if (begin == 0 || end <= begin) return;
  // Advice only: a failure leaves the pages mapped, which is no error.
  (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);
}

Status Env::damage() const {
  std::lock_guard<std::mutex> lock(damage_mutex_);
  return damage_;
}

Status Env::NoteDamage(const Status& s) {
  std::lock_guard<std::mutex> lock(damage_mutex_);
  if (damage_.ok()) damage_ = s;
  damaged_.store(true, std::memory_order_release);
  return s;
}

Status Env::Failure(int rc, std::string_view what, const std::string& trip) {
  if (rc == kTripped) return NoteDamage(Damaged(data_path_, std::string(what) + ": " + trip));
  Status s = LmdbError(rc, path_, what);
  if (s.IsCorruption()) (void)NoteDamage(s);
  return s;
}

Status Env::ClearStaleReaders(int* cleared) {
  int dead = 0;
  const int rc = lockless_ ? MDB_SUCCESS : mdb_reader_check(env_, &dead);
  if (cleared) *cleared = dead;
  return rc == MDB_SUCCESS ? Status::OK() : LmdbError(rc, path_, "check readers");
}

Status Env::BeginRead(std::unique_ptr<ReadTxn>* out) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::shared_lock<std::shared_timed_mutex> lock(resize_mutex_);
    MDB_txn* txn = nullptr;
    int rc = mdb_txn_begin(env_, nullptr, MDB_RDONLY, &txn);
    if (rc == MDB_MAP_RESIZED) {
      lock.unlock();
      MOTIONDB_RETURN_IF_ERROR(Grow(0));
      continue;
    }
    if (rc == MDB_READERS_FULL && attempt == 0) {  // slots of dead processes free up
      MOTIONDB_RETURN_IF_ERROR(ClearStaleReaders());
      continue;
    }
    if (rc != MDB_SUCCESS) return LmdbError(rc, path_, "begin read");
    // A ReadTxn that cannot be allocated (std::bad_alloc) must not leave the
    // LMDB transaction behind: it would hold its reader slot, and its
    // snapshot's pages, for the life of the process.
    try {
      out->reset(new ReadTxn(this, txn, std::move(lock)));
    } catch (...) {
      mdb_txn_abort(txn);
      throw;
    }
    return (*out)->LoadIndexSlot();
  }
  return Status::IOError(path_ + ": the map keeps being resized by another process");
}

Status Env::Grow(uint64_t new_size) {
  std::unique_lock<std::shared_timed_mutex> lock(resize_mutex_, std::defer_lock);
  if (!lock.try_lock_for(kResizeWait))
    return Status::IOError(path_ + ": the database map is full and cannot grow while this "
                           "process holds read transactions");
  int rc = mdb_env_set_mapsize(env_, new_size);
  if (rc != MDB_SUCCESS) return LmdbError(rc, path_, "resize map");
  MDB_envinfo info;
  mdb_env_info(env_, &info);
  map_bytes_ = info.me_mapsize;
  UpdateMapRange();
  return Status::OK();
}

Status Env::Write(const std::function<Status(WriteTxn&)>& fn) {
  if (read_only_) return Status::InvalidArgument(path_ + ": database is open read-only");
  if (damaged()) {
    const Status d = damage();
    return Status::Corruption(d.message() + "; writes are refused");
  }
  // A long-lived handle clears what dead readers left before each write, so
  // their snapshots do not keep the file growing.
  MOTIONDB_RETURN_IF_ERROR(ClearStaleReaders());
  for (;;) {
    int rc;
    std::string trip;
    Status result;
    {
      std::shared_lock<std::shared_timed_mutex> lock(resize_mutex_);
      MDB_txn* txn = nullptr;
      rc = mdb_txn_begin(env_, nullptr, 0, &txn);
      if (rc == MDB_SUCCESS) {
        // Aborts the transaction however the scope ends: fn may throw
        // (std::bad_alloc), and a transaction left open would keep LMDB's
        // writer lock forever.
        struct Aborter {
          MDB_txn*& txn;
          ~Aborter() {
            if (txn) mdb_txn_abort(txn);
          }
        } aborter{txn};
        WriteTxn w(this, txn);
        result = w.LoadIndexSlot();
        if (result.ok()) result = fn(w);
        if (!result.ok()) {
          if (!w.map_full_) return result;
          rc = MDB_MAP_FULL;  // fn failed only because the map is full: grow, rerun
        } else if (damaged()) {
          return Status::Corruption(damage().message() + "; writes are refused");  // damage fn ignored
        } else {
          rc = Guarded(map_begin(), map_end() ? map_end() + kFaultSlack : 0, &trip,
                       [&] { return mdb_txn_commit(txn); });
          // A commit frees the transaction, also when it fails; one the guard
          // stopped midway is still to be aborted.
          if (rc != kTripped) txn = nullptr;
          if (rc == MDB_SUCCESS) return Status::OK();
        }
      }
    }
    if (rc == MDB_MAP_RESIZED) {
      MOTIONDB_RETURN_IF_ERROR(Grow(0));
    } else if (rc == MDB_MAP_FULL) {
      MOTIONDB_RETURN_IF_ERROR(Grow(map_bytes_ * 2));
    } else {
      return Failure(rc, "write", trip);
    }
  }
}

Status Env::CopyCompacted(const std::string& dir) {
  const int rc = mdb_env_copy2(env_, dir.c_str(), MDB_CP_COMPACT);
  return rc == MDB_SUCCESS ? Status::OK() : LmdbError(rc, dir, "copy");
}

}  // namespace motiondb::store
