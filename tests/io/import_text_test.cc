// Importing bytes without a file name (`ingest DB -`): SniffFormat, ImportText
// and ReadStream, with the errors and bounds of a file import.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "engine/io/import.h"
#include "testing/test_env.h"

namespace motiondb::io {
namespace {

constexpr const char* kBvh =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "\tOFFSET 0 0 0\n"
    "\tCHANNELS 3 Xposition Yposition Zposition\n"
    "\tEnd Site\n"
    "\t{\n"
    "\t\tOFFSET 0 1 0\n"
    "\t}\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.04\n"
    "1 2 3\n"
    "4 5 6\n";

constexpr const char* kAsf =
    ":version 1.10\n"
    ":name T\n"
    ":units\n"
    "  length 1\n"
    "  angle deg\n"
    ":root\n"
    "   order TX TY TZ RX RY RZ\n"
    "   axis XYZ\n"
    "   position 0 0 0\n"
    "   orientation 0 0 0\n"
    ":bonedata\n"
    "  begin\n"
    "     id 1\n"
    "     name a\n"
    "     direction 1 0 0\n"
    "     length 2\n"
    "     axis 0 0 0 XYZ\n"
    "    dof rx\n"
    "  end\n"
    ":hierarchy\n"
    "  begin\n"
    "    root a\n"
    "  end\n";

constexpr const char* kAmc =
    "# from a pipe\n"
    ":FULLY-SPECIFIED\n"
    ":DEGREES\n"
    "1\n"
    "root 0 0 0 0 0 0\n"
    "a 7\n";

TEST(SniffFormat, TellsBvhFromAmcByTheirFirstLines) {
  EXPECT_EQ(SniffFormat(kBvh), SourceFormat::kBvh);
  EXPECT_EQ(SniffFormat("\xEF\xBB\xBF  \r\nHIERARCHY\r\nROOT x"), SourceFormat::kBvh);
  EXPECT_EQ(SniffFormat(kAmc), SourceFormat::kAsfAmc);
  EXPECT_EQ(SniffFormat("#!OML:ASF x.asf\n:degrees\n"), SourceFormat::kAsfAmc);
  EXPECT_EQ(SniffFormat("1\nroot 0 0 0 0 0 0\n"), SourceFormat::kAsfAmc);
  // An ASF is a skeleton, not a capture; text and binary junk are neither.
  EXPECT_EQ(SniffFormat(kAsf), std::nullopt);
  EXPECT_EQ(SniffFormat(""), std::nullopt);
  EXPECT_EQ(SniffFormat("# only a comment\n"), std::nullopt);
  EXPECT_EQ(SniffFormat("HIERARCHYX\n"), std::nullopt);
  EXPECT_EQ(SniffFormat(std::string("\x89PNG\r\n\x1a\n\0\0", 10)), std::nullopt);
}

TEST(ImportText, ReadsBvhAndNamesTheSourceInErrors) {
  Motion m;
  ASSERT_TRUE(ImportText(kBvh, SourceFormat::kBvh, "<stdin>", {}, &m).ok());
  EXPECT_EQ(m.frame_count, 2u);
  EXPECT_EQ(m.values, (std::vector<float>{1, 2, 3, 4, 5, 6}));
  std::string bad = kBvh;
  bad.replace(bad.find("4 5 6"), 5, "4 x 6");
  Status s = ImportText(bad, SourceFormat::kBvh, "<stdin>", {}, &m);
  EXPECT_TRUE(s.IsInvalidArgument()) << s.ToString();
  EXPECT_EQ(s.message().rfind("<stdin>:15:", 0), 0u) << s.message();
}

TEST(ImportText, ReadsAmcWithTheSkeletonItIsGiven) {
  testing::TempDir dir;
  const auto asf = dir.path() / "t.asf";
  std::ofstream(asf) << kAsf;
  Motion m;
  Status s = ImportText(kAmc, SourceFormat::kAsfAmc, "<stdin>", {}, &m);
  EXPECT_TRUE(s.IsInvalidArgument()) << s.ToString();  // no skeleton to read it with
  EXPECT_NE(s.message().find("<stdin>"), std::string::npos) << s.message();
  ImportOptions options;
  options.asf_override = asf;
  ASSERT_TRUE(ImportText(kAmc, SourceFormat::kAsfAmc, "<stdin>", options, &m).ok());
  EXPECT_EQ(m.source, SourceFormat::kAsfAmc);
  EXPECT_EQ(m.frame_count, 1u);
  EXPECT_EQ(m.frame_time, 1.0 / kDefaultAmcFramesPerSecond);
  s = ImportText(std::string(kAmc) + "2\nroot 0 0 0 0 0 0\na bad\n", SourceFormat::kAsfAmc, "<stdin>", options,
                 &m);
  EXPECT_EQ(s.message().rfind("<stdin>:9:", 0), 0u) << s.message();
}

TEST(ImportText, HoldsTheSizeLimit) {
  ImportOptions options;
  options.limits.max_file_bytes = 16;
  Motion m;
  Status s = ImportText(kBvh, SourceFormat::kBvh, "<stdin>", options, &m);
  EXPECT_TRUE(s.IsResourceLimit()) << s.ToString();
  EXPECT_EQ(s.message().rfind("<stdin>: ", 0), 0u) << s.message();
}

// A stream of `text` as fmemopen gives it (no size known up front).
std::FILE* Stream(std::string& text) { return fmemopen(text.data(), text.size(), "r"); }

TEST(ReadStream, ReadsAWholeStreamAcrossBlocks) {
  std::string text(200000, 'x');  // several 64 KiB blocks
  text[123456] = 'y';
  std::FILE* f = Stream(text);
  ASSERT_NE(f, nullptr);
  std::string got;
  ASSERT_TRUE(ReadStream(f, "<stdin>", {}, &got).ok());
  std::fclose(f);
  EXPECT_EQ(got, text);
}

TEST(ReadStream, StopsOnceAStreamOutgrowsTheLimit) {
  std::string text(1000, 'x');
  ImportLimits limits;
  for (uint64_t limit : {999u, 0u}) {
    limits.max_file_bytes = limit;
    std::FILE* f = Stream(text);
    std::string got;
    Status s = ReadStream(f, "<stdin>", limits, &got);
    EXPECT_TRUE(s.IsResourceLimit()) << s.ToString();
    EXPECT_EQ(s.message(), "<stdin>: more than " + std::to_string(limit) + " bytes, beyond the limit");
    EXPECT_TRUE(got.empty());
    // It read one byte past the limit, not the rest of the stream.
    EXPECT_EQ(std::ftell(f), static_cast<long>(limit + 1));
    std::fclose(f);
  }
  limits.max_file_bytes = 1000;  // exactly the limit is fine
  std::FILE* f = Stream(text);
  std::string got;
  EXPECT_TRUE(ReadStream(f, "<stdin>", limits, &got).ok());
  EXPECT_EQ(got.size(), 1000u);
  std::fclose(f);
}

}  // namespace
}  // namespace motiondb::io
