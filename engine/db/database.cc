// Database and Snapshot: opening, snapshots and the read-side wrappers.
#include "motiondb/database.h"

#include <chrono>
#include <filesystem>

#include "engine/store/catalog.h"
#include "engine/db/database_impl.h"
#include "engine/db/frame_range.h"
#include "engine/store/frame_store.h"
#include "format/frame_codec.h"
#include "format/keys.h"
#include "motiondb/version.h"

namespace motiondb {

namespace {

int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Writes the metadata record of a new database (in the same transaction that
// finds it missing, so two processes creating one database agree).
Status InitializeIfEmpty(store::Env& env, bool* created) {
  return env.Write([&](store::WriteTxn& txn) {
    std::string_view existing;
    Status s = txn.Get(store::Table::kMeta, format::kMetaKey, &existing);
    *created = s.IsNotFound();
    if (!*created) return s;
    store::Meta meta;
    meta.library_version = MOTIONDB_VERSION_STRING;
    meta.created_unix_ms = NowUnixMs();
    meta.chunk_frames = format::kDefaultChunkFrames;
    return txn.Put(store::Table::kMeta, format::kMetaKey, store::EncodeMeta(meta));
  });
}

}  // namespace

std::string_view SequenceInfo::tag(std::string_view key) const {
  for (const auto& [k, v] : tags)
    if (k == key) return v;
  return {};
}

Database::Database(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Database::~Database() = default;

const std::filesystem::path& Database::path() const { return impl_->path; }

Status Database::Open(const std::filesystem::path& path, const OpenOptions& options,
                      std::unique_ptr<Database>* out) {
  return ApiCallAt(path, [&]() -> Status {
    auto impl = std::make_unique<Impl>();
    impl->path = path;
    impl->data_file = (path / "data.mdb").string();
    std::error_code ec;
    const bool existed = std::filesystem::exists(path / "data.mdb", ec);
    if (existed && options.error_if_exists) return Status::AlreadyExists(path.string() + ": database exists");
    if (!existed && !options.create_if_missing) {
      if (std::filesystem::is_directory(path, ec))
        return Status::NotSupported(path.string() + ": not a motiondb database (no data.mdb)");
      return Status::NotFound(path.string() + ": no such database");
    }
    store::EnvOptions env_options;
    env_options.create_if_missing = options.create_if_missing;
    env_options.read_only = options.read_only;
    MOTIONDB_RETURN_IF_ERROR(store::Env::Open(path.string(), env_options, &impl->env));
    if (!options.read_only && options.create_if_missing) {
      bool created = false;
      MOTIONDB_RETURN_IF_ERROR(InitializeIfEmpty(*impl->env, &created).WithContext(path.string()));
    }
    std::unique_ptr<store::ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(impl->env->BeginRead(&txn));
    MOTIONDB_RETURN_IF_ERROR(store::LoadMeta(*txn, &impl->meta).WithContext(path.string()));
    txn.reset();
    if (impl->meta.format_version > store::kFormatVersion)
      return Status::NotSupported(path.string() + ": database format version " +
                                  std::to_string(impl->meta.format_version) +
                                  " is newer than this motiondb supports (" +
                                  std::to_string(store::kFormatVersion) + ")");
    if (impl->meta.format_version < 1)
      return Status::NotSupported(path.string() + ": unknown database format version " +
                                  std::to_string(impl->meta.format_version));
    impl->query_caches.hot.WarmFrom(impl->env.get());
    out->reset(new Database(std::move(impl)));
    return Status::OK();
  });
}

Status Database::BeginSnapshot(std::unique_ptr<Snapshot>* out) const {
  return impl_->Call([&] {
    std::unique_ptr<store::ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(impl_->env->BeginRead(&txn));
    auto impl = std::make_unique<Snapshot::Impl>();
    impl->db = this;
    impl->txn = std::move(txn);
    out->reset(new Snapshot(std::move(impl)));
    return Status::OK();
  });
}

Status Database::List(std::vector<SequenceInfo>* out) const {
  std::unique_ptr<Snapshot> snap;
  MOTIONDB_RETURN_IF_ERROR(BeginSnapshot(&snap));
  return snap->List(out);
}

Status Database::Find(std::string_view id_or_name, SequenceInfo* out) const {
  std::unique_ptr<Snapshot> snap;
  MOTIONDB_RETURN_IF_ERROR(BeginSnapshot(&snap));
  return snap->Find(id_or_name, out);
}

Status Database::ReadMotion(uint64_t id, uint32_t begin, uint32_t end, Motion* out) const {
  std::unique_ptr<Snapshot> snap;
  MOTIONDB_RETURN_IF_ERROR(BeginSnapshot(&snap));
  return snap->ReadMotion(id, begin, end, out);
}

// ---- Snapshot ----

Snapshot::Snapshot(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Snapshot::~Snapshot() = default;

const Database& Snapshot::database() const { return *impl_->db; }

Status Snapshot::List(std::vector<SequenceInfo>* out) const {
  return internal::Access::Of(*impl_->db).Call([&] {
    std::vector<store::SequenceRow> rows;
    MOTIONDB_RETURN_IF_ERROR(store::ListSequences(*impl_->txn, &rows));
    out->clear();
    for (auto& r : rows) out->push_back(std::move(r.info));
    return Status::OK();
  });
}

Status Snapshot::Find(std::string_view id_or_name, SequenceInfo* out) const {
  return internal::Access::Of(*impl_->db).Call([&] {
    store::SequenceRow row;
    MOTIONDB_RETURN_IF_ERROR(store::FindSequence(*impl_->txn, id_or_name, &row));
    *out = std::move(row.info);
    return Status::OK();
  });
}

Status Snapshot::ReadMotion(uint64_t id, uint32_t begin, uint32_t end, Motion* out) const {
  return internal::Access::Of(*impl_->db).Call([&] {
    store::SequenceRow row;
    MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(*impl_->txn, id, &row));
    MOTIONDB_RETURN_IF_ERROR(ResolveFrameRange(id, row.info.frame_count, begin, &end));
    return store::LoadMotion(*impl_->txn, row, begin, end, out);
  });
}

}  // namespace motiondb
