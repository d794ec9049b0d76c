// An indexed ingest's result does not depend on how captures are grouped into
// transactions or prepared in parallel: the same files ingested one per
// transaction (Database::Ingest), prepared up front and stored in one
// transaction (IngestPrepared), and through the bulk pipeline (IngestFiles)
// give byte-identical index records — patterns, pattern lists, postings,
// sequence index records, signatures, summary blocks and the index's meta record.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "engine/store/lmdb_env.h"
#include "format/keys.h"
#include "motiondb/database.h"
#include "motiondb/import.h"
#include "motiondb/ingest.h"
#include "testing/test_env.h"
#include "tests/index/indexed_db.h"
#include "tools/synth/synth.h"

namespace motiondb {
namespace {

namespace fs = std::filesystem;
using testing::ExpectVerifies;
using testing::Open;
using testing::TempDir;

// Every record of the index's tables, by (table, key), and the index meta.
using Records = std::map<std::pair<int, std::string>, std::string>;

Records IndexRecords(const fs::path& path) {
  Records out;
  std::unique_ptr<store::Env> env;
  store::EnvOptions ro;
  ro.read_only = true;
  EXPECT_TRUE(store::Env::Open(path.string(), ro, &env).ok());
  std::unique_ptr<store::ReadTxn> txn;
  EXPECT_TRUE(env->BeginRead(&txn).ok());
  for (store::Table t : {store::Table::kPatterns, store::Table::kPatternLists, store::Table::kPostings,
                         store::Table::kSegments, store::Table::kSignatures, store::Table::kSummaries}) {
    EXPECT_TRUE(txn->Scan(t, "", [&](std::string_view k, std::string_view v) {
                     out[{static_cast<int>(t), std::string(k)}] = std::string(v);
                     return true;
                   }).ok());
  }
  std::string_view meta;
  EXPECT_TRUE(txn->Get(store::Table::kMeta, format::kIndexMetaKey, &meta).ok());
  out[{static_cast<int>(store::Table::kMeta), std::string(format::kIndexMetaKey)}] = std::string(meta);
  return out;
}

// Short captures, so that the sanitizer build analyses them in seconds.
synth::SynthOptions Captures() {
  synth::SynthOptions o = testing::Small();
  o.count = 10;
  o.seed = 11;
  o.min_seconds = 2;
  o.max_seconds = 3;
  return o;
}

// A copy of the indexed database at `start`, ready for the rest of the files.
std::unique_ptr<Database> CopyOf(const fs::path& start, const fs::path& path) {
  fs::copy(start, path, fs::copy_options::recursive);
  return Open(path);
}

TEST(IndexedIngest, GroupingAndParallelPreparationChangeNoIndexRecord) {
  TempDir dir;
  const fs::path captures = dir.path() / "captures";
  ASSERT_TRUE(synth::WriteDataset(captures, Captures()).ok());
  std::vector<ingest::PlannedFile> files;
  ASSERT_TRUE(ingest::PlanPaths({captures.string()}, &files).ok());
  ASSERT_EQ(files.size(), 10u);
  // The first 4 files ingested and indexed by a build; each way below starts
  // from a copy of that database.
  constexpr size_t kIndexed = 4;
  const std::vector<ingest::PlannedFile> head(files.begin(), files.begin() + kIndexed), rest(files.begin() + kIndexed, files.end());
  const fs::path start = dir.path() / "start";
  {
    auto db = Open(start);
    ingest::BulkSummary summary;
    ASSERT_TRUE(ingest::IngestFiles(*db, head, {}, {}, &summary).ok());
    IndexBuildReport report;
    ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  }

  // One transaction per capture.
  {
    auto db = CopyOf(start, dir.path() / "one");
    for (const ingest::PlannedFile& f : rest) {
      Motion motion;
      ASSERT_TRUE(io::ImportFile(f.path, {}, &motion).ok());
      IngestOptions o;
      o.name = f.name;
      o.source_path = f.path.string();
      IngestResult r;
      const Status s = db->Ingest(motion, o, &r);
      ASSERT_TRUE(s.ok()) << s.ToString();
    }
    ExpectVerifies(*db);
  }
  // Every capture prepared first, all stored in one transaction.
  {
    auto db = CopyOf(start, dir.path() / "group");
    std::vector<PreparedCapture> prepared(rest.size());
    for (size_t i = 0; i < rest.size(); ++i) {
      Motion motion;
      ASSERT_TRUE(io::ImportFile(rest[i].path, {}, &motion).ok());
      IngestOptions o;
      o.name = rest[i].name;
      o.source_path = rest[i].path.string();
      ASSERT_TRUE(db->Prepare(std::move(motion), o, &prepared[i]).ok());
    }
    std::vector<IngestResult> results;
    std::vector<Status> statuses;
    ASSERT_TRUE(db->IngestPrepared(prepared, &results, &statuses).ok());
    for (const Status& s : statuses) EXPECT_TRUE(s.ok()) << s.ToString();
    ExpectVerifies(*db);
  }
  // The bulk pipeline: prepared on every core, stored in groups.
  {
    auto db = CopyOf(start, dir.path() / "bulk");
    ingest::BulkSummary summary;
    ASSERT_TRUE(ingest::IngestFiles(*db, rest, {}, {}, &summary).ok());
    EXPECT_EQ(summary.ingested, rest.size());
    ExpectVerifies(*db);
  }
  const Records one = IndexRecords(dir.path() / "one");
  EXPECT_GT(one.size(), 10u * 18u);  // at least the pattern lists
  EXPECT_TRUE(IndexRecords(dir.path() / "group") == one);
  EXPECT_TRUE(IndexRecords(dir.path() / "bulk") == one);
}

}  // namespace
}  // namespace motiondb
