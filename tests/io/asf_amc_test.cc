// ReadAsf / ReadAmc on small inline files, the Acclaim rotation convention
// checked against forward kinematics computed by hand, and the exports.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>

#include "engine/core/rotation.h"
#include "engine/io/import.h"
#include "testing/test_env.h"

namespace motiondb::io {
namespace {

constexpr const char* kAsf =
    "# a CMU-style skeleton\n"
    ":version 1.10\n"
    ":name TEST\n"
    ":units\n"
    "  mass 1.0\n"
    "  length 0.45\n"
    "  angle deg\n"
    ":documentation\n"
    "   free text: with colons, begin and end words\n"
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
    "     axis 0 0 90  XYZ\n"
    "    dof rx ry rz\n"
    "    limits (-160.0 20.0)\n"
    "           (-inf inf)\n"
    "           (-60.0 70.0)\n"
    "  end\n"
    "  begin\n"
    "     id 2\n"
    "     name b\n"
    "     direction 0 1 0\n"
    "     length 3\n"
    "     axis 10 0 0 XYZ\n"
    "    dof rx\n"
    "    limits (-10 10)\n"
    "  end\n"
    "  begin\n"
    "     id 3\n"
    "     name c\n"
    "     direction 0 0 1\n"
    "     length 1\n"
    "     axis 0 0 0 XYZ\n"
    "  end\n"
    ":hierarchy\n"
    "  begin\n"
    "    root a c\n"
    "    a b\n"
    "  end\n";

// Bones in any order per frame; "c" has no dof and no line.
constexpr const char* kAmc =
    "#!OML:ASF test.asf\n"
    ":FULLY-SPECIFIED\n"
    ":DEGREES\n"
    "1\n"
    "b 7\n"
    "root 1 2 3 10 20 30\n"
    "a 5 15 25\n"
    "2\n"
    "root -1 -2 -3 -10 -20 -30\n"
    "a -5 -15 -25\n"
    "b -7\n";

Skeleton MustReadAsf(const std::string& text) {
  Skeleton s;
  Status st = ReadAsf(text, "t.asf", ImportLimits(), &s);
  EXPECT_TRUE(st.ok()) << st.ToString();
  return s;
}

Motion MustReadAmc(const Skeleton& sk, const std::string& text) {
  Motion m;
  Status st = ReadAmc(text, "t.amc", sk, ImportLimits(), &m);
  EXPECT_TRUE(st.ok()) << st.ToString();
  return m;
}

Eigen::Quaterniond Deg(int axis, double degrees) {
  return AxisRotation(axis, degrees * std::numbers::pi / 180.0);
}
// Acclaim: "XYZ" means x applied first: Rz * Ry * Rx.
Eigen::Quaterniond AcclaimXyz(double x, double y, double z) {
  return Deg(2, z) * Deg(1, y) * Deg(0, x);
}

TEST(AsfReader, SkeletonStructure) {
  Skeleton sk = MustReadAsf(kAsf);
  EXPECT_EQ(sk.name, "TEST");
  EXPECT_EQ(sk.length_unit, 0.45);
  EXPECT_FALSE(sk.angles_in_radians);
  ASSERT_EQ(sk.joints.size(), 4u);
  EXPECT_EQ(sk.joints[0].name, "root");
  EXPECT_EQ(sk.joints[1].name, "a");
  EXPECT_EQ(sk.joints[2].name, "b");
  EXPECT_EQ(sk.joints[3].name, "c");
  EXPECT_EQ(sk.joints[2].parent, 1);
  EXPECT_EQ(sk.joints[3].parent, 0);
  // Children of the root start at the root; b starts at a's end.
  EXPECT_EQ(sk.joints[1].offset, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(sk.joints[2].offset, (std::array<double, 3>{2, 0, 0}));
  EXPECT_FALSE(sk.joints[1].end_site.has_value());
  EXPECT_EQ(sk.joints[2].end_site, (std::array<double, 3>{0, 3, 0}));
  EXPECT_EQ(sk.joints[3].end_site, (std::array<double, 3>{0, 0, 1}));
  // Rotation orders are stored reversed (acclaim.h).
  EXPECT_EQ(sk.joints[0].channels,
            (std::vector<Channel>{Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                  Channel::kZrotation, Channel::kYrotation, Channel::kXrotation}));
  EXPECT_EQ(sk.joints[1].axis, (std::array<double, 3>{0, 0, 90}));
  EXPECT_EQ(sk.joints[1].axis_order, "ZYX");
  EXPECT_TRUE(sk.joints[3].channels.empty());
}

TEST(AmcReader, ValuesRawAndPermutedIntoStoredOrder) {
  Skeleton sk = MustReadAsf(kAsf);
  Motion m = MustReadAmc(sk, kAmc);
  EXPECT_EQ(m.source, SourceFormat::kAsfAmc);
  EXPECT_EQ(m.frame_count, 2u);
  EXPECT_DOUBLE_EQ(m.fps(), 120.0);
  ASSERT_EQ(m.channel_count(), 10u);
  std::vector<float> first(m.values.begin(), m.values.begin() + 10);
  EXPECT_EQ(first, (std::vector<float>{1, 2, 3, 30, 20, 10, 25, 15, 5, 7}));
}

// The local rotation is C * R(dof) * C^-1 with Acclaim's order, checked against
// the matrices of CMU's viewer written out by hand.
TEST(AmcReader, ForwardKinematicsFollowAcclaim) {
  Skeleton sk = MustReadAsf(kAsf);
  Motion m = MustReadAmc(sk, kAmc);
  Pose pose;
  ForwardKinematics(m.skeleton, m.frame(0), &pose);
  Eigen::Quaterniond root = AcclaimXyz(10, 20, 30);
  Eigen::Quaterniond ca = AcclaimXyz(0, 0, 90);
  Eigen::Quaterniond a = root * (ca * AcclaimXyz(5, 15, 25) * ca.conjugate());
  Eigen::Quaterniond cb = AcclaimXyz(10, 0, 0);
  Eigen::Quaterniond b = a * (cb * Deg(0, 7) * cb.conjugate());
  Eigen::Vector3d root_pos(1, 2, 3);
  Eigen::Vector3d b_pos = root_pos + a * Eigen::Vector3d(2, 0, 0);
  Eigen::Vector3d b_end = b_pos + b * Eigen::Vector3d(0, 3, 0);
  EXPECT_LT((pose.position[2] - b_pos).norm(), 1e-9);
  EXPECT_LT((EndSitePosition(m.skeleton, pose, 2) - b_end).norm(), 1e-9);
  EXPECT_LT(pose.rotation[2].angularDistance(b), 1e-9);
}

TEST(AmcReader, RadiansAndFrameRate) {
  std::string asf = kAsf;
  asf.replace(asf.find("angle deg"), 9, "angle rad");
  Skeleton sk = MustReadAsf(asf);
  EXPECT_TRUE(sk.angles_in_radians);
  Motion m = MustReadAmc(sk, ":RADIANS\n:SAMPLES-PER-SECOND 60\n1\nroot 0 0 0 0.1 0.2 0.3\na 0 0 0\nb 0.5\n");
  EXPECT_DOUBLE_EQ(m.fps(), 60.0);
  Motion bad;
  Status s = ReadAmc(":DEGREES\n", "t.amc", sk, ImportLimits(), &bad);
  EXPECT_EQ(s.message(), "t.amc:1: :DEGREES contradicts the ASF's angle unit (rad)");
}

TEST(AmcReader, Errors) {
  Skeleton sk = MustReadAsf(kAsf);
  struct Case { const char* amc; const char* message; };
  const Case cases[] = {
      {"1\nroot 1 2 3 4 5 6\na 1 2 3\n", "t.amc:4: frame 1 (line 1) has no line for bone 'b'"},
      {"1\nroot 1 2 3 4 5\n", "t.amc:2: bone 'root' expects 6 values, got 5"},
      {"1\nroot 1 2 3 4 5 6\na 1 2 3\nb 1\nb 2\n", "t.amc:5: bone 'b' given twice in frame 1"},
      {"1\nroot 1 2 3 4 5 6\na 1 2 3\nb 1\n3\n", "t.amc:5: frame 3 follows frame 1"},
      {"1\nzz 1\n", "t.amc:2: unknown bone 'zz'"},
      {"1\nb inf\n", "t.amc:2: non-finite value 'inf' for bone 'b'"},
      {"root 1 2 3 4 5 6\n", "t.amc:1: bone line 'root 1 2 3 4 5 6' before the first frame number"},
      {":WHATEVER\n", "t.amc:1: unknown AMC keyword ':WHATEVER'"},
  };
  for (const Case& c : cases) {
    Motion m;
    Status s = ReadAmc(c.amc, "t.amc", sk, ImportLimits(), &m);
    EXPECT_TRUE(s.IsInvalidArgument()) << c.amc;
    EXPECT_EQ(s.message(), c.message);
  }
}

// asf_amc_fuzz: a skeleton of a bare :root (no dof) took frames of no values,
// whose BVH export ReadBvh refuses ("frames given but the skeleton has no
// channels"), so the target's round trip aborted. Such frames are now an error.
TEST(AmcReader, FramesForASkeletonWithoutDofAreAnError) {
  const Skeleton sk = MustReadAsf(":root\n:version \n TY \n");
  ASSERT_EQ(sk.channel_count(), 0u);
  Motion m;
  Status s = ReadAmc("11", "t.amc", sk, ImportLimits(), &m);
  EXPECT_TRUE(s.IsInvalidArgument());
  EXPECT_EQ(s.message(), "t.amc:1: frame 11 given but the ASF skeleton has no dof");
  // Without frames the motion is empty, as a BVH of no channels and 0 frames.
  Motion empty = MustReadAmc(sk, ":FULLY-SPECIFIED\n:DEGREES\n");
  EXPECT_EQ(empty.frame_count, 0u);
  Motion bvh;
  s = ReadBvh(WriteBvh(empty, 0, empty.frame_count), "x.bvh", ImportLimits(), &bvh);
  EXPECT_TRUE(s.ok()) << s.ToString();
}

TEST(AsfAmcWriters, LosslessRoundTrip) {
  Skeleton sk = MustReadAsf(kAsf);
  Motion m = MustReadAmc(sk, kAmc);
  Skeleton sk2 = MustReadAsf(WriteAsf(sk));
  ASSERT_EQ(sk2.joints.size(), sk.joints.size());
  for (size_t j = 0; j < sk.joints.size(); ++j) {
    EXPECT_EQ(sk2.joints[j].name, sk.joints[j].name);
    EXPECT_EQ(sk2.joints[j].parent, sk.joints[j].parent);
    EXPECT_EQ(sk2.joints[j].channels, sk.joints[j].channels);
    EXPECT_EQ(sk2.joints[j].axis, sk.joints[j].axis);
    EXPECT_EQ(sk2.joints[j].axis_order, sk.joints[j].axis_order);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(sk2.joints[j].offset[a], sk.joints[j].offset[a], 1e-12);
  }
  Motion back = MustReadAmc(sk2, WriteAmc(m, 0, m.frame_count));
  ASSERT_EQ(back.values.size(), m.values.size());
  EXPECT_EQ(0, std::memcmp(back.values.data(), m.values.data(), m.values.size() * sizeof(float)));
  EXPECT_EQ(back.frame_time, m.frame_time);
}

TEST(AsfAmcWriters, BvhExportKeepsThePoses) {
  Skeleton sk = MustReadAsf(kAsf);
  Motion m = MustReadAmc(sk, kAmc);
  Motion bvh;
  Status s = ReadBvh(WriteBvh(m, 0, m.frame_count), "x.bvh", ImportLimits(), &bvh);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(bvh.source, SourceFormat::kBvh);
  ASSERT_EQ(bvh.skeleton.joints.size(), sk.joints.size());
  EXPECT_TRUE(bvh.skeleton.joints[3].channels.empty());
  for (uint32_t f = 0; f < m.frame_count; ++f) {
    Pose p, q;
    ForwardKinematics(m.skeleton, m.frame(f), &p);
    ForwardKinematics(bvh.skeleton, bvh.frame(f), &q);
    for (size_t j = 0; j < sk.joints.size(); ++j) {
      // float32 Euler angles: about 1e-7 relative of a few units of length.
      EXPECT_LT((EndSitePosition(m.skeleton, p, static_cast<int>(j)) -
                 EndSitePosition(bvh.skeleton, q, static_cast<int>(j))).norm(), 1e-5);
    }
  }
}

// Sections, entries and units of other dialects are skipped with a warning
// naming their line; the skeleton reads as if they were not there.
TEST(AsfReader, UnknownLinesAreWarnings) {
  std::string text = kAsf;
  auto insert_after = [&](const std::string& line, const std::string& extra) {
    text.insert(text.find(line) + line.size(), extra);
  };
  insert_after("  angle deg\n", "  time 1\n");
  insert_after("   orientation 0 0 0\n", "   scale 1 1 1\n");
  insert_after("     name b\n", "     color red\n");
  text += ":skin\n  body.skin\n";
  Skeleton sk;
  ImportWarnings warnings;
  Status s = ReadAsf(text, "t.asf", ImportLimits(), &sk, &warnings);
  ASSERT_TRUE(s.ok()) << s.ToString();
  const Skeleton plain = MustReadAsf(kAsf);
  ASSERT_EQ(sk.joints.size(), plain.joints.size());
  for (size_t j = 0; j < sk.joints.size(); ++j) {
    EXPECT_EQ(sk.joints[j].offset, plain.joints[j].offset);
    EXPECT_EQ(sk.joints[j].channels, plain.joints[j].channels);
  }
  const size_t last = static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) - 1;
  EXPECT_EQ(warnings, (ImportWarnings{"t.asf:8: unknown unit 'time' (skipped)",
                                      "t.asf:16: unknown :root entry 'scale' (skipped)",
                                      "t.asf:32: unknown bone entry 'color' (skipped)",
                                      "t.asf:" + std::to_string(last) +
                                          ": unknown ASF section ':skin', with its lines (skipped)"}));
}

TEST(AsfReader, Errors) {
  struct Case { std::string from, to; const char* message; };
  const Case cases[] = {
      {"angle deg", "angle grad", "t.asf:7: unknown angle unit 'grad'"},
      {"dof rx ry rz", "dof rx ry rx", "t.asf:22: duplicate dof 'rx'"},
      {"dof rx ry rz", "dof rx l", "t.asf:22: the bone-length dof 'l' is not supported"},
      {"name b", "name a", "t.asf:29: duplicate bone name 'a'"},
      {"    a b\n", "    a b\n    c b\n", "t.asf:47: bone 'b' has two parents"},
      {"    root a c\n", "    root a\n", "t.asf:36: bone 'c' is not in :hierarchy"},
      {"axis 0 0 90  XYZ", "axis 0 0 90 XXZ", "t.asf:21: bad axis order 'XXZ' (a permutation of XYZ)"},
      // The hierarchy under a section of another dialect is skipped with it.
      {":hierarchy", ":skin", "t.asf:16: bone 'a' is not in :hierarchy"},
      {"length 2\n", "length nan\n", "t.asf:20: bad number 'nan' in 'length'"},
  };
  for (const Case& c : cases) {
    std::string text = kAsf;
    size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    Skeleton sk;
    Status s = ReadAsf(text, "t.asf", ImportLimits(), &sk);
    EXPECT_EQ(s.message(), c.message);
  }
  // A cycle: a under b under a, detached from the root.
  std::string cyc = kAsf;
  cyc.replace(cyc.find("    root a c\n    a b\n"), 21, "    root c\n    a b\n    b a\n");
  Skeleton sk;
  Status s = ReadAsf(cyc, "t.asf", ImportLimits(), &sk);
  EXPECT_NE(s.message().find("cycle"), std::string::npos) << s.message();
}

void WriteFile(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

TEST(ImportFile, DispatchAndSkeletonLookup) {
  testing::TempDir dir;
  WriteFile(dir.path() / "07.asf", kAsf);
  WriteFile(dir.path() / "07_01.AMC", kAmc);
  WriteFile(dir.path() / "walk.bvh",
            "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\n"
            "Frame Time: 0.5\n3\n");
  Motion m;
  ImportOptions options;
  ASSERT_TRUE(ImportFile(dir.path() / "07_01.AMC", options, &m).ok());
  EXPECT_EQ(m.frame_count, 2u);
  EXPECT_EQ(m.source, SourceFormat::kAsfAmc);
  options.amc_frames_per_second = 60;
  ASSERT_TRUE(ImportFile(dir.path() / "07_01.AMC", options, &m).ok());
  EXPECT_DOUBLE_EQ(m.fps(), 60.0);
  ASSERT_TRUE(ImportFile(dir.path() / "walk.bvh", options, &m).ok());
  EXPECT_EQ(m.values, std::vector<float>{3});
  // The only .asf in the folder serves an AMC whose prefix names none.
  WriteFile(dir.path() / "other.amc", kAmc);
  EXPECT_TRUE(ImportFile(dir.path() / "other.amc", options, &m).ok());
  // An override wins.
  std::filesystem::create_directory(dir.path() / "sub");
  WriteFile(dir.path() / "sub" / "x_1.amc", kAmc);
  EXPECT_TRUE(ImportFile(dir.path() / "sub" / "x_1.amc", options, &m).IsNotFound());
  options.asf_override = dir.path() / "07.asf";
  EXPECT_TRUE(ImportFile(dir.path() / "sub" / "x_1.amc", options, &m).ok());

  EXPECT_TRUE(ImportFile(dir.path() / "07.asf", options, &m).IsInvalidArgument());
  EXPECT_TRUE(ImportFile(dir.path() / "notes.txt", options, &m).IsNotSupported());
  EXPECT_TRUE(ImportFile(dir.path() / "missing.bvh", options, &m).IsNotFound());
  options.limits.max_file_bytes = 10;
  Status s = ImportFile(dir.path() / "walk.bvh", options, &m);
  EXPECT_TRUE(s.IsResourceLimit()) << s.ToString();

  EXPECT_TRUE(IsCaptureFile("a/b/X.BVH"));
  EXPECT_TRUE(IsCaptureFile("01_01.amc"));
  EXPECT_FALSE(IsCaptureFile("01.asf"));
  EXPECT_FALSE(IsCaptureFile("labels.tsv"));
}

}  // namespace
}  // namespace motiondb::io
