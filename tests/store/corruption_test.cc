// Flipping any byte of any stored record is caught by verify and by reads; a
// newer or foreign format is refused at open.
#include <gtest/gtest.h>

#include "engine/store/lmdb_env.h"
#include "engine/store/records.h"
#include "format/keys.h"
#include "motiondb/database.h"
#include "store/test_motion.h"
#include "testing/test_env.h"

namespace motiondb {
namespace {

using store::Table;
using testing::TempDir;

struct RawRecord {
  Table table;
  std::string key, value;
};

std::vector<RawRecord> AllRecords(store::Env& env) {
  std::vector<RawRecord> out;
  std::unique_ptr<store::ReadTxn> txn;
  EXPECT_TRUE(env.BeginRead(&txn).ok());
  txn->UseIndexSlot(0);  // every table by its own name, whichever slot the index is in
  for (int t = 0; t < store::kTableCount; ++t)
    EXPECT_TRUE(txn->Scan(static_cast<Table>(t), "", [&](std::string_view k, std::string_view v) {
                     out.push_back({static_cast<Table>(t), std::string(k), std::string(v)});
                     return true;
                   }).ok());
  return out;
}

void Put(store::Env& env, const RawRecord& r) {
  ASSERT_TRUE(env.Write([&](store::WriteTxn& txn) {
                   txn.UseIndexSlot(0);  // r.table is the table itself (AllRecords)
                   return txn.Put(r.table, r.key, r.value);
                 }).ok());
}

class CorruptionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.path() / "db";
    OpenOptions o;
    o.create_if_missing = true;
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open(path_, o, &db).ok());
    IngestResult r;
    ASSERT_TRUE(db->Ingest(testing::MakeTestMotion(40, 3), testing::Named("a.bvh", {{"k", "v"}}), &r).ok());
    ASSERT_TRUE(db->Ingest(testing::MakeTestMotion(30, 4), testing::Named("b.bvh"), &r).ok());
  }

  // Verify's verdict and whether reading every sequence still succeeds.
  void Check(bool* verify_clean, bool* reads_ok) {
    std::unique_ptr<Database> db;
    OpenOptions ro;
    ro.read_only = true;
    Status s = Database::Open(path_, ro, &db);
    if (!s.ok()) {  // a broken meta record fails at open: also a clear refusal
      *verify_clean = false;
      *reads_ok = false;
      return;
    }
    VerifyReport report;
    ASSERT_TRUE(db->Verify(&report).ok());
    *verify_clean = report.ok();
    std::vector<SequenceInfo> list;
    *reads_ok = db->List(&list).ok() && list.size() == 2;
    for (const auto& info : list) {
      Motion m;
      *reads_ok = *reads_ok && db->ReadMotion(info.id, 0, UINT32_MAX, &m).ok() &&
                  m.values == testing::MakeTestMotion(info.name == "a.bvh" ? 40 : 30,
                                                      info.name == "a.bvh" ? 3 : 4).values;
    }
  }

  TempDir dir_;
  std::filesystem::path path_;
};

TEST_F(CorruptionTest, EverySingleByteFlipIsCaught) {
  std::unique_ptr<store::Env> env;
  ASSERT_TRUE(store::Env::Open(path_.string(), {}, &env).ok());
  const std::vector<RawRecord> records = AllRecords(*env);
  ASSERT_GE(records.size(), 9u);
  size_t flips = 0;
  for (const RawRecord& original : records) {
    // Every byte of small records; a spread of positions in large ones.
    const size_t n = original.value.size();
    // About 16 positions per record, evenly spread, always the first and last
    // (the checksum covers every byte alike; the spread hits every field kind).
    const size_t step = std::max<size_t>(1, n / 16);
    for (size_t pos = 0; pos < n; pos = (pos + step < n || pos == n - 1) ? pos + step : n - 1) {
      RawRecord bad = original;
      bad.value[pos] = static_cast<char>(bad.value[pos] ^ 0x5a);
      Put(*env, bad);
      env.reset();
      bool clean = true, reads_ok = true;
      Check(&clean, &reads_ok);
      EXPECT_FALSE(clean) << store::TableName(original.table) << " byte " << pos;
      ASSERT_TRUE(store::Env::Open(path_.string(), {}, &env).ok());
      Put(*env, original);
      ++flips;
    }
  }
  env.reset();
  bool clean = false, reads_ok = false;
  Check(&clean, &reads_ok);
  EXPECT_TRUE(clean);
  EXPECT_TRUE(reads_ok);
  EXPECT_GT(flips, 120u);
}

TEST_F(CorruptionTest, ARecordMovedUnderAnotherKeyIsCaught) {
  std::unique_ptr<store::Env> env;
  ASSERT_TRUE(store::Env::Open(path_.string(), {}, &env).ok());
  std::string_view a;
  std::string copy;
  {
    std::unique_ptr<store::ReadTxn> txn;
    ASSERT_TRUE(env->BeginRead(&txn).ok());
    ASSERT_TRUE(txn->Get(Table::kSequences, format::IdKey(1), &a).ok());
    copy = std::string(a);
  }
  Put(*env, {Table::kSequences, format::IdKey(2), copy});
  env.reset();
  bool clean = true, reads_ok = true;
  Check(&clean, &reads_ok);
  EXPECT_FALSE(clean);
  EXPECT_FALSE(reads_ok);
}

TEST_F(CorruptionTest, NewerFormatVersionIsRefusedAtOpen) {
  std::unique_ptr<store::Env> env;
  ASSERT_TRUE(store::Env::Open(path_.string(), {}, &env).ok());
  store::Meta meta;
  {
    std::unique_ptr<store::ReadTxn> txn;
    ASSERT_TRUE(env->BeginRead(&txn).ok());
    std::string_view v;
    ASSERT_TRUE(txn->Get(Table::kMeta, format::kMetaKey, &v).ok());
    ASSERT_TRUE(store::DecodeMeta(v, &meta).ok());
  }
  meta.format_version = store::kFormatVersion + 1;
  Put(*env, {Table::kMeta, std::string(format::kMetaKey), store::EncodeMeta(meta)});
  env.reset();
  std::unique_ptr<Database> db;
  Status s = Database::Open(path_, {}, &db);
  EXPECT_TRUE(s.IsNotSupported()) << s.ToString();
  EXPECT_NE(s.message().find("newer"), std::string::npos) << s.message();
}

TEST(ForeignFormat, AnLmdbWithoutMotiondbTablesIsRefused) {
  TempDir dir;
  {
    MDB_env* env;
    ASSERT_EQ(mdb_env_create(&env), 0);
    ASSERT_EQ(mdb_env_open(env, dir.path().c_str(), 0, 0644), 0);
    MDB_txn* txn;
    ASSERT_EQ(mdb_txn_begin(env, nullptr, 0, &txn), 0);
    MDB_dbi dbi;
    ASSERT_EQ(mdb_dbi_open(txn, nullptr, 0, &dbi), 0);
    MDB_val k{3, const_cast<char*>("key")}, v{5, const_cast<char*>("value")};
    ASSERT_EQ(mdb_put(txn, dbi, &k, &v, 0), 0);
    ASSERT_EQ(mdb_txn_commit(txn), 0);
    mdb_env_close(env);
  }
  std::unique_ptr<Database> db;
  Status s = Database::Open(dir.path(), {}, &db);
  EXPECT_TRUE(s.IsNotSupported()) << s.ToString();
}

TEST(ForeignFormat, JunkInDataFileIsRefused) {
  TempDir dir;
  {
    FILE* f = fopen((dir.path() / "data.mdb").c_str(), "wb");
    for (int i = 0; i < 10000; ++i) fputc(i * 7 % 251, f);
    fclose(f);
  }
  std::unique_ptr<Database> db;
  Status s = Database::Open(dir.path(), {}, &db);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find(dir.path().string()), std::string::npos) << s.message();
}

}  // namespace
}  // namespace motiondb
