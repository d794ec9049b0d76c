#include "motiondb/database.h"

#include <gtest/gtest.h>

#include <cstring>

#include "engine/db/database_impl.h"
#include "engine/store/lmdb_env.h"
#include "format/keys.h"
#include "store/test_motion.h"
#include "testing/test_env.h"

namespace motiondb {
namespace {

using testing::MakeTestMotion;
using testing::TempDir;

std::unique_ptr<Database> CreateDb(const TempDir& dir) {
  OpenOptions o;
  o.create_if_missing = true;
  std::unique_ptr<Database> db;
  Status s = Database::Open(dir.path() / "db", o, &db);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return db;
}

IngestResult MustIngest(Database& db, const Motion& m, const std::string& name) {
  IngestResult r;
  Status s = db.Ingest(m, testing::Named(name, {{"content", "walk"}}), &r);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return r;
}

bool SameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(Database, OpenMissingFailsUnlessCreating) {
  TempDir dir;
  std::unique_ptr<Database> db;
  EXPECT_TRUE(Database::Open(dir.path() / "nope", {}, &db).IsNotFound());
  EXPECT_TRUE(Database::Open(dir.path(), {}, &db).IsNotSupported());  // a directory, not a database
  ASSERT_NE(CreateDb(dir), nullptr);
  OpenOptions exclusive;
  exclusive.create_if_missing = true;
  exclusive.error_if_exists = true;
  EXPECT_TRUE(Database::Open(dir.path() / "db", exclusive, &db).IsAlreadyExists());
}

TEST(Database, IngestThenReadGivesBackTheSameBits) {
  TempDir dir;
  auto db = CreateDb(dir);
  // Longer than one chunk, so reads cross chunk boundaries.
  Motion m = MakeTestMotion(2500, 7);
  IngestResult r = MustIngest(*db, m, "walk_01.bvh");
  EXPECT_FALSE(r.duplicate);

  Motion back;
  ASSERT_TRUE(db->ReadMotion(r.id, 0, UINT32_MAX, &back).ok());
  EXPECT_EQ(back.frame_count, m.frame_count);
  EXPECT_EQ(back.frame_time, m.frame_time);
  EXPECT_TRUE(SameBits(back.values, m.values));
  ASSERT_EQ(back.skeleton.joints.size(), m.skeleton.joints.size());
  EXPECT_EQ(back.skeleton.joints[4].offset, m.skeleton.joints[4].offset);
  EXPECT_EQ(back.skeleton.joints[4].end_site, m.skeleton.joints[4].end_site);

  Motion part;
  ASSERT_TRUE(db->ReadMotion(r.id, 1000, 1030, &part).ok());
  ASSERT_EQ(part.frame_count, 30u);
  const size_t c = m.channel_count();
  EXPECT_EQ(std::memcmp(part.values.data(), m.values.data() + 1000 * c, 30 * c * sizeof(float)), 0);
  EXPECT_TRUE(db->ReadMotion(r.id, 3000, 3010, &part).IsInvalidArgument());
}

// One frame rule, as the CLI's --frames and Python's frames=: begin < end <=
// the frames, UINT32_MAX to the end; a range past the end is an error naming
// it and the sequence's frames, never clamped to what is there.
TEST(Database, ReadMotionRefusesFramesPastTheEndInsteadOfClamping) {
  TempDir dir;
  auto db = CreateDb(dir);
  const IngestResult r = MustIngest(*db, MakeTestMotion(300, 3), "walk.bvh");
  const std::string has = "which has frames 0:300";
  Motion part;
  struct Range { uint32_t begin, end; std::string shown; };
  for (const Range& bad : {Range{290, 310, "frames 290:310"}, Range{300, UINT32_MAX, "frames 300:"},
                           Range{0, 301, "frames 0:301"}, Range{5, 5, "frames 5:5"}, Range{9, 4, "frames 9:4"},
                           Range{1000, 2000, "frames 1000:2000"}}) {
    const Status s = db->ReadMotion(r.id, bad.begin, bad.end, &part);
    EXPECT_TRUE(s.IsInvalidArgument()) << bad.shown << ": " << s.ToString();
    EXPECT_NE(s.message().find(bad.shown + " are outside sequence " + std::to_string(r.id) + ", " + has),
              std::string::npos)
        << s.message();
  }
  // The last frames, to the end, the whole of it, and none (the skeleton).
  ASSERT_TRUE(db->ReadMotion(r.id, 297, UINT32_MAX, &part).ok());
  EXPECT_EQ(part.frame_count, 3u);
  ASSERT_TRUE(db->ReadMotion(r.id, 290, 300, &part).ok());
  EXPECT_EQ(part.frame_count, 10u);
  ASSERT_TRUE(db->ReadMotion(r.id, 0, UINT32_MAX, &part).ok());
  EXPECT_EQ(part.frame_count, 300u);
  ASSERT_TRUE(db->ReadMotion(r.id, 0, 0, &part).ok());
  EXPECT_EQ(part.frame_count, 0u);
  EXPECT_EQ(part.skeleton.joints.size(), MakeTestMotion(1).skeleton.joints.size());
  // A snapshot's read is the same call.
  std::unique_ptr<Snapshot> snap;
  ASSERT_TRUE(db->BeginSnapshot(&snap).ok());
  EXPECT_TRUE(snap->ReadMotion(r.id, 299, 301, &part).IsInvalidArgument());
}

TEST(Database, FindsByIdOrNameAndKeepsTags) {
  TempDir dir;
  auto db = CreateDb(dir);
  IngestResult r = MustIngest(*db, MakeTestMotion(10), "a/b.bvh");
  SequenceInfo info;
  ASSERT_TRUE(db->Find("a/b.bvh", &info).ok());
  EXPECT_EQ(info.id, r.id);
  EXPECT_EQ(info.tag("content"), "walk");
  ASSERT_TRUE(db->Find(std::to_string(r.id), &info).ok());
  EXPECT_EQ(info.name, "a/b.bvh");
  EXPECT_TRUE(db->Find("c.bvh", &info).IsNotFound());
}

TEST(Database, DetectsDuplicatesByContentAndRefusesTakenNames) {
  TempDir dir;
  auto db = CreateDb(dir);
  IngestResult first = MustIngest(*db, MakeTestMotion(50, 1), "one.bvh");
  IngestResult again;
  ASSERT_TRUE(db->Ingest(MakeTestMotion(50, 1), testing::Named("copy.bvh"), &again).ok());
  EXPECT_TRUE(again.duplicate);
  EXPECT_EQ(again.id, first.id);
  EXPECT_EQ(again.duplicate_name, "one.bvh");
  EXPECT_TRUE(db->Ingest(MakeTestMotion(50, 2), testing::Named("one.bvh"), &again).IsAlreadyExists());
  std::vector<SequenceInfo> list;
  ASSERT_TRUE(db->List(&list).ok());
  EXPECT_EQ(list.size(), 1u);
}

// IngestPrepared stores a group in one transaction with each capture's own
// outcome: a name taken by other content refuses that capture alone (nothing
// of it written), and a capture repeating one earlier in the group is its
// duplicate.
TEST(Database, IngestPreparedStoresAGroupWithEachCapturesOwnOutcome) {
  TempDir dir;
  auto db = CreateDb(dir);
  MustIngest(*db, MakeTestMotion(50, 1), "a.bvh");
  const std::vector<std::pair<int, std::string>> group = {{2, "b.bvh"}, {3, "a.bvh"}, {2, "c.bvh"}, {4, "d.bvh"}};
  std::vector<PreparedCapture> prepared(group.size());
  for (size_t i = 0; i < group.size(); ++i)
    ASSERT_TRUE(db->Prepare(MakeTestMotion(50, group[i].first), testing::Named(group[i].second), &prepared[i]).ok());
  EXPECT_EQ(prepared[0].name(), "b.bvh");
  EXPECT_EQ(prepared[0].frames(), 50u);
  EXPECT_GT(prepared[0].encoded_bytes(), 0u);
  std::vector<IngestResult> results;
  std::vector<Status> statuses;
  ASSERT_TRUE(db->IngestPrepared(prepared, &results, &statuses).ok());
  ASSERT_EQ(statuses.size(), group.size());
  EXPECT_TRUE(statuses[0].ok() && !results[0].duplicate);
  EXPECT_TRUE(statuses[1].IsAlreadyExists()) << statuses[1].ToString();
  EXPECT_TRUE(statuses[2].ok());
  EXPECT_TRUE(results[2].duplicate);
  EXPECT_EQ(results[2].id, results[0].id);
  EXPECT_EQ(results[2].duplicate_name, "b.bvh");
  EXPECT_TRUE(statuses[3].ok() && !results[3].duplicate);
  EXPECT_EQ(results[3].id, results[0].id + 1);  // ids in group order, none spent on the refused
  std::vector<SequenceInfo> list;
  ASSERT_TRUE(db->List(&list).ok());
  std::vector<std::string> names;
  for (const auto& info : list) names.push_back(info.name);
  EXPECT_EQ(names, (std::vector<std::string>{"a.bvh", "b.bvh", "d.bvh"}));
  Motion back;
  ASSERT_TRUE(db->ReadMotion(results[3].id, 0, UINT32_MAX, &back).ok());
  EXPECT_EQ(back.values, MakeTestMotion(50, 4).values);
  VerifyReport report;
  ASSERT_TRUE(db->Verify(&report).ok());
  EXPECT_TRUE(report.ok());
}

TEST(Database, SharesOneSkeletonRecordAcrossSequences) {
  TempDir dir;
  auto db = CreateDb(dir);
  MustIngest(*db, MakeTestMotion(20, 1), "a.bvh");
  MustIngest(*db, MakeTestMotion(20, 2), "b.bvh");
  DatabaseStats st;
  ASSERT_TRUE(db->Stat(&st).ok());
  EXPECT_EQ(st.sequences, 2u);
  EXPECT_EQ(st.skeletons, 1u);
  EXPECT_EQ(st.frames, 40u);
  EXPECT_GT(st.stored_frame_bytes, 0u);
}

TEST(Database, RefusesARigThatIsNotAHumanBody) {
  TempDir dir;
  auto db = CreateDb(dir);
  Motion m = MakeTestMotion(10);
  m.skeleton.joints.resize(3);  // hips, spine, chest: no limbs
  m.values.resize(10 * m.channel_count());
  IngestResult r;
  Status s = db->Ingest(m, testing::Named("stick.bvh"), &r);
  EXPECT_TRUE(s.IsInvalidArgument()) << s.ToString();
  EXPECT_NE(s.message().find("stick.bvh"), std::string::npos) << s.message();
}

TEST(Database, RefusesInconsistentMotions) {
  TempDir dir;
  auto db = CreateDb(dir);
  IngestResult r;
  Motion m = MakeTestMotion(10);
  m.values.pop_back();
  EXPECT_TRUE(db->Ingest(m, testing::Named("short.bvh"), &r).IsInvalidArgument());
  m = MakeTestMotion(10);
  m.values[3] = std::nanf("");
  EXPECT_TRUE(db->Ingest(m, testing::Named("nan.bvh"), &r).IsInvalidArgument());
  EXPECT_TRUE(db->Ingest(MakeTestMotion(10), testing::Named(""), &r).IsInvalidArgument());
  DatabaseStats st;
  ASSERT_TRUE(db->Stat(&st).ok());
  EXPECT_EQ(st.sequences, 0u);
}

TEST(Database, RemoveDeletesEverythingAndVerifyStaysClean) {
  TempDir dir;
  auto db = CreateDb(dir);
  MustIngest(*db, MakeTestMotion(1500, 1), "a.bvh");
  IngestResult b = MustIngest(*db, MakeTestMotion(20, 2), "b.bvh");
  ASSERT_TRUE(db->Remove("a.bvh").ok());
  EXPECT_TRUE(db->Remove("a.bvh").IsNotFound());
  std::vector<SequenceInfo> list;
  ASSERT_TRUE(db->List(&list).ok());
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].id, b.id);
  VerifyReport report;
  ASSERT_TRUE(db->Verify(&report).ok());
  EXPECT_TRUE(report.ok()) << report.problems[0];
  // The removed capture can come back, under a new id.
  IngestResult again = MustIngest(*db, MakeTestMotion(1500, 1), "a.bvh");
  EXPECT_GT(again.id, b.id);
}

TEST(Database, ReopensWithItsData) {
  TempDir dir;
  uint64_t id;
  {
    auto db = CreateDb(dir);
    id = MustIngest(*db, MakeTestMotion(40), "a.bvh").id;
  }
  std::unique_ptr<Database> db;
  OpenOptions ro;
  ro.read_only = true;
  ASSERT_TRUE(Database::Open(dir.path() / "db", ro, &db).ok());
  Motion m;
  ASSERT_TRUE(db->ReadMotion(id, 0, UINT32_MAX, &m).ok());
  EXPECT_TRUE(SameBits(m.values, MakeTestMotion(40).values));
  IngestResult r;
  EXPECT_FALSE(db->Ingest(MakeTestMotion(5, 9), testing::Named("b.bvh"), &r).ok());
}

TEST(Database, DumpWritesOneJsonObjectPerRecord) {
  TempDir dir;
  auto db = CreateDb(dir);
  MustIngest(*db, MakeTestMotion(3), "a.bvh");
  std::vector<std::string> lines;
  ASSERT_TRUE(db->Dump([&](const std::string& l) { lines.push_back(l); }).ok());
  // header, meta, skeleton, skeleton hash, sequence, name, hash, one chunk
  ASSERT_EQ(lines.size(), 8u);
  EXPECT_NE(lines[0].find("\"motiondb_dump\":2"), std::string::npos);
  EXPECT_NE(lines.back().find("\"table\":\"frames\""), std::string::npos);
}

}  // namespace
}  // namespace motiondb
