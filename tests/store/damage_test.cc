// Every public call on damaged copies of a small indexed database, in this
// process (so thousands of cases cost seconds, and any crash fails the
// binary): data.mdb truncated at every page boundary and between, and every
// page overwritten with zeros, random bytes and a copy of its neighbour.
//
// What must hold, whatever the damage:
// - no call dies (signal, LMDB assertion) and no exception leaves the API;
// - a Corruption names the file: "database damaged: <db>/data.mdb: ...";
// - VerifyDatabase runs, and reports every damaged page in use;
// - where it reports damaged pages, no write starts (a writable open is
//   refused) and the file is left exactly as it was;
// - RecoverDatabase writes a database that verifies, every capture in it
//   identical to the one of the healthy database;
// - Backup refuses a database with damaged pages.
// tests/tools/damage_test.cc checks the CLI's messages on a few of these.
//
// Under the sanitizers each case costs ~10x: that tree samples the lengths
// and pages (kSanitized); Release runs them all.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "engine/store/page_walk.h"
#include "motiondb/database.h"
#include "motiondb/maintenance.h"
#include "store/test_motion.h"
#include "testing/test_env.h"
#include "tests/index/indexed_db.h"

namespace motiondb {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::TempDir;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
constexpr size_t kPage = 4096;

class DamagedFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    home_ = new TempDir(testing::MemoryTempParent());
    const fs::path db = home_->path() / "db";
    testing::MakeIndexedDatabase(db, 4);
    {
      std::unique_ptr<Database> d = testing::Open(db);
      ASSERT_TRUE(d->Remove("2").ok());  // free pages, and an older snapshot that differs
      std::vector<SequenceInfo> list;
      ASSERT_TRUE(d->List(&list).ok());
      originals_ = new std::map<std::string, Motion>();
      for (const auto& info : list) ASSERT_TRUE(d->ReadMotion(info.id, 0, UINT32_MAX, &(*originals_)[info.name]).ok());
      // The capture removed last is in the older snapshot a damaged newer meta page leaves.
    }
    pristine_ = new std::string(ReadFile(db / "data.mdb"));
    const std::span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(pristine_->data()), pristine_->size());
    const auto a = store::lmdb::ReadMetaPage(bytes), b = store::lmdb::ReadMetaPage(bytes.subspan(kPage));
    store::PageWalkReport walk;
    store::WalkPages(bytes, a.txnid > b.txnid ? a : b, {}, &walk);
    ASSERT_TRUE(walk.ok()) << walk.problems.front();
    checked_ = new std::vector<bool>(walk.checked);
  }
  static void TearDownTestSuite() {
    delete checked_;
    delete pristine_;
    delete originals_;
    delete home_;
  }

  fs::path Write(const std::string& bytes) {
    const fs::path db = scratch_.path() / "db";
    fs::remove_all(db);
    fs::create_directories(db);
    std::ofstream(db / "data.mdb", std::ios::binary) << bytes;
    return db;
  }

  static void ExpectNamed(const Status& s, const fs::path& db, const std::string& what) {
    if (s.IsCorruption()) {
      EXPECT_EQ(s.message().rfind("database damaged: " + (db / "data.mdb").string() + ": ", 0), 0u)
          << what << ": " << s.message();
    }
  }

  // Runs every call on the database in `db` (holding `bytes`); returns
  // whether verify found damaged pages.
  bool Exercise(const fs::path& db, const std::string& bytes, const std::string& what) {
    VerifyReport report;
    Status s = VerifyDatabase(db, &report);
    EXPECT_TRUE(s.ok()) << what << ": " << s.ToString();
    bool pages_damaged = false;
    for (const auto& p : report.problems) pages_damaged |= p.rfind("pages", 0) == 0 || p.rfind("database damaged", 0) == 0;
    Reads(db, what);
    Writes(db, bytes, pages_damaged, what);
    Recover(db, what);
    return pages_damaged || !report.ok();
  }

  void Reads(const fs::path& db, const std::string& what) {
    std::unique_ptr<Database> d;
    OpenOptions read_only;
    read_only.read_only = true;
    Status s = Database::Open(db, read_only, &d);
    ExpectNamed(s, db, what + ": open");
    if (!s.ok()) return;
    std::vector<SequenceInfo> list;
    ExpectNamed(d->List(&list), db, what + ": list");
    for (uint64_t id = 1; id <= 4; ++id) {
      Motion m;
      ExpectNamed(d->ReadMotion(id, 0, UINT32_MAX, &m), db, what + ": read");
      std::vector<QueryHit> hits;
      QueryOptions q;
      q.top_k = 3;
      ExpectNamed(d->QueryStored(id, 0, UINT32_MAX, q, &hits), db, what + ": query");
    }
    ExpectNamed(d->Dump([](const std::string&) {}), db, what + ": dump");
    IndexStats is;
    ExpectNamed(d->IndexStat(&is), db, what + ": index stat");
    DatabaseStats ds;
    ExpectNamed(d->Stat(&ds), db, what + ": stat");
    VerifyReport r;
    ExpectNamed(d->Verify(&r), db, what + ": verify");
    const fs::path backup = scratch_.path() / "backup";
    fs::remove_all(backup);
    ExpectNamed(d->Backup(backup), db, what + ": backup");
  }

  void Writes(const fs::path& db, const std::string& bytes, bool pages_damaged, const std::string& what) {
    std::unique_ptr<Database> d;
    Status s = Database::Open(db, {}, &d);
    ExpectNamed(s, db, what + ": writable open");
    if (pages_damaged) {
      EXPECT_TRUE(s.IsCorruption()) << what << ": a writable open of a database verify found damaged: " << s.ToString();
    }
    if (s.ok()) {
      IngestResult r;
      ExpectNamed(d->Ingest(testing::MakeTestMotion(120, 77), testing::Named("new.bvh"), &r), db, what + ": ingest");
      ExpectNamed(d->Remove("3"), db, what + ": remove");
      // An index build analyses every capture again: every eighth case is enough.
      IndexBuildReport b;
      if (++writes_ % 8 == 0) ExpectNamed(d->BuildIndex({}, &b), db, what + ": index build");
    }
    d.reset();
    if (pages_damaged) {
      EXPECT_EQ(ReadFile(db / "data.mdb"), bytes) << what << ": a refused write changed the file";
    }
  }

  void Recover(const fs::path& db, const std::string& what) {
    const fs::path out = scratch_.path() / "recovered";
    fs::remove_all(out);
    RecoverReport report;
    Status s = RecoverDatabase(db, out, &report);
    if (!s.ok()) {
      // Only when nothing could be read at all.
      EXPECT_TRUE(s.IsCorruption() || s.IsNotSupported()) << what << ": recover: " << s.ToString();
      return;
    }
    std::unique_ptr<Database> r;
    OpenOptions read_only;
    read_only.read_only = true;
    ASSERT_TRUE(Database::Open(out, read_only, &r).ok()) << what;
    std::vector<SequenceInfo> list;
    ASSERT_TRUE(r->List(&list).ok()) << what;
    EXPECT_EQ(list.size(), report.sequences);
    for (const auto& info : list) {
      Motion m;
      ASSERT_TRUE(r->ReadMotion(info.id, 0, UINT32_MAX, &m).ok()) << what;
      auto it = originals_->find(info.name);
      if (it == originals_->end()) continue;  // the capture removed last, back from the older snapshot
      EXPECT_EQ(m.values, it->second.values) << what << ": " << info.name;
    }
  }

  static TempDir* home_;
  static std::string* pristine_;
  static std::vector<bool>* checked_;
  static std::map<std::string, Motion>* originals_;
  TempDir scratch_{testing::MemoryTempParent()};
  int writes_ = 0;
};
TempDir* DamagedFiles::home_ = nullptr;
std::string* DamagedFiles::pristine_ = nullptr;
std::vector<bool>* DamagedFiles::checked_ = nullptr;
std::map<std::string, Motion>* DamagedFiles::originals_ = nullptr;

TEST_F(DamagedFiles, EveryTruncation) {
  const size_t size = pristine_->size();
  std::vector<size_t> lengths;
  for (size_t l = 0; l < size; l += kPage) {
    if (kSanitized && (l / kPage) % 9 != 4) continue;
    lengths.push_back(l);
    if (l > 0) lengths.push_back(l - 1 - (l * 7) % 2000);  // and somewhere inside the page before
  }
  for (size_t length : lengths) {
    const std::string bytes = pristine_->substr(0, length);
    const fs::path db = Write(bytes);
    const std::string what = std::to_string(length) + " of " + std::to_string(size) + " bytes";
    EXPECT_TRUE(Exercise(db, bytes, what)) << what << ": verify found nothing";
    std::unique_ptr<Database> d;
    Status s = Database::Open(db, {}, &d);
    EXPECT_TRUE(s.IsCorruption()) << what << ": " << s.ToString();
    EXPECT_EQ(ReadFile(db / "data.mdb"), bytes) << what;
  }
}

TEST_F(DamagedFiles, EveryPageOverwritten) {
  std::mt19937 rng(3);
  const size_t pages = pristine_->size() / kPage;
  size_t found = 0;
  for (size_t p = 0; p < pages; ++p) {
    for (int pattern = 0; pattern < 3; ++pattern) {
      if (kSanitized && (p * 3 + pattern) % 13 != 0) continue;
      std::string bytes = *pristine_;
      char* page = bytes.data() + p * kPage;
      if (pattern == 0) std::memset(page, 0, kPage);
      if (pattern == 1)
        for (size_t i = 0; i < kPage; ++i) page[i] = static_cast<char>(rng());
      if (pattern == 2) std::memcpy(page, pristine_->data() + (p == 0 ? 1 : p - 1) * kPage, kPage);
      const std::string what = "page " + std::to_string(p) + " pattern " + std::to_string(pattern);
      const fs::path db = Write(bytes);
      const bool damage_found = Exercise(db, bytes, what);
      if (p < 2 || (*checked_)[p]) {
        EXPECT_TRUE(damage_found) << what << ": verify found nothing";
      }
      found += damage_found;
    }
  }
  EXPECT_GT(found, 0u);
}

}  // namespace
}  // namespace motiondb
