// index build's memory estimate and limit (issue 22, item 4): the build
// estimates its peak before it starts, and over the limit it refuses before
// writing anything, leaving the database byte for byte as it was.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "motiondb/database.h"
#include "testing/test_env.h"
#include "tests/index/indexed_db.h"

namespace motiondb {
namespace {

using testing::ExpectVerifies;
using testing::IngestRange;
using testing::Open;
using testing::TempDir;

std::string FileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A build held to `limit` bytes is refused with ResourceLimit, naming the
// estimate and the limit, and the data file is unchanged.
void ExpectRefused(Database& db, const std::filesystem::path& file, uint64_t limit) {
  const std::string before = FileBytes(file);
  IndexBuildOptions options;
  options.memory_limit_bytes = limit;
  IndexBuildReport report;
  bool progressed = false;
  Status s = db.BuildIndex([&](size_t, size_t, const char*) { progressed = true; }, &report, options);
  EXPECT_EQ(s.code(), Status::Code::kResourceLimit) << s.ToString();
  EXPECT_NE(s.message().find("estimated peak memory"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("nothing was written"), std::string::npos) << s.message();
  EXPECT_FALSE(progressed);  // refused before the analysis started
  EXPECT_EQ(report.estimate.limit_bytes, limit);
  EXPECT_GT(report.estimate.heap_bytes, limit);
  EXPECT_EQ(FileBytes(file), before);
}

TEST(IndexBuildMemory, TinyLimitIsRefusedBeforeAnythingIsWritten) {
  TempDir dir;
  auto db = Open(dir.path() / "db");
  IngestRange(*db, 0, 3);
  const auto file = dir.path() / "db" / "data.mdb";

  ExpectRefused(*db, file, 1 << 20);  // without an index: none is made
  IndexStats st;
  ASSERT_TRUE(db->IndexStat(&st).ok());
  EXPECT_FALSE(st.exists);

  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());  // the default limit: a fraction of this machine's memory
  ExpectRefused(*db, file, 1 << 20);              // with one: it stays as it was
  IndexStats after;
  ASSERT_TRUE(db->IndexStat(&after).ok());
  EXPECT_TRUE(after.exists);
  EXPECT_EQ(after.generation, 1u);
  EXPECT_EQ(after.sequences, 3u);
  ExpectVerifies(*db);
}

TEST(IndexBuildMemory, EstimateBoundsTheBuildAndFollowsItsDrivers) {
  TempDir dir;
  auto db = Open(dir.path() / "db");
  IngestRange(*db, 0, 2);
  IndexBuildEstimate few;
  ASSERT_TRUE(db->EstimateIndexBuild({}, &few).ok());
  IngestRange(*db, 2, 5);
  IndexBuildEstimate more;
  ASSERT_TRUE(db->EstimateIndexBuild({}, &more).ok());
  // More frames: more segments, more of them held, more of the file mapped.
  EXPECT_GT(more.segments, few.segments);
  EXPECT_GT(more.plan_bytes, few.plan_bytes);
  EXPECT_GT(more.mapped_bytes, few.mapped_bytes);
  EXPECT_GT(more.heap_bytes, few.heap_bytes);
  EXPECT_GT(more.limit_bytes, 0u);
  EXPECT_EQ(more.peak_bytes(), more.resident_bytes + more.heap_bytes + more.mapped_bytes);

  // A smaller exact-QT sample: a smaller threshold graph.
  IndexBuildOptions small;
  small.qt_exact_limit = 16;
  IndexBuildEstimate sampled;
  ASSERT_TRUE(db->EstimateIndexBuild(small, &sampled).ok());
  EXPECT_LE(sampled.qt_sample_segments, more.qt_sample_segments);
  EXPECT_LT(sampled.qt_graph_bytes, more.qt_graph_bytes);

  // The build reports the estimate it checked, which bounds what it did.
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  EXPECT_EQ(report.estimate.heap_bytes, more.heap_bytes);
  EXPECT_GE(report.estimate.segments, report.segments);
  EXPECT_GE(report.estimate.qt_sample_segments * kNodeCount, report.exact_segments);
}

}  // namespace
}  // namespace motiondb
