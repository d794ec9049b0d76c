// index build under concurrent writes (issue 21: "under a steady stream of
// ingests index build finishes"): captures ingested or removed while the
// build analyses are caught up, on later snapshots and finally inside the
// write transaction, and the committed index describes exactly the stored
// sequences.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>

#include "motiondb/database.h"
#include "testing/test_env.h"
#include "tests/index/indexed_db.h"

namespace motiondb {
namespace {

using testing::ExpectVerifies;
using testing::IngestRange;
using testing::Open;
using testing::TempDir;

// The index holds exactly the stored sequences, each with its 18 lists.
void ExpectIndexesEverySequence(const Database& db) {
  std::vector<SequenceInfo> list;
  ASSERT_TRUE(db.List(&list).ok());
  IndexStats st;
  ASSERT_TRUE(db.IndexStat(&st).ok());
  ASSERT_TRUE(st.exists);
  EXPECT_EQ(st.sequences, list.size());
  for (const auto& info : list)
    for (int n = 0; n < kNodeCount; ++n) {
      std::vector<SegmentInfo> segs;
      ASSERT_TRUE(db.Segments(info.id, static_cast<Node>(n), &segs).ok()) << info.name;
      EXPECT_FALSE(segs.empty()) << info.name;
    }
  ExpectVerifies(db);
}

TEST(IndexBuild, CatchesUpWhatIsIngestedAndRemovedWhileItAnalyses) {
  TempDir dir;
  auto db = Open(dir.path() / "db");
  IngestRange(*db, 0, 6);
  std::vector<SequenceInfo> before;
  ASSERT_TRUE(db->List(&before).ok());
  bool edited = false;
  IndexBuildReport report;
  Status s = db->BuildIndex(
      [&](size_t, size_t, const char* stage) {
        if (edited || std::string(stage) != "analyse") return;
        edited = true;  // while the plan's snapshot is open
        IngestRange(*db, 6, 8);
        ASSERT_TRUE(db->Remove(before[2].name).ok());
      },
      &report);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_TRUE(edited);
  EXPECT_EQ(report.caught_up, 2u);
  EXPECT_EQ(report.sequences, 7u);
  ExpectIndexesEverySequence(*db);
}

TEST(IndexBuild, FinishesWhenEveryStepSeesANewCapture) {
  // One ingest at every progress call: every catch-up round finds one more,
  // so the last ones are caught up inside the write transaction.
  TempDir dir;
  auto db = Open(dir.path() / "db");
  IngestRange(*db, 0, 4);
  uint64_t next = 4;
  int rounds = 0;
  IndexBuildReport report;
  Status s = db->BuildIndex(
      [&](size_t, size_t, const char* stage) {
        const std::string at(stage);
        if (at != "analyse" && at != "catch up") return;
        rounds += at == "catch up";
        IngestRange(*db, next, next + 1);
        ++next;
      },
      &report);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(rounds, 8);  // every round found the capture of the one before
  EXPECT_EQ(report.caught_up, next - 4);
  ExpectIndexesEverySequence(*db);
}

TEST(IndexBuild, FinishesUnderASteadyStreamOfIngests) {
  TempDir dir;
  auto db = Open(dir.path() / "db");
  IngestRange(*db, 0, 6);
  std::atomic<bool> done{false};
  std::atomic<uint64_t> ingested{6};
  std::thread stream([&] {
    for (uint64_t i = 6; i < 60 && !done; ++i) {
      IngestRange(*db, i, i + 1);  // indexed in its own transaction once the index exists
      ingested = i + 1;
    }
  });
  IndexBuildReport report;
  Status s = db->BuildIndex({}, &report);
  done = true;
  stream.join();
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_LE(report.sequences, ingested.load());
  ExpectIndexesEverySequence(*db);
}

}  // namespace
}  // namespace motiondb
