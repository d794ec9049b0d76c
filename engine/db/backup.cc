// Database::Backup (`motiondb backup DB OUT`): a consistent, compacted copy
// made by LMDB from one read snapshot (mdb_env_copy2 with MDB_CP_COMPACT:
// free pages are left out and the trees are written anew), while writers go
// on. LMDB's copy walks every page without our guard, so the snapshot's pages
// are walked first and a damaged database is refused (recover salvages it).
#include <filesystem>

#include "engine/db/database_impl.h"
#include "engine/store/data_file.h"
#include "motiondb/database.h"

namespace motiondb {

namespace {

Status CheckPages(const Database::Impl& impl) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::unique_ptr<store::ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(impl.env->BeginRead(&txn));
    store::PageWalkOptions options;
    store::PageWalkReport walk;
    bool found = false;
    MOTIONDB_RETURN_IF_ERROR(store::WalkSnapshot(impl.data_file, txn->id(), options, &walk, &found));
    if (!found) continue;  // two commits since the snapshot began: take a newer one
    if (walk.ok()) return Status::OK();
    return store::Damaged(impl.data_file, walk.problems.front() + "; a damaged database is not backed up "
                                                                  "(`motiondb recover` salvages it)");
  }
  return Status::IOError(impl.path.string() + ": the database kept changing while it was checked");
}

}  // namespace

Status Database::Backup(const std::filesystem::path& to) const {
  return impl_->Call([&] {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(to / "data.mdb", ec)) return Status::AlreadyExists(to.string() + ": holds a database already");
    if (fs::exists(to, ec) && !fs::is_directory(to, ec)) return Status::AlreadyExists(to.string() + ": exists");
    MOTIONDB_RETURN_IF_ERROR(CheckPages(*impl_));
    const bool made = fs::create_directories(to, ec);
    if (ec) return Status::IOError(to.string() + ": cannot create directory: " + ec.message());
    Status s = impl_->env->CopyCompacted(to.string());
    if (!s.ok()) {
      fs::remove(to / "data.mdb", ec);
      if (made) fs::remove(to, ec);
    }
    return s;
  });
}

}  // namespace motiondb
