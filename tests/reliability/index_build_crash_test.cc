// An index build writes the new index beside the old one in many transactions
// and publishes it with a last one (builder.h). A build killed (SIGKILL) after
// any of its write transactions must leave the old index exactly as it was:
// the database verifies clean, the index has the old generation and counts,
// and a query answers as before. The next build reclaims what the killed one
// wrote. Readers during a build see the old index, and the index written does
// not depend on how many captures a write transaction holds.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "motiondb/database.h"
#include "testing/test_env.h"
#include "tools/synth/synth.h"

namespace motiondb::reliability {
namespace {

namespace fs = std::filesystem;

constexpr int kCaptures = 6;

std::unique_ptr<Database> OpenDb(const fs::path& path, bool create = false) {
  OpenOptions open;
  open.create_if_missing = create;
  std::unique_ptr<Database> db;
  Status s = Database::Open(path, open, &db);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return db;
}

void Ingest(Database& db, int first, int count) {
  synth::SynthOptions options;
  options.min_seconds = options.max_seconds = 3;
  for (int i = first; i < first + count; ++i) {
    synth::SynthSequence seq = synth::Generate(static_cast<uint64_t>(i), options);
    IngestOptions ingest;
    ingest.name = seq.name + "_" + std::to_string(i) + ".bvh";
    IngestResult r;
    Status s = db.Ingest(seq.motion, ingest, &r);
    ASSERT_TRUE(s.ok()) << s.ToString();
  }
}

// What a reader sees of the index: its generation, counts and one query's answer.
struct Seen {
  uint64_t generation = 0, sequences = 0, segments = 0, patterns = 0;
  std::vector<std::pair<uint64_t, float>> hits;
  bool operator==(const Seen&) const = default;
};

Seen Look(const Database& db) {
  Seen seen;
  IndexStats st;
  Status s = db.IndexStat(&st);
  EXPECT_TRUE(s.ok()) << s.ToString();
  EXPECT_TRUE(st.exists);
  seen.generation = st.generation;
  seen.sequences = st.sequences;
  for (const auto& n : st.nodes) seen.segments += n.segments, seen.patterns += n.patterns;
  std::vector<QueryHit> hits;
  s = db.QueryStored(1, 0, UINT32_MAX, QueryOptions(), &hits);
  EXPECT_TRUE(s.ok()) << s.ToString();
  for (const QueryHit& h : hits) seen.hits.emplace_back(h.id, h.score);
  return seen;
}

void ExpectClean(const Database& db, const std::string& when) {
  VerifyReport report;
  ASSERT_TRUE(db.Verify(&report).ok());
  EXPECT_TRUE(report.ok()) << when << ": " << report.problems[0];
}

// Entries in the index tables of the slot the index is not in.
uint64_t EntriesOutsideTheIndex(const Database& db) {
  DatabaseStats st;
  EXPECT_TRUE(db.Stat(&st).ok());
  uint64_t in[2] = {0, 0};
  for (const TableStats& t : st.tables) {
    for (const char* name : {"segments", "patterns", "pattern_lists", "postings", "signatures", "summaries"}) {
      if (t.name == name) in[0] += t.entries;
      if (t.name == std::string(name) + ".1") in[1] += t.entries;
    }
  }
  return std::min(in[0], in[1]);  // the index's slot is the one holding it
}

// A database of kCaptures captures indexed, then two more ingested into it.
void MakeIndexed(const fs::path& path) {
  auto db = OpenDb(path, true);
  ASSERT_NO_FATAL_FAILURE(Ingest(*db, 0, kCaptures));
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  ASSERT_NO_FATAL_FAILURE(Ingest(*db, kCaptures, 2));
}

TEST(IndexBuildCrash, AKillAfterAnyWriteTransactionLeavesTheOldIndex) {
  testing::TempDir dir;
  const fs::path path = dir.path() / "db";
  ASSERT_NO_FATAL_FAILURE(MakeIndexed(path));
  Seen before;
  {
    auto db = OpenDb(path);
    before = Look(*db);
  }
  ASSERT_EQ(before.sequences, static_cast<uint64_t>(kCaptures + 2));
  // One capture per transaction: a kill after the k-th of them, k = 1 .. all;
  // then after the patterns' transaction and after the postings of the
  // first, a middle and the last of the 18 nodes (each node's postings go in
  // transactions of their own).
  std::vector<std::pair<std::string, size_t>> kills;
  for (size_t k = 1; k <= before.sequences; ++k) kills.emplace_back("write", k);
  for (size_t k : {0, 1, 9, 18}) kills.emplace_back("postings", k);
  for (const auto& kill : kills) {
    const std::string at = kill.first;
    const size_t k = kill.second;
    const std::string when = "killed after " + at + " transaction " + std::to_string(k);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      auto db = OpenDb(path);
      IndexBuildOptions options;
      options.threads = 1;
      options.write_batch_sequences = 1;
      IndexBuildReport report;
      (void)db->BuildIndex(
          [&](size_t done, size_t, const char* stage) {
            if (stage == at && done == k) raise(SIGKILL);
          },
          &report, options);
      _exit(3);  // the build finished: the kill never came
    }
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << when << ": the kill never came";
    auto db = OpenDb(path);
    ASSERT_NO_FATAL_FAILURE(ExpectClean(*db, when));
    EXPECT_EQ(Look(*db), before) << when;
    EXPECT_GT(EntriesOutsideTheIndex(*db), 0u) << when << ": the killed build wrote beside the index";
  }
  auto db = OpenDb(path);
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  ExpectClean(*db, "the build after the kills");
  const Seen after = Look(*db);
  EXPECT_GT(after.generation, before.generation);
  EXPECT_EQ(after.sequences, before.sequences);
  EXPECT_EQ(EntriesOutsideTheIndex(*db), 0u) << "what the killed builds wrote is reclaimed";
}

TEST(IndexBuildCrash, ReadersSeeTheOldIndexUntilTheBuildPublishes) {
  testing::TempDir dir;
  const fs::path path = dir.path() / "db";
  ASSERT_NO_FATAL_FAILURE(MakeIndexed(path));
  auto db = OpenDb(path);
  const Seen before = Look(*db);
  IndexBuildOptions options;
  options.write_batch_sequences = 2;
  int looked = 0;
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex(
                    [&](size_t done, size_t total, const char* stage) {
                      // The last call comes after the build published.
                      if (std::string(stage) != "write" || done == total) return;
                      EXPECT_EQ(Look(*db), before);
                      ++looked;
                    },
                    &report, options)
                  .ok());
  EXPECT_GE(looked, 2);
  ExpectClean(*db, "after the build");
}

TEST(IndexBuildCrash, TheIndexDoesNotDependOnTheCapturesPerTransaction) {
  testing::TempDir dir;
  const fs::path a = dir.path() / "a", b = dir.path() / "b";
  ASSERT_NO_FATAL_FAILURE(MakeIndexed(a));
  fs::copy(a, b);
  std::vector<std::string> dumps[2];
  const fs::path paths[2] = {a, b};
  for (int i = 0; i < 2; ++i) {
    auto db = OpenDb(paths[i]);
    IndexBuildOptions options;
    options.write_batch_sequences = i == 0 ? 1 : 0;
    options.threads = i == 0 ? 1 : 2;
    IndexBuildReport report;
    ASSERT_TRUE(db->BuildIndex({}, &report, options).ok());
    ASSERT_TRUE(db->Dump([&](const std::string& line) { dumps[i].push_back(line); }).ok());
  }
  EXPECT_EQ(dumps[0], dumps[1]);
}

}  // namespace
}  // namespace motiondb::reliability
