// Crash safety: `motiondb ingest` (with indexing on) is killed with SIGKILL at
// random moments; after every kill the database opens, verifies clean (verify
// covers the index records) and holds what `ingest --help` promises: every
// capture whose line had been printed, the captures of one prefix of the
// files (ingest commits in file order), and beyond the printed ones at most
// one transaction's worth (ingest::kMaxGroupCaptures: a commit that finished
// just before the kill, its lines not printed yet). Its index is consistent
// with them: it indexes exactly the present sequences, each has its pattern
// lists, and a query over them runs.
//
// Indexing is on because an index is built before the kills: from a few
// captures ingested first, so every later ingest indexes its capture in the
// same transaction as it stores it (the path a kill must not tear apart).
//
// MOTIONDB_CRASH_KILLS sets the number of kills (default 12; the closing note
// of the reliability issue reports a run with 200).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "motiondb/database.h"
#include "motiondb/ingest.h"
#include "testing/test_env.h"
#include "tools/cli_runner.h"

namespace motiondb {
namespace {

using testing::TempDir;

int Kills() {
  const char* v = std::getenv("MOTIONDB_CRASH_KILLS");
  return v ? std::max(1, std::atoi(v)) : 12;
}

// Starts `motiondb ingest -v DB CAPS`, returns its pid and the read end of its stdout.
pid_t StartIngest(const std::string& db, const std::string& caps, int* out_fd) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], 1);
    close(fds[0]);
    std::string bin = testing::MotiondbBinary();
    execl(bin.c_str(), bin.c_str(), "ingest", "-v", "-q", db.c_str(), caps.c_str(), (char*)nullptr);
    _exit(127);
  }
  close(fds[1]);
  *out_fd = fds[0];
  return pid;
}

// The database before the kills: `seed` ingested and indexed. *index_us is
// the wall time of the index build.
void CreateIndexedDatabase(const std::string& db, const std::string& seed, int64_t* index_us) {
  ASSERT_EQ(testing::RunMotiondb({"init", db}).exit_code, 0);
  ASSERT_EQ(testing::RunMotiondb({"ingest", "-q", db, seed}).exit_code, 0);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(testing::RunMotiondb({"index", "build", db}).exit_code, 0);
  *index_us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count();
}

// The index agrees with the stored sequences: it exists, counts exactly them,
// has every node's pattern list of each, and answers a query.
void ExpectIndexConsistent(const Database& db, const std::vector<SequenceInfo>& list, int round) {
  IndexStats st;
  ASSERT_TRUE(db.IndexStat(&st).ok()) << "round " << round;
  ASSERT_TRUE(st.exists) << "round " << round << ": the index is gone";
  EXPECT_EQ(st.sequences, list.size()) << "round " << round;
  uint64_t symbols = 0;
  for (const auto& info : list)
    for (int n = 0; n < kNodeCount; ++n) {
      std::vector<SegmentInfo> segs;
      Status s = db.Segments(info.id, static_cast<Node>(n), &segs);
      ASSERT_TRUE(s.ok()) << "round " << round << ": " << info.name << ": " << s.ToString();
      symbols += segs.size();
    }
  uint64_t indexed_symbols = 0;
  for (const auto& node : st.nodes) indexed_symbols += node.segments;
  EXPECT_EQ(symbols, indexed_symbols) << "round " << round;
  std::vector<QueryHit> hits;
  Status s = db.QueryStored(list.back().id, 0, UINT32_MAX, QueryOptions(), &hits);
  ASSERT_TRUE(s.ok()) << "round " << round << ": " << s.ToString();
  EXPECT_FALSE(hits.empty()) << "round " << round << ": a stored sequence does not find itself";
}

std::set<std::string> Acknowledged(int fd) {
  std::string all;
  char buf[4096];
  ssize_t n;
  while ((n = read(fd, buf, sizeof buf)) > 0) all.append(buf, static_cast<size_t>(n));
  close(fd);
  std::set<std::string> names;
  std::istringstream lines(all);
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind("ingested ", 0) == 0 && line.find(" as ") != std::string::npos)
      names.insert(line.substr(9, line.rfind(" as ") - 9));
  return names;
}

TEST(CrashSafety, KilledIngestLeavesExactlyTheCommittedCaptures) {
  TempDir dir;
  const std::string caps = (dir.path() / "caps").string(), db = (dir.path() / "db").string();
  const std::string seed = (dir.path() / "seed").string();
  constexpr size_t kCaptures = 24, kSeedCaptures = 4;
  ASSERT_EQ(testing::RunMotiondb({"synth", caps, "--count", std::to_string(kCaptures), "--seed", "11"}).exit_code, 0);
  ASSERT_EQ(testing::RunMotiondb({"synth", seed, "--count", std::to_string(kSeedCaptures), "--seed", "12"}).exit_code,
            0);
  // The folder's captures in the order ingest stores them (by name).
  std::vector<ingest::PlannedFile> planned;
  ASSERT_TRUE(ingest::PlanPaths({caps}, &planned).ok());
  std::vector<std::string> files;
  for (const auto& p : planned) files.push_back(p.name);
  ASSERT_EQ(files.size(), kCaptures);
  int64_t index_us = 0;
  ASSERT_NO_FATAL_FAILURE(CreateIndexedDatabase(db, seed, &index_us));
  // A run finds the captures stored already by their content hash before any
  // analysis, so it reaches the captures still to go at once and commits
  // them over ~one analysis each, on every core. Kill moments are drawn from
  // that span, measured on this machine: the index build's time per capture
  // over the cores, plus a fixed 0.4 s for the process start, so kills land
  // in the commits and not only before the first.
  const int64_t per_capture_us = std::max<int64_t>(index_us / int64_t{kSeedCaptures}, 1000);
  const int64_t cores = std::max<int64_t>(std::thread::hardware_concurrency(), 1);
  std::mt19937 rng(20261214);  // fixed: the same kill moments on every run
  std::set<std::string> stored_before;
  {
    std::unique_ptr<Database> handle;
    ASSERT_TRUE(Database::Open(db, OpenOptions(), &handle).ok());
    std::vector<SequenceInfo> list;
    ASSERT_TRUE(handle->List(&list).ok());
    for (const auto& i : list) stored_before.insert(i.name);
  }
  int kills = 0, completed = 0, refills = 0;
  size_t committed = 0;  // captures that a killed or finished run added
  for (int round = 0; round < Kills(); ++round) {
    int fd = -1;
    pid_t pid = StartIngest(db, caps, &fd);
    ASSERT_GT(pid, 0);
    const size_t to_go = kCaptures - (stored_before.size() - kSeedCaptures);
    const int64_t span_us = 400000 + static_cast<int64_t>(to_go + 2) * per_capture_us / cores;
    std::this_thread::sleep_for(std::chrono::microseconds(rng() % static_cast<uint64_t>(span_us)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) ++kills; else ++completed;
    std::set<std::string> acked = Acknowledged(fd);

    std::unique_ptr<Database> handle;
    OpenOptions ro;
    ro.read_only = true;
    Status s = Database::Open(db, ro, &handle);
    ASSERT_TRUE(s.ok()) << "round " << round << ": " << s.ToString();
    VerifyReport report;
    ASSERT_TRUE(handle->Verify(&report).ok());
    ASSERT_TRUE(report.ok()) << "round " << round << ": " << report.problems[0];
    std::vector<SequenceInfo> list;
    ASSERT_TRUE(handle->List(&list).ok());
    std::set<std::string> stored;
    for (const auto& i : list) stored.insert(i.name);
    // Everything acknowledged now, or stored before, is there...
    for (const auto& n : acked) EXPECT_TRUE(stored.count(n)) << "round " << round << ": lost " << n;
    for (const auto& n : stored_before) EXPECT_TRUE(stored.count(n)) << "round " << round << ": lost " << n;
    // ...at most one transaction more (committed, killed before its lines
    // were printed)...
    size_t unexplained = 0;
    for (const auto& n : stored) unexplained += !acked.count(n) && !stored_before.count(n);
    EXPECT_LE(unexplained, ingest::kMaxGroupCaptures) << "round " << round;
    // ...and of the folder, exactly its first files.
    size_t prefix = 0;
    while (prefix < files.size() && stored.count(files[prefix])) ++prefix;
    for (size_t f = prefix; f < files.size(); ++f)
      EXPECT_FALSE(stored.count(files[f])) << "round " << round << ": " << files[f] << " stored after a gap";
    ASSERT_NO_FATAL_FAILURE(ExpectIndexConsistent(*handle, list, round));
    committed += stored.size() - stored_before.size();
    stored_before = stored;
    if (stored.size() == kCaptures + kSeedCaptures) {  // all in: start over so later kills hit real work
      handle.reset();
      std::filesystem::remove_all(db);
      ASSERT_NO_FATAL_FAILURE(CreateIndexedDatabase(db, seed, &index_us));
      ++refills;
      stored_before.clear();
      ASSERT_TRUE(Database::Open(db, ro, &handle).ok());
      ASSERT_TRUE(handle->List(&list).ok());
      for (const auto& i : list) stored_before.insert(i.name);
    }
  }
  EXPECT_GT(kills, 0);
  std::printf("crash test: %.0f ms per capture analysed; %d kills, %d runs finished before their kill, "
              "%zu captures committed and indexed, %d times all %zu were in\n",
              per_capture_us / 1e3, kills, completed, committed, refills, kCaptures);
}

}  // namespace
}  // namespace motiondb
