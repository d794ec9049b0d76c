// Salvage and copies: rm of a capture whose record is damaged, recover of a
// damaged database, backup while a writer runs, and dump output loaded back.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <sstream>
#include <thread>

#include "engine/store/lmdb_env.h"
#include "format/keys.h"
#include "motiondb/database.h"
#include "motiondb/maintenance.h"
#include "store/test_motion.h"
#include "testing/test_env.h"
#include "tests/index/indexed_db.h"

namespace motiondb {
namespace {

namespace fs = std::filesystem;
using store::Table;
using testing::TempDir;

// Flips a byte in the middle of the record `key` of `table`.
void DamageRecord(const fs::path& db, Table table, const std::string& key) {
  testing::Tamper(db, [&](store::WriteTxn& txn) {
    std::string_view v;
    MOTIONDB_RETURN_IF_ERROR(txn.Get(table, key, &v));
    std::string bad(v);
    bad[bad.size() / 2] ^= 0x5a;
    return txn.Put(table, key, bad);
  });
}

std::string Name(const char* prefix, uint32_t i) {
  std::string name = prefix;
  return name += std::to_string(i);
}

std::map<std::string, SequenceInfo> ByName(const Database& db) {
  std::vector<SequenceInfo> list;
  EXPECT_TRUE(db.List(&list).ok());
  std::map<std::string, SequenceInfo> out;
  for (auto& i : list) out[i.name] = i;
  return out;
}

TEST(Salvage, RemoveTakesOutACaptureWhoseRecordIsDamaged) {
  TempDir dir(testing::MemoryTempParent());
  const fs::path path = dir.path() / "db";
  testing::MakeIndexedDatabase(path, 4);
  std::map<std::string, SequenceInfo> before = ByName(*testing::Open(path));
  DamageRecord(path, Table::kSequences, format::IdKey(2));
  DamageRecord(path, Table::kSequences, format::IdKey(3));
  auto db = testing::Open(path);
  std::vector<SequenceInfo> list;
  Status s = db->List(&list);
  EXPECT_TRUE(s.IsCorruption());
  EXPECT_EQ(s.message().rfind("database damaged: " + (path / "data.mdb").string() + ": ", 0), 0u) << s.message();
  // By id, and by the name its (intact) name entry still gives.
  EXPECT_TRUE(db->Remove("2").ok());
  std::string name3;
  for (const auto& [name, info] : before)
    if (info.id == 3) name3 = name;
  Status r = db->Remove(name3);
  EXPECT_TRUE(r.ok()) << r.ToString();
  EXPECT_TRUE(db->Remove("2").IsNotFound());
  testing::ExpectVerifies(*db);
  EXPECT_EQ(ByName(*db).size(), 2u);
}

TEST(Salvage, RecoverCopiesEveryIntactCaptureAndListsTheRest) {
  TempDir dir(testing::MemoryTempParent());
  const fs::path path = dir.path() / "db", out = dir.path() / "out";
  testing::MakeIndexedDatabase(path, 5);
  std::map<std::string, Motion> motions;
  std::map<std::string, SequenceInfo> before;
  {
    auto db = testing::Open(path);
    before = ByName(*db);
    for (const auto& [name, info] : before) ASSERT_TRUE(db->ReadMotion(info.id, 0, UINT32_MAX, &motions[name]).ok());
  }
  DamageRecord(path, Table::kFrames, format::ChunkKey(2, 0));
  DamageRecord(path, Table::kSequences, format::IdKey(4));
  RecoverReport report;
  Status s = RecoverDatabase(path, out, &report);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(report.sequences, 3u);
  ASSERT_EQ(report.lost.size(), 2u);
  EXPECT_EQ(report.lost[0].rfind("sequence 2 '", 0), 0u) << report.lost[0];
  EXPECT_NE(report.lost[0].find("frame chunk 0 is damaged"), std::string::npos) << report.lost[0];
  EXPECT_EQ(report.lost[1].rfind("sequence 4 '", 0), 0u) << report.lost[1];
  EXPECT_NE(report.lost[1].find("sequence record is damaged"), std::string::npos) << report.lost[1];
  EXPECT_TRUE(report.had_index);
  auto recovered = testing::Open(out);
  testing::ExpectVerifies(*recovered);
  for (const auto& [name, info] : ByName(*recovered)) {
    const SequenceInfo& old = before.at(name);
    EXPECT_EQ(info.id, old.id);
    EXPECT_EQ(info.tags, old.tags);
    EXPECT_EQ(info.ingested_unix_ms, old.ingested_unix_ms);
    Motion m;
    ASSERT_TRUE(recovered->ReadMotion(info.id, 0, UINT32_MAX, &m).ok());
    EXPECT_EQ(m.values, motions.at(name).values) << name;
  }
  // Ids are never reused: the next capture comes after every id the source gave.
  IngestResult r;
  ASSERT_TRUE(recovered->Ingest(testing::MakeTestMotion(50, 99), testing::Named("new.bvh"), &r).ok());
  EXPECT_EQ(r.id, 6u);
  EXPECT_TRUE(RecoverDatabase(path, out, &report).IsAlreadyExists());
}

TEST(Salvage, BackupWhileAWriterRunsIsConsistentAndCompacted) {
  TempDir dir(testing::MemoryTempParent());
  const fs::path path = dir.path() / "db";
  auto db = testing::Open(path);
  IngestResult r;
  for (uint32_t i = 0; i < 20; ++i)
    ASSERT_TRUE(db->Ingest(testing::MakeTestMotion(200, i), testing::Named(Name("warm", i)), &r).ok());
  for (uint32_t i = 0; i < 20; i += 2) ASSERT_TRUE(db->Remove(Name("warm", i)).ok());  // free pages
  std::atomic<bool> done{false};
  std::thread writer([&] {
    IngestResult w;
    for (uint32_t i = 100; i < 140; ++i)
      EXPECT_TRUE(db->Ingest(testing::MakeTestMotion(150, i), testing::Named(Name("w", i)), &w).ok());
    done = true;
  });
  std::vector<fs::path> backups;
  for (int b = 0; !done || b < 2; ++b) {
    backups.push_back(dir.path() / Name("backup", b));
    Status s = db->Backup(backups.back());
    ASSERT_TRUE(s.ok()) << s.ToString();
  }
  writer.join();
  backups.push_back(dir.path() / "final");  // after the last commit: every capture
  ASSERT_TRUE(db->Backup(backups.back()).ok());
  size_t previous = 0;
  for (const fs::path& b : backups) {
    std::unique_ptr<Database> copy;
    ASSERT_TRUE(Database::Open(b, testing::ReadOnly(), &copy).ok());
    testing::ExpectVerifies(*copy);
    const auto list = ByName(*copy);
    EXPECT_GE(list.size(), previous);  // each a snapshot of a later moment
    previous = list.size();
    for (const auto& [name, info] : list) {
      Motion m;
      ASSERT_TRUE(copy->ReadMotion(info.id, 0, UINT32_MAX, &m).ok());
      const bool warm = name.rfind("warm", 0) == 0;
      const uint32_t seed = static_cast<uint32_t>(std::stoul(name.substr(warm ? 4 : 1)));
      EXPECT_EQ(m.values, testing::MakeTestMotion(warm ? 200 : 150, seed).values) << name;
    }
  }
  EXPECT_EQ(previous, 50u);
  // Compacted: the last copy holds no free pages, so it is smaller than the source.
  EXPECT_LT(fs::file_size(backups.back() / "data.mdb"), fs::file_size(path / "data.mdb"));
  EXPECT_TRUE(db->Backup(backups.back()).IsAlreadyExists());
}

std::vector<std::string> DumpLines(const Database& db) {
  std::vector<std::string> lines;
  EXPECT_TRUE(db.Dump([&](const std::string& l) { lines.push_back(l); }).ok());
  return lines;
}

Status Load(const fs::path& to, const std::vector<std::string>& lines, LoadReport* report) {
  size_t next = 0;
  return LoadDatabase(to, [&](std::string* line) { return next < lines.size() ? (*line = lines[next++], true) : false; },
                      report);
}

TEST(Salvage, DumpOutputLoadsBackRecordForRecord) {
  TempDir dir(testing::MemoryTempParent());
  const fs::path path = dir.path() / "db";
  {
    auto db = testing::Open(path);
    testing::IngestRange(*db, 0, 5);
    ASSERT_TRUE(db->Remove("2").ok());  // a gap in the ids
    IngestResult r;
    // Tags in their own order, a key twice, bytes that are not ASCII.
    ASSERT_TRUE(db->Ingest(testing::MakeTestMotion(1100, 3),
                           testing::Named("long \xc3\xa9t\xc3\xa9.bvh", {{"z", "1"}, {"a", "2"}, {"z", "3"}}), &r)
                    .ok());
    IndexBuildReport b;
    ASSERT_TRUE(db->BuildIndex({}, &b).ok());
  }
  auto db = testing::Open(path);
  const std::vector<std::string> lines = DumpLines(*db);
  LoadReport report;
  Status s = Load(dir.path() / "loaded", lines, &report);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(report.sequences, 5u);
  EXPECT_TRUE(report.index);
  auto loaded = testing::Open(dir.path() / "loaded");
  testing::ExpectVerifies(*loaded);
  const std::vector<std::string> again = DumpLines(*loaded);
  ASSERT_EQ(again.size(), lines.size());
  for (size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(again[i], lines[i]) << "line " << i + 1;
  // The store without an index loads too, and queries after a build.
  std::vector<std::string> store_only;
  for (const auto& l : lines)
    if (l.find("\"table\":\"segments\"") == std::string::npos && l.find("\"key\":\"index\"") == std::string::npos &&
        l.find("\"table\":\"patterns\"") == std::string::npos && l.find("\"table\":\"postings\"") == std::string::npos &&
        l.find("\"table\":\"pattern_lists\"") == std::string::npos)
      store_only.push_back(l);
  ASSERT_TRUE(Load(dir.path() / "store", store_only, &report).ok());
  EXPECT_FALSE(report.index);
}

TEST(Salvage, LoadRefusesABadLineByNumberAndLeavesNothing) {
  TempDir dir(testing::MemoryTempParent());
  auto db = testing::Open(dir.path() / "db");
  testing::IngestRange(*db, 0, 2);
  std::vector<std::string> lines = DumpLines(*db);
  for (size_t bad : {size_t{0}, size_t{1}, lines.size() - 1}) {
    std::vector<std::string> broken = lines;
    broken[bad] = broken[bad].substr(0, broken[bad].size() / 2);
    LoadReport report;
    Status s = Load(dir.path() / "out", broken, &report);
    EXPECT_TRUE(s.IsInvalidArgument()) << s.ToString();
    EXPECT_NE(s.message().find("dump line " + std::to_string(bad + 1) + ":"), std::string::npos) << s.message();
    EXPECT_FALSE(fs::exists(dir.path() / "out"));
  }
  // A frame value changed: the frames no longer match the content hash.
  std::vector<std::string> changed = lines;
  for (auto& l : changed)
    if (l.find("\"table\":\"frames\"") != std::string::npos) {
      const size_t at = l.find_first_of("0123456789", l.find("\"values\":[["));
      l[at] = l[at] == '9' ? '8' : static_cast<char>(l[at] + 1);
      break;
    }
  LoadReport report;
  Status s = Load(dir.path() / "out", changed, &report);
  EXPECT_NE(s.message().find("content hash"), std::string::npos) << s.ToString();
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

}  // namespace
}  // namespace motiondb
