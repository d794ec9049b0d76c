// A database the user may read but not write: every command that reads works
// (without a writable lock file: LMDB opens it with MDB_NOLOCK), every command
// that writes is refused in one line, and the files are left as they were.
//
// CI runs as root, whom permission bits do not bind: the commands then run
// without CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH and CAP_FOWNER (dropped from
// the bounding set before exec), which holds root to the bits like any user.
// Where that is impossible the test skips and says why.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "testing/test_env.h"
#include "tools/cli_runner.h"

namespace motiondb {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::RunMotiondb;
using testing::ReadFile;
using testing::TempDir;

class ReadOnly : public ::testing::Test {
 protected:
  void SetUp() override {
    caps_ = (dir_.path() / "caps").string();
    db_ = (dir_.path() / "db").string();
    ASSERT_EQ(RunMotiondb({"synth", caps_, "--count", "3", "--seed", "4"}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"init", db_}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"ingest", db_, caps_}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"index", "build", db_}).exit_code, 0);
    restricted_.without_permission_override = geteuid() == 0;
    // Others may pass through to the database (a temporary folder is 0700).
    fs::permissions(dir_.path(), fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                     fs::perms::others_read | fs::perms::others_exec);
  }
  void TearDown() override { fs::permissions(db_, fs::perms::owner_all); }

  // Takes away every write permission (the lock file's too, or the lock file itself).
  void MakeReadOnly(bool keep_lock_file) {
    if (!keep_lock_file) fs::remove(fs::path(db_) / "lock.mdb");
    for (const auto& e : fs::directory_iterator(db_))
      fs::permissions(e.path(), fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    fs::permissions(db_, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                             fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  }

  // Whether permission bits bind the restricted commands here.
  bool PermissionsBind() {
    const CliResult r = RunMotiondb({"init", db_ + "/probe"}, restricted_);
    return r.exit_code == 1;
  }

  void ExpectReadsWorkAndWritesAreRefused() {
    if (!PermissionsBind()) GTEST_SKIP() << "permission bits do not bind here (cannot drop CAP_DAC_OVERRIDE)";
    const std::string before = ReadFile(fs::path(db_) / "data.mdb");
    const std::string labels = caps_ + "/labels.tsv";
    for (const std::vector<std::string>& cmd :
         {std::vector<std::string>{"ls", db_}, {"show", db_, "1"}, {"export", db_, "1"}, {"stat", db_}, {"dump", db_},
          {"verify", db_}, {"index", "stat", db_}, {"segments", db_, "1"}, {"query", db_, "--seq", "1"},
          {"eval", db_, "--labels", labels}, {"backup", db_, (dir_.path() / "copy").string()}}) {
      const CliResult r = RunMotiondb(cmd, restricted_);
      EXPECT_EQ(r.exit_code, 0) << cmd[0] << ": " << r.err;
    }
    for (const std::vector<std::string>& cmd :
         {std::vector<std::string>{"ingest", db_, caps_}, {"rm", db_, "1"}, {"index", "build", db_}}) {
      const CliResult r = RunMotiondb(cmd, restricted_);
      EXPECT_EQ(r.exit_code, 1) << cmd[0];
      EXPECT_NE(r.err.find(db_ + ": cannot be opened for writing by this user (Permission denied)"),
                std::string::npos)
          << cmd[0] << ": " << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
    EXPECT_EQ(ReadFile(fs::path(db_) / "data.mdb"), before);
  }

  TempDir dir_;
  std::string caps_, db_;
  testing::RunOptions restricted_;
};

TEST_F(ReadOnly, ALockFileTheUserMayNotWrite) {
  MakeReadOnly(true);
  ExpectReadsWorkAndWritesAreRefused();
}

TEST_F(ReadOnly, NoLockFileInAFolderTheUserMayNotWrite) {
  MakeReadOnly(false);
  ExpectReadsWorkAndWritesAreRefused();
  EXPECT_FALSE(fs::exists(fs::path(db_) / "lock.mdb"));
}

}  // namespace
}  // namespace motiondb
