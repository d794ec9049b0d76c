// Crash safety: `motiondb ingest` is killed with SIGKILL at random moments;
// after every kill the database opens, verifies clean and holds exactly the
// captures whose commit had been acknowledged (plus, at most, the one whose
// commit finished just before the kill and had not printed its line yet).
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
  ASSERT_EQ(testing::RunMotiondb({"synth", caps, "--count", "24", "--seed", "11"}).exit_code, 0);
  ASSERT_EQ(testing::RunMotiondb({"init", db}).exit_code, 0);
  std::mt19937 rng(20261214);  // fixed: the same kill moments on every run
  std::set<std::string> stored_before;
  int kills = 0, completed = 0;
  for (int round = 0; round < Kills(); ++round) {
    int fd = -1;
    pid_t pid = StartIngest(db, caps, &fd);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::microseconds(rng() % 400000));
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
    // ...and at most one capture more (committed, killed before its line was printed).
    size_t unexplained = 0;
    for (const auto& n : stored) unexplained += !acked.count(n) && !stored_before.count(n);
    EXPECT_LE(unexplained, 1u) << "round " << round;
    stored_before = stored;
    if (stored.size() == 24) {  // all in: start over so later kills hit real work
      handle.reset();
      std::filesystem::remove_all(db);
      ASSERT_EQ(testing::RunMotiondb({"init", db}).exit_code, 0);
      stored_before.clear();
    }
  }
  EXPECT_GT(kills, 0);
  std::printf("crash test: %d kills, %d runs finished before their kill\n", kills, completed);
}

}  // namespace
}  // namespace motiondb
