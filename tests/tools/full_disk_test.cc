// A full disk, for real: the database on a 1 MiB tmpfs, more captures than it
// holds. ingest stops at the first capture that does not fit with "no space
// left on device (DB ...)", and the database keeps every capture ingest
// acknowledged (`-v` prints a line after each commit), exactly.
//
// Mounting needs root (CAP_SYS_ADMIN); CI runs as root. Where the mount is
// impossible (an unprivileged container) the test skips and says why; the
// same failures are injected in-process by tests/store/fault_test.cc, which
// always runs.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "testing/test_env.h"
#include "tools/cli_runner.h"

namespace motiondb {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::RunMotiondb;
using testing::TempDir;

class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    disk_ = dir_.path() / "disk";
    fs::create_directories(disk_);
    if (mount("tmpfs", disk_.c_str(), "tmpfs", 0, "size=1m") != 0)
      GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << "): needs root with CAP_SYS_ADMIN";
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) {
      EXPECT_EQ(umount(disk_.c_str()), 0) << std::strerror(errno);
    }
  }
  TempDir dir_;
  fs::path disk_;
  bool mounted_ = false;
};

std::set<std::string> Acknowledged(const std::string& out) {
  std::set<std::string> names;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("ingested ", 0) == 0 && line.find(" as ") != std::string::npos)
      names.insert(line.substr(9, line.rfind(" as ") - 9));
  return names;
}

TEST_F(FullDisk, IngestStopsAtTheFirstFullDiskAndKeepsEveryAcknowledgedCapture) {
  const std::string caps = (dir_.path() / "caps").string(), db = (disk_ / "db").string();
  ASSERT_EQ(RunMotiondb({"synth", caps, "--count", "48", "--seed", "2"}).exit_code, 0);
  ASSERT_EQ(RunMotiondb({"init", db}).exit_code, 0);
  const CliResult r = RunMotiondb({"ingest", db, caps, "-v"});
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find("motiondb ingest: stopped: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(": no space left on device (DB " + db + ")"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line, not one per remaining file:\n" << r.err;
  const std::set<std::string> acked = Acknowledged(r.out);
  ASSERT_GT(acked.size(), 0u);
  ASSERT_LT(acked.size(), 48u);
  // Every acknowledged capture, and no other, intact (verify checks each one's
  // frames against the content hash of the file it came from).
  const CliResult verify = RunMotiondb({"verify", db});
  EXPECT_EQ(verify.exit_code, 0) << verify.err;
  const CliResult ls = RunMotiondb({"ls", db, "--json"});
  ASSERT_EQ(ls.exit_code, 0) << ls.err;
  std::set<std::string> stored;
  for (const auto& s : nlohmann::json::parse(ls.out)) stored.insert(s["name"].get<std::string>());
  EXPECT_EQ(stored, acked);
  // Still full: the next ingest stops at once, and the database stays as it was.
  const CliResult again = RunMotiondb({"ingest", db, caps, "-v"});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_TRUE(Acknowledged(again.out).empty()) << again.out;
  EXPECT_EQ(RunMotiondb({"verify", db}).exit_code, 0);
}

}  // namespace
}  // namespace motiondb
