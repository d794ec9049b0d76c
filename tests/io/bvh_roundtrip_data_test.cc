// Every .bvh file of the shared data reads, writes and reads back bit-exact.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/io/import.h"
#include "testing/test_env.h"

namespace motiondb::io {
namespace {

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void ExpectSameSkeleton(const Skeleton& a, const Skeleton& b) {
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t j = 0; j < a.joints.size(); ++j) {
    const Joint& x = a.joints[j];
    const Joint& y = b.joints[j];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.offset, y.offset) << x.name;
    EXPECT_EQ(x.channels, y.channels) << x.name;
    EXPECT_EQ(x.end_site, y.end_site) << x.name;
  }
}

TEST(BvhRoundTripData, EveryFileIsBitExact) {
  MOTIONDB_REQUIRE_DATA();
  auto files = testing::FilesUnder(testing::DataDir(), {".bvh"});
  ASSERT_FALSE(files.empty());
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    std::string text = Slurp(path);
    Motion first, second;
    Status s = ReadBvh(text, path.filename().string(), ImportLimits(), &first);
    ASSERT_TRUE(s.ok()) << s.ToString();
    ASSERT_GT(first.frame_count, 0u);
    std::string written = WriteBvh(first, 0, first.frame_count);
    s = ReadBvh(written, "written.bvh", ImportLimits(), &second);
    ASSERT_TRUE(s.ok()) << s.ToString();
    ExpectSameSkeleton(first.skeleton, second.skeleton);
    EXPECT_EQ(first.frame_time, second.frame_time);
    ASSERT_EQ(first.frame_count, second.frame_count);
    ASSERT_EQ(first.values.size(), second.values.size());
    EXPECT_EQ(0, std::memcmp(first.values.data(), second.values.data(),
                             first.values.size() * sizeof(float)));
  }
}

}  // namespace
}  // namespace motiondb::io
