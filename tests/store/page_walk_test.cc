// motiondb's own reading of LMDB's file (store/lmdb_format.h, page_walk.h,
// data_file.h): a healthy database walks clean with every page accounted for,
// every record reached; every overwritten page in use, every truncation and
// every damaged meta page is found.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "engine/store/data_file.h"
#include "engine/store/lmdb_env.h"
#include "engine/store/page_walk.h"
#include "format/keys.h"
#include "format/record.h"
#include "motiondb/database.h"
#include "store/test_motion.h"
#include "testing/test_env.h"

namespace motiondb::store {
namespace {

using testing::ReadFile;
using testing::TempDir;

// A database whose file has free pages and tables of several depths:
// captures ingested, some removed, more ingested (long ones spill to
// overflow pages).
std::string Name(uint32_t i) {
  std::string name = "m";
  return name += std::to_string(i);
}

void MakeDatabase(const std::filesystem::path& path) {
  OpenOptions create;
  create.create_if_missing = true;
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(path, create, &db).ok());
  IngestResult r;
  for (uint32_t i = 1; i <= 24; ++i)
    ASSERT_TRUE(db->Ingest(testing::MakeTestMotion(40 + 90 * (i % 5), i), testing::Named(Name(i)), &r).ok());
  for (uint32_t i = 2; i <= 24; i += 3) ASSERT_TRUE(db->Remove(Name(i)).ok());
  for (uint32_t i = 25; i <= 30; ++i)
    ASSERT_TRUE(db->Ingest(testing::MakeTestMotion(1500, i), testing::Named(Name(i)), &r).ok());
}

std::span<const uint8_t> Bytes(const std::string& s) { return {reinterpret_cast<const uint8_t*>(s.data()), s.size()}; }

lmdb::MetaPage Newest(const std::string& file) {
  const lmdb::MetaPage a = lmdb::ReadMetaPage(Bytes(file)), b = lmdb::ReadMetaPage(Bytes(file).subspan(4096));
  return a.txnid > b.txnid ? a : b;
}

// Records of `file` whose envelope (type, version, checksum) fails.
size_t BadRecords(const std::string& file, const lmdb::MetaPage& meta) {
  size_t bad = 0;
  PageWalkOptions options;
  options.on_record = [&](std::string_view table, std::string_view k, std::string_view v) {
    std::string_view payload;
    const bool frames = table == "frames";
    if (table != "frames" && table != "segments" && table != "meta" && table != "postings") return;
    const format::RecordType type = frames              ? format::RecordType::kFrameChunk
                                    : table == "segments" ? format::RecordType::kSegments
                                    : table == "postings" ? format::RecordType::kPosting
                                    : k == format::kIndexMetaKey ? format::RecordType::kIndexMeta
                                                                 : format::RecordType::kMeta;
    bad += !format::OpenRecord(type, k, v, &payload).ok();
  };
  PageWalkReport report;
  WalkPages(Bytes(file), meta, options, &report);
  return bad;
}

class PageWalkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    MakeDatabase(dir_->path() / "db");
    file_ = new std::string(ReadFile(dir_->path() / "db" / "data.mdb"));
  }
  static void TearDownTestSuite() {
    delete file_;
    delete dir_;
  }
  static TempDir* dir_;
  static std::string* file_;
};
TempDir* PageWalkTest::dir_ = nullptr;
std::string* PageWalkTest::file_ = nullptr;

TEST_F(PageWalkTest, AHealthyFileWalksCleanWithEveryPageAccountedFor) {
  const lmdb::MetaPage meta = Newest(*file_);
  ASSERT_FALSE(lmdb::MetaProblem(meta, meta.txnid % 2).has_value());
  PageWalkReport report;
  WalkPages(Bytes(*file_), meta, {}, &report);
  EXPECT_TRUE(report.ok()) << report.problems.front();
  EXPECT_EQ(report.tables.size(), static_cast<size_t>(kTableCount));
  size_t free_pages = 0;
  for (bool u : report.used) free_pages += !u;
  EXPECT_GT(free_pages, 0u) << "the removals should have freed pages";
  EXPECT_EQ(report.used.size(), meta.last_page + 1);
}

TEST_F(PageWalkTest, DeliversEveryRecordLmdbHolds) {
  std::map<std::string, uint64_t> walked;
  PageWalkOptions options;
  options.on_record = [&](std::string_view table, std::string_view, std::string_view) { ++walked[std::string(table)]; };
  PageWalkReport report;
  WalkPages(Bytes(*file_), Newest(*file_), options, &report);
  std::unique_ptr<Env> env;
  EnvOptions read_only;
  read_only.read_only = true;
  ASSERT_TRUE(Env::Open((dir_->path() / "db").string(), read_only, &env).ok());
  std::unique_ptr<ReadTxn> txn;
  ASSERT_TRUE(env->BeginRead(&txn).ok());
  txn->UseIndexSlot(0);  // every table by its own name, whichever slot the index is in
  for (int t = 0; t < kTableCount; ++t) {
    MDB_stat st;
    ASSERT_TRUE(txn->TableStat(static_cast<Table>(t), &st).ok());
    EXPECT_EQ(walked[std::string(TableName(static_cast<Table>(t)))], st.ms_entries) << TableName(static_cast<Table>(t));
  }
}

TEST_F(PageWalkTest, EveryOverwrittenPageInUseIsFoundAndFreePagesAreHarmless) {
  const lmdb::MetaPage meta = Newest(*file_);
  PageWalkReport clean;
  WalkPages(Bytes(*file_), meta, {}, &clean);
  std::mt19937 rng(7);
  size_t used = 0;
  for (uint64_t p = 2; p <= meta.last_page; ++p) {
    for (int pattern = 0; pattern < 3; ++pattern) {
      std::string damaged = *file_;
      char* page = damaged.data() + p * 4096;
      if (pattern == 0) std::memset(page, 0, 4096);
      if (pattern == 1) for (int i = 0; i < 4096; ++i) page[i] = static_cast<char>(rng());
      if (pattern == 2) std::memcpy(page, file_->data() + (p == 2 ? 3 : p - 1) * 4096, 4096);
      PageWalkReport report;
      WalkPages(Bytes(damaged), meta, {}, &report);
      if (clean.checked[p]) {
        EXPECT_FALSE(report.ok()) << "page " << p << " pattern " << pattern;
      } else if (clean.used[p]) {
        // Value bytes inside an overflow run: the structure holds, and the
        // record's checksum catches the damage.
        ASSERT_TRUE(report.ok()) << "page " << p << ": " << report.problems.front();
        EXPECT_GT(BadRecords(damaged, meta), 0u) << "page " << p << " pattern " << pattern;
      } else {
        EXPECT_TRUE(report.ok()) << "free page " << p << " pattern " << pattern << ": " << report.problems.front();
      }
    }
    used += clean.used[p];
  }
  EXPECT_GT(used, 10u);
}

TEST_F(PageWalkTest, DamagedHeaderFieldsOfPagesInUseAreFound) {
  const lmdb::MetaPage meta = Newest(*file_);
  PageWalkReport clean;
  WalkPages(Bytes(*file_), meta, {}, &clean);
  for (uint64_t p = 2; p <= meta.last_page; ++p) {
    if (!clean.checked[p]) continue;
    for (size_t byte : {0, 3, 7, 10, 11}) {  // the page number and the flags
      std::string damaged = *file_;
      damaged[p * 4096 + byte] ^= 0x40;
      PageWalkReport report;
      WalkPages(Bytes(damaged), meta, {}, &report);
      EXPECT_FALSE(report.ok()) << "page " << p << " byte " << byte;
    }
  }
}

TEST_F(PageWalkTest, CheckAtOpenRefusesEveryTruncationAndNamesTheFile) {
  TempDir dir;
  const std::string path = (dir.path() / "data.mdb").string();
  for (size_t length : {size_t{0}, size_t{1}, size_t{152}, size_t{4095}, size_t{4096}, size_t{8191}, size_t{8192},
                        size_t{8193}, file_->size() / 2, file_->size() - 4096, file_->size() - 1}) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << file_->substr(0, length);
    Status s = CheckAtOpen(path);
    EXPECT_TRUE(s.IsCorruption()) << length << ": " << s.ToString();
    EXPECT_EQ(s.message().rfind(std::string(kDamagedPrefix) + path, 0), 0u) << s.message();
  }
  std::ofstream(path, std::ios::binary | std::ios::trunc) << *file_;
  EXPECT_TRUE(CheckAtOpen(path).ok());
}

TEST_F(PageWalkTest, CheckAtOpenNamesADamagedMetaPageAndTheIntactOne) {
  TempDir dir;
  const std::string path = (dir.path() / "data.mdb").string();
  for (int meta = 0; meta < 2; ++meta) {
    for (size_t byte : {10, 16, 20, 40}) {  // flags, magic, version, page size
      std::string damaged = *file_;
      damaged[meta * 4096 + byte] ^= 0x11;
      std::ofstream(path, std::ios::binary | std::ios::trunc) << damaged;
      Status s = CheckAtOpen(path);
      ASSERT_TRUE(s.IsCorruption()) << meta << "/" << byte;
      EXPECT_NE(s.message().find("meta page " + std::to_string(meta)), std::string::npos) << s.message();
    }
  }
  std::string both = *file_;
  std::memset(both.data(), 0, 8192);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << both;
  Status s = CheckAtOpen(path);
  EXPECT_NE(s.message().find("neither meta page"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace motiondb::store
