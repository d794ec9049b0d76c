// motiondb backup, recover and load on a healthy database, through the CLI:
// what each prints, that the copies hold the same captures, that a dump
// loads back (from a file or standard input) into a database that dumps the
// same, and that a bad dump is refused by line, leaving nothing behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "testing/test_env.h"
#include "tools/cli_runner.h"

namespace motiondb {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::RunMotiondb;
using testing::TempDir;

class MaintenanceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    caps_ = (dir_.path() / "caps").string();
    db_ = (dir_.path() / "db").string();
    ASSERT_EQ(RunMotiondb({"synth", caps_, "--count", "4", "--seed", "8"}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"init", db_}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"ingest", db_, caps_, "--labels", caps_ + "/labels.tsv"}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"index", "build", db_}).exit_code, 0);
  }
  std::string Out(const char* name) const { return (dir_.path() / name).string(); }
  TempDir dir_{testing::MemoryTempParent()};
  std::string caps_, db_;
};

TEST_F(MaintenanceCli, DumpLoadsBackFromAFileOrStandardInput) {
  const CliResult dump = RunMotiondb({"dump", db_});
  ASSERT_EQ(dump.exit_code, 0) << dump.err;
  const std::string file = Out("dump.jsonl");
  std::ofstream(file, std::ios::binary) << dump.out;
  const CliResult load = RunMotiondb({"load", Out("loaded"), file});
  ASSERT_EQ(load.exit_code, 0) << load.err;
  EXPECT_NE(load.out.find("loaded 4 sequences"), std::string::npos) << load.out;
  EXPECT_NE(load.out.find("the index was rebuilt"), std::string::npos) << load.out;
  EXPECT_EQ(RunMotiondb({"dump", Out("loaded")}).out, dump.out);
  EXPECT_EQ(RunMotiondb({"verify", Out("loaded")}).exit_code, 0);
  testing::RunOptions piped;
  piped.input = dump.out;
  ASSERT_EQ(RunMotiondb({"load", Out("piped")}, piped).exit_code, 0);
  EXPECT_EQ(RunMotiondb({"dump", Out("piped")}).out, dump.out);
  // Into a database that exists: refused.
  const CliResult again = RunMotiondb({"load", Out("loaded"), file});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_EQ(std::count(again.err.begin(), again.err.end(), '\n'), 1) << again.err;
}

TEST_F(MaintenanceCli, ABadDumpIsRefusedByLineAndLeavesNothing) {
  const std::string dump = RunMotiondb({"dump", db_}).out;
  const std::string file = Out("bad.jsonl");
  std::ofstream(file, std::ios::binary) << dump.substr(0, dump.find('\n', dump.find('\n') + 1)) << "\n{\"table\":\n";
  const CliResult r = RunMotiondb({"load", Out("loaded"), file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("motiondb load: " + file + ": dump line 3: "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Out("loaded")));
  testing::RunOptions empty;
  EXPECT_EQ(RunMotiondb({"load", Out("loaded")}, empty).exit_code, 1);
  EXPECT_FALSE(fs::exists(Out("loaded")));
}

TEST_F(MaintenanceCli, BackupAndRecoverOfAHealthyDatabaseHoldEveryCapture) {
  const std::string ls = RunMotiondb({"ls", db_}).out;
  const CliResult backup = RunMotiondb({"backup", db_, Out("backup")});
  ASSERT_EQ(backup.exit_code, 0) << backup.err;
  EXPECT_EQ(RunMotiondb({"verify", Out("backup")}).exit_code, 0);
  EXPECT_EQ(RunMotiondb({"ls", Out("backup")}).out, ls);
  EXPECT_EQ(RunMotiondb({"query", Out("backup"), "--seq", "1", "--top", "2"}).exit_code, 0) << "the index came along";
  EXPECT_EQ(RunMotiondb({"backup", db_, Out("backup")}).exit_code, 1);
  const CliResult recover = RunMotiondb({"recover", db_, Out("recovered")});
  ASSERT_EQ(recover.exit_code, 0) << recover.err;
  EXPECT_NE(recover.out.find("recovered 4 captures (4 skeletons)"), std::string::npos) << recover.out;
  EXPECT_NE(recover.out.find("the index was not copied: run `motiondb index build"), std::string::npos);
  EXPECT_TRUE(recover.err.empty()) << recover.err;
  EXPECT_EQ(RunMotiondb({"ls", Out("recovered")}).out, ls);
}

}  // namespace
}  // namespace motiondb
