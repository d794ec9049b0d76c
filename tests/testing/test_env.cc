#include "testing/test_env.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <system_error>

namespace motiondb::testing {

namespace fs = std::filesystem;

namespace {
// The environment variable when set, else the folder the build configured.
fs::path FromEnv(const char* name, const char* configured) {
  const char* v = std::getenv(name);
  return v ? fs::path(v) : fs::path(configured);
}
}  // namespace

fs::path DataDir() {
  fs::path p = FromEnv("MOTIONDB_DATA", MOTIONDB_DEFAULT_DATA_DIR);
  std::error_code ec;
  if (p.empty() || !fs::is_directory(p, ec)) return {};
  return fs::canonical(p, ec);
}

fs::path SourceDir() { return FromEnv("MOTIONDB_SOURCE_DIR", MOTIONDB_DEFAULT_SOURCE_DIR); }
fs::path BinaryDir() { return FromEnv("MOTIONDB_BINARY_DIR", MOTIONDB_DEFAULT_BINARY_DIR); }

bool InCi() {
  const char* v = std::getenv("CI");
  return v && std::string(v) == "true";
}

std::vector<fs::path> FilesUnder(const fs::path& dir, const std::vector<std::string>& exts) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    std::string ext = it->path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (std::find(exts.begin(), exts.end(), ext) != exts.end()) out.push_back(it->path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TempDir::TempDir(const fs::path& parent) {
  static std::atomic<int> counter{0};
  fs::path base = parent.empty() ? fs::temp_directory_path() : parent;
  path_ = base / ("motiondb-test-" + std::to_string(::getpid()) + "-" +
                  std::to_string(counter.fetch_add(1)));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

fs::path MemoryTempParent() {
  std::error_code ec;
  return fs::is_directory("/dev/shm", ec) && access("/dev/shm", W_OK) == 0 ? fs::path("/dev/shm") : fs::path();
}

}  // namespace motiondb::testing
