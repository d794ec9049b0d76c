// The malformed corpus (tests/io/malformed/, manifest EXPECTED.tsv): every file
// is refused with the expected code, and the one-line message names the file
// and the line. The AMC cases use good.asf as their skeleton.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "engine/io/import.h"
#include "testing/test_env.h"

namespace motiondb::io {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Expected {
  std::string file, code, line, reason;
};

std::vector<Expected> Manifest(const fs::path& dir) {
  std::vector<Expected> out;
  std::istringstream in(Slurp(dir / "EXPECTED.tsv"));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    Expected e;
    std::istringstream fields(line);
    std::getline(fields, e.file, '\t');
    std::getline(fields, e.code, '\t');
    std::getline(fields, e.line, '\t');
    std::getline(fields, e.reason);
    out.push_back(e);
  }
  return out;
}

std::string CodeName(const Status& s) {
  std::string text = s.ToString();
  return text.substr(0, text.find(':'));
}

Status ReadByExtension(const fs::path& dir, const std::string& name, const Skeleton& good) {
  std::string text = Slurp(dir / name);
  std::string ext = fs::path(name).extension().string();
  if (ext == ".bvh") {
    Motion m;
    return ReadBvh(text, name, ImportLimits(), &m);
  }
  if (ext == ".asf") {
    Skeleton s;
    return ReadAsf(text, name, ImportLimits(), &s);
  }
  Motion m;
  return ReadAmc(text, name, good, ImportLimits(), &m);
}

TEST(Malformed, EveryFileIsRefusedAsExpected) {
  const fs::path dir = testing::SourceDir() / "tests/io/malformed";
  std::vector<Expected> manifest = Manifest(dir);
  ASSERT_GE(manifest.size(), 30u);
  Skeleton good;
  ASSERT_TRUE(ReadAsf(Slurp(dir / "good.asf"), "good.asf", ImportLimits(), &good).ok());
  size_t listed = 0;
  for (const Expected& e : manifest) {
    SCOPED_TRACE(e.file);
    ASSERT_TRUE(fs::exists(dir / e.file));
    Status s = ReadByExtension(dir, e.file, good);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(CodeName(s), e.code) << s.ToString();
    EXPECT_EQ(s.message().rfind(e.file + ":" + e.line + ": ", 0), 0u) << s.message();
    EXPECT_NE(s.message().find(e.reason), std::string::npos) << s.message();
    EXPECT_EQ(s.message().find('\n'), std::string::npos);
    ++listed;
  }
  // Every file of the folder is in the manifest (good.asf is the AMC skeleton).
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename() != "EXPECTED.tsv" && entry.path().filename() != "good.asf") ++files;
  EXPECT_EQ(files, listed);
}

// Too big to commit: 10^5 nested joints, generated here.
TEST(Malformed, GeneratedDeepNesting) {
  std::string text = "HIERARCHY\nROOT j\n{\nOFFSET 0 0 0\n";
  for (int j = 0; j < 100000; ++j) text += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\n";
  Motion m;
  Status s = ReadBvh(text, "deep.bvh", ImportLimits(), &m);
  EXPECT_TRUE(s.IsResourceLimit());
  // ROOT is line 2 and each level three lines: joint 512 opens on line 1538.
  EXPECT_EQ(s.message(), "deep.bvh:1538: joints nested deeper than 512");
}

}  // namespace
}  // namespace motiondb::io
