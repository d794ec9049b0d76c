// Stale reader slots: a process that dies holding a read transaction leaves
// its slot in lock.mdb, and LMDB may not reuse any page that snapshot saw, so
// the file grows with every write. The slot is cleared at open and before
// every write of a long-lived handle (mdb_reader_check).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "engine/store/lmdb_env.h"
#include "motiondb/database.h"
#include "store/test_motion.h"
#include "testing/test_env.h"

namespace motiondb {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

// Forks a process that opens the database, takes a snapshot and dies
// (SIGKILL) holding it. Returns once it is dead.
void DieHoldingASnapshot(const fs::path& path) {
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::unique_ptr<Database> db;
    std::unique_ptr<Snapshot> snap;
    const bool ok = Database::Open(path, testing::ReadOnly(), &db).ok() && db->BeginSnapshot(&snap).ok();
    const char byte = ok ? 1 : 0;
    (void)!write(ready[1], &byte, 1);
    pause();  // killed here, the snapshot open
    _exit(0);
  }
  char byte = 0;
  ASSERT_EQ(read(ready[0], &byte, 1), 1);
  close(ready[0]);
  close(ready[1]);
  ASSERT_EQ(byte, 1) << "the child could not take its snapshot";
  kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
}

// Reader slots in use in `env` (mdb_reader_list prints a header, then one line per slot).
int ReaderSlots(MDB_env* env) {
  int lines = 0;
  mdb_reader_list(env, [](const char*, void* ctx) { return ++*static_cast<int*>(ctx), 0; }, &lines);
  return lines - 1;
}

// A process that keeps the database open (so the lock file is not reset by
// the next opener, as LMDB does when it opens first); killed by the caller.
pid_t HoldOpen(const fs::path& path) {
  int ready[2];
  if (pipe(ready) != 0) return -1;
  const pid_t child = fork();
  if (child == 0) {
    std::unique_ptr<Database> db;
    const char byte = Database::Open(path, testing::ReadOnly(), &db).ok() ? 1 : 0;
    (void)!write(ready[1], &byte, 1);
    pause();
    _exit(0);
  }
  char byte = 0;
  const bool ok = read(ready[0], &byte, 1) == 1 && byte == 1;
  close(ready[0]);
  close(ready[1]);
  return ok ? child : -1;
}

void Reap(pid_t child) {
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
}

// Four rounds of ingesting and removing the same large capture.
void Churn(Database& db) {
  const Motion big = testing::MakeTestMotion(4000, 9);
  for (int round = 0; round < 4; ++round) {
    IngestResult r;
    ASSERT_TRUE(db.Ingest(big, testing::Named("big.bvh"), &r).ok());
    ASSERT_TRUE(db.Remove("big.bvh").ok());
  }
}

TEST(Readers, ALongLivedHandleClearsTheSlotOfAProcessThatDied) {
  TempDir dir;
  const fs::path path = dir.path() / "db";
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(path, testing::Creating(), &db).ok());
  IngestResult r;
  ASSERT_TRUE(db->Ingest(testing::MakeTestMotion(4000, 1), testing::Named("a.bvh"), &r).ok());
  Churn(*db);
  const uintmax_t settled = fs::file_size(path / "data.mdb");
  // This handle was open before the reader died: only its writes can clear
  // the slot. Without that, every round would add the big capture's pages.
  DieHoldingASnapshot(path);
  Churn(*db);
  Churn(*db);
  EXPECT_LE(fs::file_size(path / "data.mdb"), settled + settled / 4)
      << "the dead reader's snapshot kept pages from reuse";
}

TEST(Readers, OpenClearsTheSlotOfAProcessThatDied) {
  TempDir dir;
  const fs::path path = dir.path() / "db";
  {
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open(path, testing::Creating(), &db).ok());
  }
  const pid_t holder = HoldOpen(path);
  ASSERT_GT(holder, 0);
  DieHoldingASnapshot(path);
  {
    // LMDB's own open leaves the dead process's slot where it is.
    MDB_env* raw = nullptr;
    ASSERT_EQ(mdb_env_create(&raw), 0);
    mdb_env_set_maxdbs(raw, store::kTableCount);
    ASSERT_EQ(mdb_env_open(raw, path.c_str(), MDB_RDONLY, 0644), 0);
    EXPECT_EQ(ReaderSlots(raw), 1);
    mdb_env_close(raw);
  }
  std::unique_ptr<store::Env> env;
  store::EnvOptions read_only;
  read_only.read_only = true;
  ASSERT_TRUE(store::Env::Open(path.string(), read_only, &env).ok());
  EXPECT_EQ(ReaderSlots(env->raw()), 0) << "opening cleared it";
  env.reset();
  Reap(holder);
}

}  // namespace
}  // namespace motiondb
