// Where tests find their inputs, and the rule for real data: under CI=true a
// missing ../shared/data is a failure, elsewhere it skips the test.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace motiondb::testing {

// The shared data folder (MOTIONDB_DATA), or empty when it does not exist.
std::filesystem::path DataDir();
// The project's source folder (MOTIONDB_SOURCE_DIR).
std::filesystem::path SourceDir();
// The build folder (MOTIONDB_BINARY_DIR): where the motiondb binary lives.
std::filesystem::path BinaryDir();
// True when running under CI (CI=true).
bool InCi();
// Every file under `dir` (recursively) whose extension is one of `exts`, sorted.
std::vector<std::filesystem::path> FilesUnder(const std::filesystem::path& dir,
                                              const std::vector<std::string>& exts);
// The whole contents of file `path` (empty when it cannot be read).
std::string ReadFile(const std::filesystem::path& path);
// A fresh, empty temporary directory (under `parent`, default the system's
// temporary folder), removed when the object dies.
class TempDir {
 public:
  explicit TempDir(const std::filesystem::path& parent = {});
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A folder in memory (/dev/shm) for tests that write many small databases,
// whose fsyncs would otherwise dominate their time; empty when there is none.
std::filesystem::path MemoryTempParent();

}  // namespace motiondb::testing

// Skips the current test when the shared data is missing, or fails it under CI.
#define MOTIONDB_REQUIRE_DATA()                                                 \
  do {                                                                          \
    if (::motiondb::testing::DataDir().empty()) {                               \
      if (::motiondb::testing::InCi()) FAIL() << "../shared/data is missing (CI=true)"; \
      GTEST_SKIP() << "../shared/data is missing";                              \
    }                                                                           \
  } while (0)
