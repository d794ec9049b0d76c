// The CLI's arguments and output (issue 21 item 4), end to end through the
// binary: every out-of-range option is a usage error (exit 2) on one line
// naming the range; a frame range past the end of a capture is the same error
// for every command; names are escaped in text output and exact in JSON.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "testing/test_env.h"
#include "tools/cli_runner.h"

namespace motiondb {
namespace {

using testing::CliResult;
using testing::RunMotiondb;
using testing::TempDir;

size_t Lines(const std::string& s) { return static_cast<size_t>(std::count(s.begin(), s.end(), '\n')); }

void ExpectUsageError(const std::vector<std::string>& args, const std::string& mentions) {
  std::string shown;
  for (const std::string& a : args) shown += a + " ";
  CliResult r = RunMotiondb(args);
  EXPECT_EQ(r.exit_code, 2) << shown << "\n" << r.err;
  EXPECT_EQ(Lines(r.err), 1u) << shown << "\n" << r.err;
  EXPECT_NE(r.err.find(mentions), std::string::npos) << shown << "\n" << r.err;
}

// A database of two short synthetic captures (frames are checked against it).
class CliArgs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    caps_ = (dir_->path() / "caps").string();
    db_ = (dir_->path() / "db").string();
    ASSERT_EQ(RunMotiondb({"synth", caps_, "--count", "2", "--seed", "5"}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"init", db_}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"ingest", db_, caps_}).exit_code, 0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
  static std::string caps_, db_;
};
TempDir* CliArgs::dir_ = nullptr;
std::string CliArgs::caps_, CliArgs::db_;

TEST_F(CliArgs, NumbersOutOfRangeAreUsageErrorsNamingTheRange) {
  const std::string out = (dir_->path() / "out").string();
  struct Case { std::vector<std::string> args; std::string mentions; };
  const std::vector<Case> cases = {
      {{"query", db_, "--seq", "1", "--top", "-1"}, "--top: -1 is not a whole number in [1, 100000]"},
      {{"query", db_, "--seq", "1", "--top", "0"}, "[1, 100000]"},
      {{"query", db_, "--seq", "1", "--top", "99999999999999999999999"}, "[1, 100000]"},
      {{"query", db_, "--seq", "1", "--top", "0x10"}, "[1, 100000]"},
      {{"query", db_, "--seq", "1", "--alpha", "nan"}, "--alpha: nan is not a number in [0, 1]"},
      {{"query", db_, "--seq", "1", "--alpha", "-0.5"}, "[0, 1]"},
      {{"query", db_, "--seq", "1", "--alpha", "inf"}, "[0, 1]"},
      {{"query", db_, "--seq", "1", "--max-candidates", "-5"}, "--max-candidates"},
      {{"eval", db_, "--labels", "x.tsv", "--every", "0"}, "--every: 0 is not a whole number in [1, 1000000]"},
      {{"eval", db_, "--labels", "x.tsv", "--alpha", "2"}, "[0, 1]"},
      {{"synth", out, "--count", "0"}, "--count: 0 is not a whole number in [1, 10000000]"},
      {{"synth", out, "--count", "-1"}, "--count"},
      {{"synth", out, "--seed", "-1"}, "--seed"},
      {{"synth", out, "--fps", "nan"}, "--fps: nan is not a number in (0, 1000]"},
      {{"synth", out, "--fps", "0"}, "(0, 1000]"},
      {{"synth", out, "--noise", "-1"}, "[0, 10]"},
      {{"synth", out, "--chain-fraction", "1.5"}, "[0, 1]"},
      {{"synth", out, "--rig-scale", "0"}, "(0, 1000]"},
      {{"synth", out, "--rig", "maya"}, "--rig"},
      {{"synth", out, "--rig", "mixed", "--rest-frames", "random"}, "--rig mixed"},
      {{"index", "build", db_, "--pattern-angle", "nan"}, "--pattern-angle: nan is not a number in (0, 180]"},
      {{"index", "build", db_, "--pattern-angle", "0"}, "(0, 180]"},
      {{"index", "build", db_, "--exact-limit", "-1"}, "--exact-limit"},
      {{"index", "build", db_, "--memory-limit", "5x"}, "--memory-limit: 5x is not a size"},
      {{"index", "build", db_, "--memory-limit", "0"}, "--memory-limit"},
      {{"render", db_, "1", "-o", out + ".svg", "--poses", "0"}, "--poses: 0 is not a whole number in [1, 64]"},
      {{"render", db_, "1", "-o", out + ".svg", "--height", "010"}, "[40, 2000]"},
      {{"serve", db_, "--port", "-1"}, "--port: -1 is not a whole number in [0, 65535]"},
      {{"serve", db_, "--threads", "0"}, "[1, 64]"},
  };
  for (const Case& c : cases) ExpectUsageError(c.args, c.mentions);
}

TEST_F(CliArgs, VariantsOptionsOutOfRangeAreUsageErrors) {
  const std::string out = (dir_->path() / "v").string();
  ExpectUsageError({"variants", caps_, out, "--per-take", "-1"}, "--per-take: -1 is not a whole number in [1, 100000]");
  ExpectUsageError({"variants", caps_, out, "--tempo-min", "nan"}, "[0.1, 10]");
  ExpectUsageError({"variants", caps_, out, "--max-trim", "0.9"}, "[0, 0.5]");
}

// One rule for --frames A:B everywhere: A < B <= the capture's frames.
TEST_F(CliArgs, AFrameRangePastTheEndIsTheSameUsageErrorEverywhere) {
  const nlohmann::json list = nlohmann::json::parse(RunMotiondb({"ls", db_, "--json"}).out);
  const std::string name = list[0]["name"];
  const uint32_t frames = list[0]["frames"];
  const std::string past = std::to_string(frames - 5) + ":" + std::to_string(frames + 1);
  const std::string file = caps_ + "/" + name;
  const std::string outside = "is outside";
  const std::string has = "which has frames 0:" + std::to_string(frames);
  for (const std::vector<std::string>& cmd : {std::vector<std::string>{"query", db_, "--seq", name, "--frames", past},
                                              {"query", db_, file, "--frames", past},
                                              {"export", db_, name, "--frames", past},
                                              {"render", db_, name, "--frames", past, "-o", file + ".svg"}}) {
    ExpectUsageError(cmd, outside);
    ExpectUsageError(cmd, has);
  }
  ExpectUsageError({"export", db_, name, "--frames", std::to_string(frames) + ":"}, outside);
  ExpectUsageError({"export", db_, name, "--frames", "9:5"}, "selects no frames");
  ExpectUsageError({"export", db_, name, "--frames", "5:5"}, "selects no frames");
  ExpectUsageError({"export", db_, name, "--frames", "-1:5"}, "whole numbers");
  ExpectUsageError({"query", db_, "--seq", name, "--frames", "a:b"}, "whole numbers");
  // The last frames, to the end, are a range like any other.
  CliResult tail = RunMotiondb({"export", db_, name, "--frames", std::to_string(frames - 3) + ":"});
  EXPECT_EQ(tail.exit_code, 0) << tail.err;
}

// A usage error CLI11 finds itself (an unknown option, a missing argument) is
// one line too, naming the subcommand.
TEST_F(CliArgs, ParseErrorsAreOneLineNamingTheCommand) {
  ExpectUsageError({"ls", db_, "--bogus"}, "motiondb ls: ");
  ExpectUsageError({"index", "build"}, "motiondb index build: ");
  ExpectUsageError({"frobnicate"}, "motiondb: ");
}

// Over --memory-limit index build says its estimate and refuses in one line,
// before it writes anything (issue 22 item 4).
TEST_F(CliArgs, IndexBuildOverItsMemoryLimitRefusesInOneLine) {
  CliResult r = RunMotiondb({"index", "build", db_, "--memory-limit", "1M"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(Lines(r.err), 2u) << r.err;  // the estimate, then the refusal
  EXPECT_NE(r.err.find("estimated peak memory"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("above the limit of 1.0 MB; nothing was written"), std::string::npos) << r.err;
  EXPECT_NE(RunMotiondb({"index", "stat", db_}).out.find("no index"), std::string::npos);
}

// Names are the user's bytes: in text output every control character is
// escaped (no escape sequence reaches the terminal, no name breaks a line);
// JSON output gives them exactly.
TEST_F(CliArgs, NamesAreEscapedInTextAndExactInJson) {
  TempDir dir;
  const std::string db = (dir.path() / "db").string();
  ASSERT_EQ(RunMotiondb({"init", db}).exit_code, 0);
  const std::string evil = "evil\x1b[2J\nname\xe2\x80\xae.bvh";  // clear screen, newline, right-to-left override
  const std::string source = nlohmann::json::parse(RunMotiondb({"ls", db_, "--json"}).out)[1]["name"];
  std::ifstream in(caps_ + "/" + source);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string bidi_joint = "Hips\xe2\x80\xae";
  text.replace(text.find("ROOT Hips"), 9, "ROOT " + bidi_joint);
  std::ofstream(dir.path() / evil, std::ios::binary) << text;
  const std::string tag = "note=\x1b]0;pwned\x07";
  CliResult r = RunMotiondb({"ingest", db, (dir.path() / evil).string(), "--tag", tag, "-v"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  const std::string shown = "evil\\x1B[2J\\x0Aname\\u{202E}.bvh";
  EXPECT_NE(r.out.find("ingested " + shown), std::string::npos) << r.out;

  for (const std::vector<std::string>& cmd : {std::vector<std::string>{"ls", db}, {"show", db, "1"}}) {
    CliResult t = RunMotiondb(cmd);
    ASSERT_EQ(t.exit_code, 0) << t.err;
    EXPECT_EQ(t.out.find('\x1b'), std::string::npos) << cmd[0];
    EXPECT_EQ(t.out.find('\x07'), std::string::npos) << cmd[0];
    EXPECT_EQ(t.out.find("\xe2\x80\xae"), std::string::npos) << cmd[0];
    EXPECT_NE(t.out.find(shown), std::string::npos) << cmd[0] << ": " << t.out;
    EXPECT_NE(t.out.find("note=\\x1B]0;pwned\\x07"), std::string::npos) << cmd[0] << ": " << t.out;
  }
  const nlohmann::json list = nlohmann::json::parse(RunMotiondb({"ls", db, "--json"}).out);
  EXPECT_EQ(list[0]["name"], evil);
  EXPECT_EQ(list[0]["tags"]["note"], "\x1b]0;pwned\x07");
  const nlohmann::json show = nlohmann::json::parse(RunMotiondb({"show", db, "1", "--json"}).out);
  EXPECT_EQ(show["joint_names"][0], bidi_joint);

  CliResult sk = RunMotiondb({"skeleton", (dir.path() / evil).string()});
  ASSERT_EQ(sk.exit_code, 0) << sk.err;
  EXPECT_NE(sk.out.find("Hips\\u{202E}"), std::string::npos) << sk.out;
  EXPECT_EQ(sk.out.find("\xe2\x80\xae"), std::string::npos);

  // Errors naming such a name stay one line.
  CliResult missing = RunMotiondb({"show", db, "no\nsuch\x1b[0m"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(Lines(missing.err), 1u) << missing.err;
  EXPECT_EQ(missing.err.find('\x1b'), std::string::npos);
  std::ofstream(dir.path() / "bad\nfile.bvh") << "HIERARCHY\nROOT Hips\n{\n";
  CliResult bad = RunMotiondb({"ingest", db, (dir.path() / "bad\nfile.bvh").string()});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(Lines(bad.err), 1u) << bad.err;
}

// A hierarchy line of another exporter's dialect is skipped with a warning
// naming its line; the capture is ingested.
TEST_F(CliArgs, IngestPrintsTheLinesAReaderSkipped) {
  TempDir dir;
  const std::string db = (dir.path() / "db").string();
  ASSERT_EQ(RunMotiondb({"init", db}).exit_code, 0);
  const std::string name = nlohmann::json::parse(RunMotiondb({"ls", db_, "--json"}).out)[0]["name"];
  std::ifstream in(caps_ + "/" + name);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.insert(text.find("\tCHANNELS"), "\tJOINT_ORIENT 0 90 0\n");
  const std::string file = (dir.path() / "dialect.bvh").string();
  std::ofstream(file) << text;
  CliResult r = RunMotiondb({"ingest", db, file});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("motiondb ingest: warning: " + file + ":5: unknown keyword 'JOINT_ORIENT' in joint 'Hips'"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("ingested 1,"), std::string::npos) << r.out;
  CliResult sk = RunMotiondb({"skeleton", file});
  EXPECT_EQ(sk.exit_code, 0);
  EXPECT_NE(sk.err.find("motiondb skeleton: warning: " + file + ":5:"), std::string::npos) << sk.err;
}

// Captures on other rigs ingest as the performer's do (--rig mixed: every
// convention, rest frames rotated in most of them).
TEST_F(CliArgs, SynthOnMixedRigsIngests) {
  TempDir dir;
  const std::string caps = (dir.path() / "caps").string(), db = (dir.path() / "db").string();
  ASSERT_EQ(RunMotiondb({"synth", caps, "--count", "8", "--rig", "mixed", "--seed", "9"}).exit_code, 0);
  ASSERT_EQ(RunMotiondb({"init", db}).exit_code, 0);
  CliResult r = RunMotiondb({"ingest", db, caps});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ingested 8, duplicates 0, failed 0"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace motiondb
