// `motiondb ingest DB -`: one capture from standard input, with the errors and
// guarantees of a file (one line naming <stdin> and the line; nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "engine/io/import.h"
#include "testing/test_env.h"
#include "tools/cli_runner.h"

namespace motiondb {
namespace {

using testing::RunMotiondb;
using testing::TempDir;

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A human skeleton in CMU's ASF bone names (Y up, legs down, arms out), and an
// AMC of `frames` frames that moves the root and both thighs.
std::string HumanAsf() {
  struct Bone {
    std::string name;
    double x, y, z, length;
    bool dof;
  };
  std::vector<Bone> bones;
  std::string hierarchy = "    root lhipjoint rhipjoint lowerback\n";
  for (const auto& [s, x] : {std::pair{"l", 1.0}, std::pair{"r", -1.0}}) {
    const std::string p = s;
    bones.insert(bones.end(), {{p + "hipjoint", x, -1, 0.3, 2.5, false}, {p + "femur", 0, -1, 0, 7, true},
                               {p + "tibia", 0, -1, 0, 7, false}, {p + "foot", 0, 0, 1, 2, false},
                               {p + "toes", 0, 0, 1, 1, false}});
    hierarchy += "    " + p + "hipjoint " + p + "femur\n    " + p + "femur " + p + "tibia\n    " + p + "tibia " + p +
                 "foot\n    " + p + "foot " + p + "toes\n";
  }
  for (const char* name : {"lowerback", "upperback", "thorax", "lowerneck", "upperneck", "head"})
    bones.push_back({name, 0, 1, 0, 1.5, false});
  hierarchy += "    lowerback upperback\n    upperback thorax\n    thorax lowerneck lclavicle rclavicle\n"
               "    lowerneck upperneck\n    upperneck head\n";
  for (const auto& [s, x] : {std::pair{"l", 1.0}, std::pair{"r", -1.0}}) {
    const std::string p = s;
    bones.insert(bones.end(), {{p + "clavicle", x, 0.2, 0, 3.5, false}, {p + "humerus", x, 0, 0, 5, false},
                               {p + "radius", x, 0, 0, 3.5, false}, {p + "wrist", x, 0, 0, 1.5, false},
                               {p + "hand", x, 0, 0, 1, false}});
    hierarchy += "    " + p + "clavicle " + p + "humerus\n    " + p + "humerus " + p + "radius\n    " + p +
                 "radius " + p + "wrist\n    " + p + "wrist " + p + "hand\n";
  }
  std::string text = ":version 1.10\n:name HUMAN\n:units\n  length 1\n  angle deg\n:root\n"
                     "   order TX TY TZ RX RY RZ\n   axis XYZ\n   position 0 0 0\n   orientation 0 0 0\n:bonedata\n";
  for (size_t i = 0; i < bones.size(); ++i) {
    const Bone& b = bones[i];
    text += "  begin\n     id " + std::to_string(i + 1) + "\n     name " + b.name + "\n     direction " +
            std::to_string(b.x) + " " + std::to_string(b.y) + " " + std::to_string(b.z) + "\n     length " +
            std::to_string(b.length) + "\n     axis 0 0 0 XYZ\n" + (b.dof ? "    dof rx ry rz\n" : "") + "  end\n";
  }
  return text + ":hierarchy\n  begin\n" + hierarchy + "  end\n";
}

std::string HumanAmc(int frames) {
  std::string text = ":FULLY-SPECIFIED\n:DEGREES\n";
  for (int f = 1; f <= frames; ++f)
    text += std::to_string(f) + "\nroot 0 17 0 0 " + std::to_string(f) + " 0\nlfemur " + std::to_string(f) +
            " 0 0\nrfemur " + std::to_string(-f) + " 0 0\n";
  return text;
}

class CliStdinTest : public ::testing::Test {
 protected:
  void SetUp() override {
    caps_ = (dir_.path() / "caps").string();
    db_ = (dir_.path() / "db").string();
    ASSERT_EQ(RunMotiondb({"synth", caps_, "--count", "2", "--seed", "4"}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"init", db_}).exit_code, 0);
    bvh_ = testing::FilesUnder(caps_, {".bvh"}).front().string();
  }
  std::string File(const std::string& name, const std::string& text) {
    const std::string path = (dir_.path() / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  nlohmann::json List() { return nlohmann::json::parse(RunMotiondb({"ls", db_, "--json"}).out); }

  TempDir dir_;
  std::string caps_, db_, bvh_;
};

TEST_F(CliStdinTest, StoresTheCaptureUnderItsNameLosslessly) {
  auto r = RunMotiondb({"ingest", db_, "-", "--name", "take.bvh", "--tag", "studio=pipe"}, bvh_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ingested 1, duplicates 0, failed 0"), std::string::npos) << r.out;
  auto list = List();
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["name"], "take.bvh");
  EXPECT_EQ(list[0]["source_path"], "<stdin>");
  EXPECT_EQ(list[0]["tags"]["studio"], "pipe");
  auto exported = RunMotiondb({"export", db_, "take.bvh"});
  ASSERT_EQ(exported.exit_code, 0);
  Motion in, out;
  ASSERT_TRUE(io::ImportFile(bvh_, {}, &in).ok());
  ASSERT_TRUE(io::ReadBvh(exported.out, "export", {}, &out).ok());
  EXPECT_EQ(in.values, out.values);
  // The same bytes again are a duplicate, told as for a file; --format works too.
  r = RunMotiondb({"ingest", db_, "-", "--name", "again.bvh", "--format", "bvh"}, bvh_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("is already stored as 'take.bvh'"), std::string::npos) << r.err;
  EXPECT_EQ(List().size(), 1u);
}

TEST_F(CliStdinTest, ReadsAmcWithItsSkeleton) {
  const std::string asf = File("human.asf", HumanAsf());
  const std::string amc = File("take.amc", HumanAmc(30));
  auto r = RunMotiondb({"ingest", db_, "-", "--name", "take.amc"}, amc);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("<stdin>: an AMC motion needs its skeleton"), std::string::npos) << r.err;
  r = RunMotiondb({"ingest", db_, "-", "--name", "take.amc", "--asf", asf}, amc);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto list = List();
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["format"], "asf/amc");
  EXPECT_EQ(list[0]["frames"], 30);
}

TEST_F(CliStdinTest, BadInputIsOneLineNamingStdinAndLeavesTheDatabaseAlone) {
  ASSERT_EQ(RunMotiondb({"ingest", db_, bvh_}).exit_code, 0);
  const auto data = std::filesystem::path(db_) / "data.mdb";
  const std::string before = ReadFile(data);
  const std::string text = ReadFile(bvh_);
  struct Case {
    std::string bytes, format, expect;
  };
  const Case cases[] = {
      {"", "", "<stdin>: not a BVH, AMC or glTF capture"},
      {std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), "", "<stdin>: not a BVH, AMC or glTF capture"},
      {text.substr(0, text.size() / 2), "", "<stdin>:"},  // runs out of frames
      {"garbage\n", "bvh", "<stdin>:1:"},
      {"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n", "", "<stdin>:5: unexpected end of file"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"ingest", db_, "-", "--name", "x.bvh"};
    if (!c.format.empty()) args.insert(args.end(), {"--format", c.format});
    auto r = RunMotiondb(args, File("in", c.bytes));
    EXPECT_EQ(r.exit_code, 1) << c.expect;
    EXPECT_NE(r.err.find("motiondb ingest: skipped " + c.expect), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.out.find("ingested 0, duplicates 0, failed 1"), std::string::npos) << r.out;
  }
  EXPECT_EQ(ReadFile(data), before);
  EXPECT_EQ(RunMotiondb({"verify", db_}).exit_code, 0);
}

TEST_F(CliStdinTest, UsageErrors) {
  EXPECT_EQ(RunMotiondb({"ingest", db_, "-"}, bvh_).exit_code, 2);                    // no --name
  EXPECT_EQ(RunMotiondb({"ingest", db_, "-", caps_, "--name", "x"}, bvh_).exit_code, 2);  // not alone
  EXPECT_EQ(RunMotiondb({"ingest", db_, "-", "--name", "x", "--format", "fbx"}, bvh_).exit_code, 2);
  EXPECT_EQ(RunMotiondb({"ingest", db_, caps_, "--name", "x"}).exit_code, 2);         // --name without -
  EXPECT_EQ(List().size(), 0u);
}

}  // namespace
}  // namespace motiondb
