// The LMDB layer: the map grows by itself, also when another process grew it.
#include "engine/store/lmdb_env.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "format/keys.h"
#include "testing/test_env.h"

namespace motiondb::store {
namespace {

using testing::TempDir;

constexpr uint64_t kTinyMap = 64 * 1024;

EnvOptions Tiny(bool create) {
  EnvOptions o;
  o.create_if_missing = create;
  o.initial_map_bytes = kTinyMap;
  return o;
}

Status WriteBlobs(Env& env, uint64_t first, int count, size_t bytes) {
  return env.Write([&](WriteTxn& txn) {
    for (int i = 0; i < count; ++i)
      MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kFrames, format::IdKey(first + i), std::string(bytes, 'x')));
    return Status::OK();
  });
}

TEST(Env, GrowsTheMapWhenATransactionFillsIt) {
  TempDir dir;
  std::unique_ptr<Env> env;
  ASSERT_TRUE(Env::Open(dir.path().string(), Tiny(true), &env).ok());
  const uint64_t before = env->map_bytes();
  // One transaction far larger than the initial map.
  Status s = WriteBlobs(*env, 0, 200, 50000);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_GT(env->map_bytes(), before * 64);
  std::unique_ptr<ReadTxn> txn;
  ASSERT_TRUE(env->BeginRead(&txn).ok());
  MDB_stat st;
  ASSERT_TRUE(txn->TableStat(Table::kFrames, &st).ok());
  EXPECT_EQ(st.ms_entries, 200u);
}

TEST(Env, AFailedWriteFunctionLeavesNothingBehind) {
  TempDir dir;
  std::unique_ptr<Env> env;
  ASSERT_TRUE(Env::Open(dir.path().string(), Tiny(true), &env).ok());
  Status s = env->Write([](WriteTxn& txn) {
    MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kNames, "a", "1"));
    return Status::InvalidArgument("changed my mind");
  });
  EXPECT_TRUE(s.IsInvalidArgument());
  std::unique_ptr<ReadTxn> txn;
  ASSERT_TRUE(env->BeginRead(&txn).ok());
  std::string_view v;
  EXPECT_TRUE(txn->Get(Table::kNames, "a", &v).IsNotFound());
}

TEST(Env, AdoptsAMapGrownByAnotherProcess) {
  TempDir dir;
  std::unique_ptr<Env> env;
  ASSERT_TRUE(Env::Open(dir.path().string(), Tiny(true), &env).ok());
  ASSERT_TRUE(WriteBlobs(*env, 0, 1, 100).ok());
  pid_t child = fork();
  if (child == 0) {
    std::unique_ptr<Env> other;
    bool ok = Env::Open(dir.path().string(), Tiny(false), &other).ok() &&
              WriteBlobs(*other, 1000, 100, 40000).ok();
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  // This process's map is now smaller than the file: both reads and writes recover.
  std::unique_ptr<ReadTxn> txn;
  ASSERT_TRUE(env->BeginRead(&txn).ok());
  MDB_stat st;
  ASSERT_TRUE(txn->TableStat(Table::kFrames, &st).ok());
  EXPECT_EQ(st.ms_entries, 101u);
  txn.reset();
  Status s = WriteBlobs(*env, 2000, 10, 1000);
  EXPECT_TRUE(s.ok()) << s.ToString();
}

}  // namespace
}  // namespace motiondb::store

namespace motiondb::store {
namespace {

// Deletes table `name` with LMDB itself, as a database made before that
// table existed would lack it.
void DropTable(const std::filesystem::path& dir, const char* name) {
  MDB_env* raw = nullptr;
  ASSERT_EQ(mdb_env_create(&raw), 0);
  mdb_env_set_maxdbs(raw, kTableCount);
  ASSERT_EQ(mdb_env_open(raw, dir.c_str(), 0, 0644), 0);
  MDB_txn* txn = nullptr;
  ASSERT_EQ(mdb_txn_begin(raw, nullptr, 0, &txn), 0);
  MDB_dbi dbi;
  ASSERT_EQ(mdb_dbi_open(txn, name, 0, &dbi), 0);
  ASSERT_EQ(mdb_drop(txn, dbi, 1), 0);
  ASSERT_EQ(mdb_txn_commit(txn), 0);
  mdb_env_close(raw);
}

// A table a later motiondb added (FORMAT.md, "Tables"): a database without
// it opens read-only with the table empty, and a writable open adds it.
TEST(Env, ATableAddedLaterReadsEmptyUntilAWritableOpenAddsIt) {
  TempDir dir;
  {
    std::unique_ptr<Env> env;
    ASSERT_TRUE(Env::Open(dir.path().string(), Tiny(true), &env).ok());
    ASSERT_TRUE(env->Write([](WriteTxn& txn) { return txn.Put(Table::kSignatures, format::IdKey(1), "x"); }).ok());
  }
  DropTable(dir.path(), "signatures");
  EnvOptions read_only = Tiny(false);
  read_only.read_only = true;
  {
    std::unique_ptr<Env> env;
    const Status s = Env::Open(dir.path().string(), read_only, &env);
    ASSERT_TRUE(s.ok()) << s.ToString();
    std::unique_ptr<ReadTxn> txn;
    ASSERT_TRUE(env->BeginRead(&txn).ok());
    std::string_view v;
    EXPECT_TRUE(txn->Get(Table::kSignatures, format::IdKey(1), &v).IsNotFound());
    int rows = 0;
    EXPECT_TRUE(txn->Scan(Table::kSignatures, "", [&](std::string_view, std::string_view) { return ++rows, true; }).ok());
    EXPECT_EQ(rows, 0);
    MDB_stat st;
    ASSERT_TRUE(txn->TableStat(Table::kSignatures, &st).ok());
    EXPECT_EQ(st.ms_entries, 0u);
  }
  {
    std::unique_ptr<Env> env;
    ASSERT_TRUE(Env::Open(dir.path().string(), Tiny(false), &env).ok());
    ASSERT_TRUE(env->Write([](WriteTxn& txn) { return txn.Put(Table::kSignatures, format::IdKey(2), "y"); }).ok());
  }
  std::unique_ptr<Env> env;
  ASSERT_TRUE(Env::Open(dir.path().string(), read_only, &env).ok());
  std::unique_ptr<ReadTxn> txn;
  ASSERT_TRUE(env->BeginRead(&txn).ok());
  std::string_view v;
  EXPECT_TRUE(txn->Get(Table::kSignatures, format::IdKey(2), &v).ok());
}

}  // namespace
}  // namespace motiondb::store
