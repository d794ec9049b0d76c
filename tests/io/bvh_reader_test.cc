// ReadBvh on small inline files: the quirks real exporters produce, and the
// bounds a reader must hold whatever the header claims.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "engine/io/import.h"

namespace motiondb::io {
namespace {

// A two-joint file; `data` is the frame lines, `frames` what the header says.
std::string TwoJoints(const std::string& frames, const std::string& data,
                      const std::string& time = "0.0333333") {
  return "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "\tOFFSET 0 0 0\n"
         "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
         "\tJOINT Leg\n"
         "\t{\n"
         "\t\tOFFSET 1 -2 0.5\n"
         "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"
         "\t\tEnd Site\n"
         "\t\t{\n"
         "\t\t\tOFFSET 0 -3 0\n"
         "\t\t}\n"
         "\t}\n"
         "}\n"
         "MOTION\n"
         "Frames: " + frames + "\n"
         "Frame Time: " + time + "\n" + data;
}

Motion MustRead(const std::string& text) {
  Motion m;
  Status s = ReadBvh(text, "t.bvh", ImportLimits(), &m);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return m;
}

Status ReadStatus(const std::string& text, const ImportLimits& limits = ImportLimits()) {
  Motion m;
  return ReadBvh(text, "t.bvh", limits, &m);
}

TEST(BvhReader, ReadsTinyFile) {
  Motion m = MustRead(TwoJoints("2", "1 2 3 4 5 6 7 8 9\n-1 -2 -3 -4 -5 -6 -7 -8 -9\n"));
  ASSERT_EQ(m.skeleton.joints.size(), 2u);
  EXPECT_EQ(m.source, SourceFormat::kBvh);
  EXPECT_EQ(m.skeleton.joints[0].name, "Hips");
  EXPECT_EQ(m.skeleton.joints[0].parent, -1);
  EXPECT_EQ(m.skeleton.joints[1].parent, 0);
  EXPECT_EQ(m.skeleton.joints[1].offset, (std::array<double, 3>{1, -2, 0.5}));
  EXPECT_EQ(m.skeleton.joints[1].end_site, (std::array<double, 3>{0, -3, 0}));
  EXPECT_FALSE(m.skeleton.joints[0].end_site.has_value());
  EXPECT_EQ(m.skeleton.joints[0].channels[3], Channel::kZrotation);
  EXPECT_EQ(m.frame_count, 2u);
  EXPECT_EQ(m.frame_time, 0.0333333);
  ASSERT_EQ(m.values.size(), 18u);
  EXPECT_EQ(m.values[17], -9.0f);
}

TEST(BvhReader, CrlfTabsBlankLinesAndNoFinalNewline) {
  std::string text = TwoJoints("2", "\n1\t2 3 4 5 6 7 8 9  \n\n\n-1 -2 -3 -4 -5 -6 -7 -8 -9");
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  Motion m = MustRead(crlf);
  EXPECT_EQ(m.frame_count, 2u);
  EXPECT_EQ(m.values[9], -1.0f);
  EXPECT_EQ(m.skeleton.joints[1].name, "Leg");  // no trailing '\r'
}

TEST(BvhReader, ByteOrderMarkIsSkipped) {
  Motion m = MustRead("\xEF\xBB\xBF" + TwoJoints("0", ""));
  EXPECT_EQ(m.frame_count, 0u);
}

TEST(BvhReader, NumberSpellings) {
  Motion m = MustRead(TwoJoints("1", "1.9e-005 .0333 -.5 +2 1E3 -0 1e-50 3.4028234e38 0.1\n", ".0083333"));
  EXPECT_EQ(m.frame_time, 0.0083333);
  EXPECT_EQ(m.values[0], std::strtof("1.9e-005", nullptr));
  EXPECT_EQ(m.values[1], 0.0333f);
  EXPECT_EQ(m.values[2], -0.5f);
  EXPECT_EQ(m.values[3], 2.0f);
  EXPECT_EQ(m.values[4], 1000.0f);
  EXPECT_TRUE(std::signbit(m.values[5]));
  EXPECT_EQ(m.values[6], 0.0f);  // underflow is the nearest float, not an error
  EXPECT_EQ(m.values[7], 3.4028234e38f);
}

TEST(BvhReader, ValuesAreTheNearestFloat) {
  // Digits beyond float precision, including ties a double-then-float
  // conversion could round the wrong way.
  const char* texts[] = {"0.1", "16777217", "1.00000005960464477539062500001", "93.523",
                         "-0.53398", "5.1072e-06", "123456.789", "7.038531e-26", "3.14159274101257324"};
  std::string line;
  for (const char* t : texts) line += std::string(t) + " ";
  Motion m = MustRead(TwoJoints("1", line + "\n"));
  for (size_t i = 0; i < 9; ++i) EXPECT_EQ(m.values[i], std::strtof(texts[i], nullptr)) << texts[i];
}

TEST(BvhReader, OddFrameTimesKeptAsDouble) {
  Motion m = MustRead(TwoJoints("0", "", "0.008341675008341675"));  // 119.88 fps
  EXPECT_EQ(m.frame_time, 0.008341675008341675);
  EXPECT_NEAR(m.fps(), 119.88, 1e-9);
}

TEST(BvhReader, ZeroAndOneFrames) {
  EXPECT_EQ(MustRead(TwoJoints("0", "")).values.size(), 0u);
  EXPECT_EQ(MustRead(TwoJoints("0", "\n\n")).frame_count, 0u);
  EXPECT_EQ(MustRead(TwoJoints("1", "0 0 0 0 0 0 0 0 0")).values.size(), 9u);
}

TEST(BvhReader, AnyChannelSubsetAndMixedOrders) {
  Motion m = MustRead(
      "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 4 Yrotation Xposition Zrotation Yposition\n"
      " JOINT a\n {\n  OFFSET 0 1 0\n  CHANNELS 0\n"
      "  JOINT b\n  {\n   OFFSET 0 1 0\n   CHANNELS 1 Xrotation\n  }\n }\n"
      " JOINT c\n {\n  OFFSET 0 1 0\n  CHANNELS 6 Zrotation Yrotation Xrotation Zposition Yposition Xposition\n"
      "  End Site\n  {\n   OFFSET 0 0 1\n  }\n }\n"
      " JOINT d\n {\n  OFFSET 1 0 0\n }\n"
      "}\nMOTION\nFrames: 1\nFrame Time: 0.01\n1 2 3 4 5 6 7 8 9 10 11\n");
  ASSERT_EQ(m.skeleton.joints.size(), 5u);
  EXPECT_EQ(m.skeleton.joints[0].channels,
            (std::vector<Channel>{Channel::kYrotation, Channel::kXposition, Channel::kZrotation,
                                  Channel::kYposition}));
  EXPECT_TRUE(m.skeleton.joints[1].channels.empty());
  EXPECT_EQ(m.skeleton.joints[2].parent, 1);
  EXPECT_EQ(m.skeleton.joints[3].parent, 0);
  EXPECT_EQ(m.skeleton.joints[3].channels[5], Channel::kXposition);
  // A leaf without an End Site and without CHANNELS.
  EXPECT_FALSE(m.skeleton.joints[4].end_site.has_value());
  EXPECT_TRUE(m.skeleton.joints[4].channels.empty());
  EXPECT_EQ(m.channel_count(), 11u);
}

TEST(BvhReader, NamesWithSpacesColonsAndBracesOnTheSameLine) {
  Motion m = MustRead(
      "HIERARCHY\nROOT Bip01 Pelvis {\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n"
      " JOINT mixamorig:LeftArm {\n  OFFSET 1 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
      "  End Site {\n   OFFSET 1 0 0\n  }\n }\n}\nMOTION\nFrames:\t1\nFrame  Time:0.04\n1 2 3 4 5 6\n");
  EXPECT_EQ(m.skeleton.joints[0].name, "Bip01 Pelvis");
  EXPECT_EQ(m.skeleton.joints[1].name, "mixamorig:LeftArm");
  EXPECT_TRUE(m.skeleton.joints[1].end_site.has_value());
  EXPECT_EQ(m.frame_time, 0.04);
}

// A face-and-fingers rig: 200 joints in one chain-and-fan, like the 170+ joint
// rigs of game studios.
TEST(BvhReader, ManyJoints) {
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  for (int j = 1; j < 200; ++j)
    text += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n}\n";
  text += "}\nMOTION\nFrames: 1\nFrame Time: 0.0333\n";
  for (int c = 0; c < 6 + 199 * 3; ++c) text += std::to_string(c) + " ";
  Motion m = MustRead(text + "\n");
  EXPECT_EQ(m.skeleton.joints.size(), 200u);
  EXPECT_EQ(m.values.back(), 6.0f + 199 * 3 - 1);
}

TEST(BvhReader, ChannelNamesIgnoreCase) {
  Motion m = MustRead(
      "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 2 XPOSITION zrotation\n}\nMOTION\n"
      "Frames: 1\nFrame Time: 0.1\n1 2\n");
  EXPECT_EQ(m.skeleton.joints[0].channels[1], Channel::kZrotation);
}

TEST(BvhReader, DeepNestingIsRefusedWithoutRecursion) {
  // 10^5 nested joints: an iterative parser stops at the depth limit.
  std::string text = "HIERARCHY\nROOT j\n{\nOFFSET 0 0 0\n";
  for (int j = 0; j < 100000; ++j) text += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\n";
  Status s = ReadStatus(text);
  EXPECT_TRUE(s.IsResourceLimit()) << s.ToString();
  EXPECT_NE(s.message().find("nested deeper than 512"), std::string::npos) << s.message();
  // Within the limit, a deep chain reads (and the writer does not recurse either).
  ImportLimits deep;
  constexpr int kDeep = 20000;
  deep.max_depth = kDeep + 1;
  deep.max_joints = kDeep + 1;
  std::string ok = "HIERARCHY\nROOT j\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int j = 0; j < kDeep; ++j) ok += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\n";
  for (int j = 0; j <= kDeep; ++j) ok += "}\n";
  ok += "MOTION\nFrames: 1\nFrame Time: 0.1\n5\n";
  Motion m;
  s = ReadBvh(ok, "deep.bvh", deep, &m);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(m.skeleton.joints.size(), static_cast<size_t>(kDeep + 1));
  Motion back;
  s = ReadBvh(WriteBvh(m, 0, 1), "back.bvh", deep, &back);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(back.skeleton.joints.back().parent, kDeep - 1);
}

TEST(BvhReader, AbsurdFrameCountDoesNotAllocate) {
  // 10^9 frames x 9 channels is beyond max_values: refused from the header.
  Status s = ReadStatus(TwoJoints("1000000000", "1 2 3 4 5 6 7 8 9\n"));
  EXPECT_TRUE(s.IsResourceLimit()) << s.ToString();
  EXPECT_EQ(s.message().rfind("t.bvh:17: ", 0), 0u) << s.message();
  // Within the limit the header is still not trusted: the file is refused as
  // truncated after the one line it has, having reserved only what the text
  // could hold.
  ImportLimits big;
  big.max_values = uint64_t{1} << 40;
  s = ReadStatus(TwoJoints("1000000000", "1 2 3 4 5 6 7 8 9\n"), big);
  EXPECT_TRUE(s.IsInvalidArgument()) << s.ToString();
  EXPECT_NE(s.message().find("after 1 of 1000000000 frames"), std::string::npos) << s.message();
}

TEST(BvhReader, JointLimit) {
  std::string text = "HIERARCHY\nROOT j\n{\nOFFSET 0 0 0\n";
  for (int j = 0; j < 10; ++j) text += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\n}\n";
  ImportLimits few;
  few.max_joints = 5;
  Status s = ReadStatus(text + "}\nMOTION\nFrames: 0\nFrame Time: 1\n", few);
  EXPECT_TRUE(s.IsResourceLimit()) << s.ToString();
}

TEST(BvhReader, ErrorsNameFileAndLine) {
  Status s = ReadStatus(TwoJoints("2", "1 2 3 4 5 6 7 8 9\n1 2 3 4 5 6 7 8\n"));
  EXPECT_EQ(s.message(), "t.bvh:20: expected 9 channel values, got 8");
  s = ReadStatus(TwoJoints("1", "1 2 3 4 5 6 7 8 9 10\n"));
  EXPECT_EQ(s.message(), "t.bvh:19: expected 9 channel values, got 10");
  s = ReadStatus(TwoJoints("1", "1 2 3 nan 5 6 7 8 9\n"));
  EXPECT_EQ(s.message(), "t.bvh:19: non-finite channel value 'nan'");
  s = ReadStatus(TwoJoints("1", "1 2 3 4 5 6 7 8 9\n1 2 3 4 5 6 7 8 9\n"));
  EXPECT_EQ(s.message(), "t.bvh:20: more frame lines than 'Frames: 1'");
  s = ReadStatus(TwoJoints("3", "1 2 3 4 5 6 7 8 9\n"));
  EXPECT_EQ(s.message(), "t.bvh:20: file ends after 1 of 3 frames (truncated?)");
  s = ReadStatus(TwoJoints("1", "1 2 3 4 5 6 7 8 9\n", "0"));
  EXPECT_EQ(s.message(), "t.bvh:18: bad frame time '0' (must be a positive number)");
}

// Lines other exporters add (an unknown keyword first on its line) are
// skipped with a warning naming their line, as DCC importers skip them; the
// file reads as if they were not there.
TEST(BvhReader, UnknownHierarchyLinesAreWarnings) {
  std::string text = TwoJoints("1", "1 2 3 4 5 6 7 8 9\n");
  auto insert_after = [&](const std::string& line, const std::string& extra) {
    text.insert(text.find(line) + line.size(), extra);
  };
  insert_after("HIERARCHY\n", "Exporter_Version 3.2\n");
  insert_after("\tOFFSET 1 -2 0.5\n", "\t\tJOINT_ORIENT 90 0 0\n\t\tRotationOrder ZXY\n");
  insert_after("\t\t\tOFFSET 0 -3 0\n", "\t\t\tscale_hint 1\n");
  Motion m;
  ImportWarnings warnings;
  Status s = ReadBvh(text, "t.bvh", ImportLimits(), &m, &warnings);
  ASSERT_TRUE(s.ok()) << s.ToString();
  Motion plain = MustRead(TwoJoints("1", "1 2 3 4 5 6 7 8 9\n"));
  EXPECT_EQ(m.values, plain.values);
  EXPECT_EQ(m.skeleton.joints[1].channels, plain.skeleton.joints[1].channels);
  EXPECT_EQ(m.skeleton.joints[1].end_site, plain.skeleton.joints[1].end_site);
  EXPECT_EQ(warnings, (ImportWarnings{
                          "t.bvh:2: unknown keyword 'Exporter_Version' before ROOT (line skipped)",
                          "t.bvh:10: unknown keyword 'JOINT_ORIENT' in joint 'Leg' (line skipped)",
                          "t.bvh:11: unknown keyword 'RotationOrder' in joint 'Leg' (line skipped)",
                          "t.bvh:16: unknown keyword 'scale_hint' in the End Site of joint 'Leg' (line skipped)"}));
  // Without a place for warnings the file reads the same.
  EXPECT_EQ(MustRead(text).values, plain.values);
}

// Still errors: an unknown line that opens a block, a known keyword in the
// wrong case, a word that is not first on its line (a malformed known line).
TEST(BvhReader, MalformedKnownLinesStillFail) {
  const std::string good = TwoJoints("1", "1 2 3 4 5 6 7 8 9\n");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return ReadStatus(t).message();
  };
  EXPECT_EQ(with("\t\tCHANNELS 3", "\t\tProperties {\n\t\tCHANNELS 3"),
            "t.bvh:9: unknown keyword 'Properties' in joint 'Leg' with a block that cannot be skipped");
  EXPECT_EQ(with("\t\tOFFSET 1 -2 0.5", "\t\toffset 1 -2 0.5"), "t.bvh:8: unexpected 'offset' in joint 'Leg'");
  EXPECT_EQ(with("Zrotation\n\t\tEnd", "Zrotation Wrotation\n\t\tEnd"),
            "t.bvh:9: unexpected 'Wrotation' in joint 'Leg'");
}

}  // namespace
}  // namespace motiondb::io
