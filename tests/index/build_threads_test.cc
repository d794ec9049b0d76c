// index build's result does not depend on its thread count (issue 22: "the
// build's result stays deterministic, any thread count"): captures are
// analysed on any number of workers, but admitted, clustered and joined in
// one order.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <vector>

#include "motiondb/database.h"
#include "testing/test_env.h"
#include "tests/index/indexed_db.h"

namespace motiondb {
namespace {

// The index records of the database at `path`, as `dump` prints them.
std::vector<std::string> IndexDump(const std::filesystem::path& path) {
  const std::set<std::string> index_tables = {"meta", "segments", "patterns", "pattern_lists", "postings",
                                              "signatures"};
  auto db = testing::Open(path);
  std::vector<std::string> lines;
  Status s = db->Dump([&](const std::string& line) {
    const nlohmann::json j = nlohmann::json::parse(line);
    // The database's own meta record (its creation time) is not the index's.
    if (index_tables.count(j.value("table", "")) && !j.contains("created_unix_ms")) lines.push_back(line);
  });
  EXPECT_TRUE(s.ok()) << s.ToString();
  return lines;
}

TEST(IndexBuild, BuildsTheSameIndexOnAnyNumberOfThreads) {
  testing::TempDir dir;
  std::vector<std::string> first;
  for (uint32_t threads : {1u, 2u, 5u}) {
    const auto path = dir.path() / ("db" + std::to_string(threads));
    {
      auto db = testing::Open(path);
      testing::IngestRange(*db, 0, 10);
      IndexBuildOptions options;
      options.threads = threads;
      // A small exact set: exact QT of a prefix, then joins and QT rounds of
      // the leftovers, all while later captures are still being analysed.
      options.qt_exact_limit = 24;
      IndexBuildReport report;
      ASSERT_TRUE(db->BuildIndex({}, &report, options).ok());
      ASSERT_EQ(report.sequences, 10u);
      ASSERT_GT(report.joined_segments, 0u);
      ASSERT_LT(report.exact_segments, report.segments);
    }
    const std::vector<std::string> dump = IndexDump(path);
    ASSERT_GT(dump.size(), 10u * kNodeCount);
    if (first.empty()) first = dump;
    else EXPECT_EQ(dump, first) << threads << " threads";
  }
}

}  // namespace
}  // namespace motiondb
