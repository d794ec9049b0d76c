#include "engine/store/lmdb_env.h"

#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <mutex>

namespace motiondb::store {

namespace {

constexpr std::string_view kTableNames[kTableCount] = {
    "meta",    "skeletons", "skeleton_hashes", "sequences",     "names",   "hashes",
    "frames",  "segments",  "patterns",        "pattern_lists", "postings",
};

// How long a writer that needs a bigger map waits for this process's readers to
// finish. Long enough for any query; short enough to report a stuck reader.
constexpr auto kResizeWait = std::chrono::seconds(30);

MDB_val Val(std::string_view s) { return MDB_val{s.size(), const_cast<char*>(s.data())}; }
std::string_view View(const MDB_val& v) { return {static_cast<const char*>(v.mv_data), v.mv_size}; }

}  // namespace

std::string_view TableName(Table t) { return kTableNames[static_cast<int>(t)]; }

Status LmdbStatus(int rc, std::string_view what) {
  if (rc == MDB_SUCCESS) return Status::OK();
  std::string msg = std::string(what) + ": " + mdb_strerror(rc);
  switch (rc) {
    case MDB_NOTFOUND: return Status::NotFound(msg);
    case MDB_CORRUPTED:
    case MDB_PAGE_NOTFOUND:
    case MDB_INVALID: return Status::Corruption(msg);
    case MDB_VERSION_MISMATCH: return Status::NotSupported(msg);
    default: return Status::IOError(msg);
  }
}

// ---- Txn ----

Status Txn::Get(Table t, std::string_view key, std::string_view* value) const {
  MDB_val k = Val(key), v;
  int rc = mdb_get(txn_, env_->dbi(t), &k, &v);
  if (rc == MDB_NOTFOUND) return Status::NotFound(std::string(TableName(t)) + ": no such key");
  if (rc != MDB_SUCCESS) return LmdbStatus(rc, TableName(t));
  *value = View(v);
  return Status::OK();
}

Status Txn::Scan(Table t, std::string_view prefix,
                 const std::function<bool(std::string_view, std::string_view)>& fn) const {
  MDB_cursor* cursor = nullptr;
  int rc = mdb_cursor_open(txn_, env_->dbi(t), &cursor);
  if (rc != MDB_SUCCESS) return LmdbStatus(rc, TableName(t));
  MDB_val k = Val(prefix), v;
  rc = mdb_cursor_get(cursor, &k, &v, prefix.empty() ? MDB_FIRST : MDB_SET_RANGE);
  while (rc == MDB_SUCCESS) {
    std::string_view key = View(k);
    if (key.substr(0, prefix.size()) != prefix) break;
    if (!fn(key, View(v))) break;
    rc = mdb_cursor_get(cursor, &k, &v, MDB_NEXT);
  }
  mdb_cursor_close(cursor);
  if (rc != MDB_SUCCESS && rc != MDB_NOTFOUND) return LmdbStatus(rc, TableName(t));
  return Status::OK();
}

Status Txn::Floor(Table t, std::string_view prefix, std::string_view key, std::string_view* found_key,
                  std::string_view* value) const {
  MDB_cursor* cursor = nullptr;
  int rc = mdb_cursor_open(txn_, env_->dbi(t), &cursor);
  if (rc != MDB_SUCCESS) return LmdbStatus(rc, TableName(t));
  MDB_val k = Val(key), v;
  // The first key >= `key`; unless it is `key` itself, the floor is the one before.
  rc = mdb_cursor_get(cursor, &k, &v, MDB_SET_RANGE);
  if (rc == MDB_NOTFOUND) rc = mdb_cursor_get(cursor, &k, &v, MDB_LAST);
  else if (rc == MDB_SUCCESS && View(k) != key) rc = mdb_cursor_get(cursor, &k, &v, MDB_PREV);
  mdb_cursor_close(cursor);
  if (rc == MDB_NOTFOUND) return Status::NotFound(std::string(TableName(t)) + ": no key at or below");
  MOTIONDB_RETURN_IF_ERROR(LmdbStatus(rc, TableName(t)));
  // MDB_LAST and MDB_PREV may land on a key that is <= `key` but outside the prefix.
  if (View(k) > key || View(k).substr(0, prefix.size()) != prefix)
    return Status::NotFound(std::string(TableName(t)) + ": no key at or below");
  *found_key = View(k), *value = View(v);
  return Status::OK();
}

Status Txn::TableStat(Table t, MDB_stat* out) const {
  return LmdbStatus(mdb_stat(txn_, env_->dbi(t), out), TableName(t));
}

ReadTxn::~ReadTxn() { mdb_txn_abort(txn_); }

// ---- WriteTxn ----

Status WriteTxn::Put(Table t, std::string_view key, std::string_view value) {
  MDB_val k = Val(key), v = Val(value);
  int rc = mdb_put(txn_, env_->dbi(t), &k, &v, 0);
  if (rc == MDB_MAP_FULL) map_full_ = true;
  return LmdbStatus(rc, TableName(t));
}

Status WriteTxn::Delete(Table t, std::string_view key) {
  MDB_val k = Val(key);
  int rc = mdb_del(txn_, env_->dbi(t), &k, nullptr);
  if (rc == MDB_NOTFOUND) return Status::NotFound(std::string(TableName(t)) + ": no such key");
  return LmdbStatus(rc, TableName(t));
}

Status WriteTxn::DeletePrefix(Table t, std::string_view prefix) {
  MDB_cursor* cursor = nullptr;
  int rc = mdb_cursor_open(txn_, env_->dbi(t), &cursor);
  if (rc != MDB_SUCCESS) return LmdbStatus(rc, TableName(t));
  MDB_val k = Val(prefix), v;
  rc = mdb_cursor_get(cursor, &k, &v, prefix.empty() ? MDB_FIRST : MDB_SET_RANGE);
  while (rc == MDB_SUCCESS && View(k).substr(0, prefix.size()) == prefix) {
    rc = mdb_cursor_del(cursor, 0);
    if (rc != MDB_SUCCESS) break;
    rc = mdb_cursor_get(cursor, &k, &v, MDB_GET_CURRENT);
    if (rc == MDB_NOTFOUND || rc == EINVAL) rc = mdb_cursor_get(cursor, &k, &v, MDB_NEXT);
  }
  mdb_cursor_close(cursor);
  if (rc != MDB_SUCCESS && rc != MDB_NOTFOUND) return LmdbStatus(rc, TableName(t));
  return Status::OK();
}

Status WriteTxn::Clear(Table t) {
  return LmdbStatus(mdb_drop(txn_, env_->dbi(t), 0), TableName(t));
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
  env->read_only_ = options.read_only;
  int rc = mdb_env_create(&env->env_);
  if (rc != MDB_SUCCESS) return LmdbStatus(rc, path);
  mdb_env_set_maxdbs(env->env_, kTableCount);
  mdb_env_set_maxreaders(env->env_, 512);
  // A database smaller than the initial map keeps its own size (the map never
  // shrinks below the file); mdb_env_info tells the size in force after open.
  mdb_env_set_mapsize(env->env_, options.initial_map_bytes);
  unsigned flags = MDB_NOTLS | (options.read_only ? MDB_RDONLY : 0);
  rc = mdb_env_open(env->env_, path.c_str(), flags, 0644);
  if (rc != MDB_SUCCESS) {
    if (rc == MDB_INVALID || rc == MDB_VERSION_MISMATCH)
      return Status::NotSupported(path + ": not a motiondb database (" + mdb_strerror(rc) + ")");
    return LmdbStatus(rc, path);
  }
  MDB_envinfo info;
  mdb_env_info(env->env_, &info);
  env->map_bytes_ = info.me_mapsize;
  MOTIONDB_RETURN_IF_ERROR(env->OpenTables(options.create_if_missing && !options.read_only));
  *out = std::move(env);
  return Status::OK();
}

Status Env::OpenTables(bool create) {
  MDB_txn* txn = nullptr;
  int rc = mdb_txn_begin(env_, nullptr, read_only_ ? MDB_RDONLY : 0, &txn);
  if (rc == MDB_MAP_RESIZED) {
    mdb_env_set_mapsize(env_, 0);
    rc = mdb_txn_begin(env_, nullptr, read_only_ ? MDB_RDONLY : 0, &txn);
  }
  if (rc != MDB_SUCCESS) return LmdbStatus(rc, path_);
  for (int i = 0; i < kTableCount; ++i) {
    std::string name(kTableNames[i]);
    rc = mdb_dbi_open(txn, name.c_str(), create ? MDB_CREATE : 0, &dbis_[i]);
    if (rc != MDB_SUCCESS) {
      mdb_txn_abort(txn);
      if (rc == MDB_NOTFOUND)
        return Status::NotSupported(path_ + ": not a motiondb database (no '" + name + "' table)");
      return LmdbStatus(rc, path_);
    }
  }
  // Committing keeps the handles open for the life of the environment.
  return LmdbStatus(mdb_txn_commit(txn), path_);
}

Env::~Env() {
  if (env_) mdb_env_close(env_);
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
    if (rc != MDB_SUCCESS) return LmdbStatus(rc, path_ + ": begin read");
    out->reset(new ReadTxn(this, txn, std::move(lock)));
    return Status::OK();
  }
  return Status::IOError(path_ + ": the map keeps being resized by another process");
}

Status Env::Grow(uint64_t new_size) {
  std::unique_lock<std::shared_timed_mutex> lock(resize_mutex_, std::defer_lock);
  if (!lock.try_lock_for(kResizeWait))
    return Status::IOError(path_ + ": the database map is full and cannot grow while this "
                           "process holds read transactions");
  int rc = mdb_env_set_mapsize(env_, new_size);
  if (rc != MDB_SUCCESS) return LmdbStatus(rc, path_ + ": resize map");
  MDB_envinfo info;
  mdb_env_info(env_, &info);
  map_bytes_ = info.me_mapsize;
  return Status::OK();
}

Status Env::Write(const std::function<Status(WriteTxn&)>& fn) {
  if (read_only_) return Status::InvalidArgument(path_ + ": database is open read-only");
  for (;;) {
    int rc;
    Status result;
    {
      std::shared_lock<std::shared_timed_mutex> lock(resize_mutex_);
      MDB_txn* txn = nullptr;
      rc = mdb_txn_begin(env_, nullptr, 0, &txn);
      if (rc == MDB_SUCCESS) {
        WriteTxn w(this, txn);
        result = fn(w);
        if (!result.ok()) {
          mdb_txn_abort(txn);
          if (!w.map_full_) return result;
          rc = MDB_MAP_FULL;  // fn failed only because the map is full: grow, rerun
        } else {
          rc = mdb_txn_commit(txn);
          if (rc == MDB_SUCCESS) return Status::OK();
        }
      }
    }
    if (rc == MDB_MAP_RESIZED) {
      MOTIONDB_RETURN_IF_ERROR(Grow(0));
    } else if (rc == MDB_MAP_FULL) {
      MOTIONDB_RETURN_IF_ERROR(Grow(map_bytes_ * 2));
    } else {
      return LmdbStatus(rc, path_ + ": write");
    }
  }
}

}  // namespace motiondb::store
