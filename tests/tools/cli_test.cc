// The motiondb CLI end to end: exit statuses, error lines, and the commands
// over a database of synthetic captures.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <nlohmann/json.hpp>

#include "engine/io/import.h"
#include "testing/test_env.h"
#include "tools/cli_runner.h"

namespace motiondb {
namespace {

using testing::RunMotiondb;
using testing::TempDir;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    caps_ = (dir_.path() / "caps").string();
    db_ = (dir_.path() / "db").string();
    ASSERT_EQ(RunMotiondb({"synth", caps_, "--count", "6", "--seed", "3"}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"init", db_}).exit_code, 0);
  }
  TempDir dir_;
  std::string caps_, db_;
};

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(RunMotiondb({}).exit_code, 2);
  EXPECT_EQ(RunMotiondb({"init"}).exit_code, 2);
  EXPECT_EQ(RunMotiondb({"frobnicate"}).exit_code, 2);
  EXPECT_EQ(RunMotiondb({"ls", "x", "--bogus"}).exit_code, 2);
  EXPECT_EQ(RunMotiondb({"--help"}).exit_code, 0);
  EXPECT_EQ(RunMotiondb({"ingest", "--help"}).exit_code, 0);
}

TEST(Cli, AMissingDatabaseIsAOneLineFailure) {
  TempDir dir;
  auto r = RunMotiondb({"ls", (dir.path() / "none").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("none"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST_F(CliTest, IngestSkipsABadFileAndReportsIt) {
  std::ofstream(caps_ + "/broken.bvh") << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n";
  auto r = RunMotiondb({"ingest", db_, caps_, "--labels", caps_ + "/labels.tsv"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("broken.bvh:"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("ingested 6, duplicates 0, failed 1"), std::string::npos) << r.out;
  auto ls = RunMotiondb({"ls", db_, "--json"});
  ASSERT_EQ(ls.exit_code, 0);
  auto list = nlohmann::json::parse(ls.out);
  ASSERT_EQ(list.size(), 6u);
  EXPECT_FALSE(list[0]["tags"]["content"].get<std::string>().empty());
  // Again: everything is a duplicate now, nothing fails but the broken file.
  r = RunMotiondb({"ingest", db_, caps_});
  EXPECT_NE(r.out.find("ingested 0, duplicates 6, failed 1"), std::string::npos) << r.out;
}

TEST_F(CliTest, IngestTakesAMappingFileAndReportsItsErrors) {
  const std::string bad = (dir_.path() / "bad.map").string(), good = (dir_.path() / "good.map").string();
  std::ofstream(bad) << "# a mapping\nLeftForeArm = left_elbow_thing\n";
  auto r = RunMotiondb({"ingest", db_, caps_, "--map", bad});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.map:2:"), std::string::npos) << r.err;
  std::ofstream(good) << "LeftForeArm = left_forearm\nRightForeArm = right_forearm\n";
  r = RunMotiondb({"ingest", db_, caps_, "--map", good});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(RunMotiondb({"verify", db_}).exit_code, 0);
}

TEST_F(CliTest, NamesThatAreNotUtf8AreShownAndKept) {
  // A joint name and a file name in Latin-1, as an old rig or file system may
  // give them: JSON output must not fail on them, and export keeps the bytes.
  std::ifstream in(testing::FilesUnder(caps_, {".bvh"}).front());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  const size_t joint = text.find("JOINT ");
  ASSERT_NE(joint, std::string::npos);
  text.insert(joint + 6, "H\xfc" "fte_");
  const std::string latin1 = (dir_.path() / "H\xfc" "fte.bvh").string();
  std::ofstream(latin1, std::ios::binary) << text;
  ASSERT_EQ(RunMotiondb({"ingest", db_, latin1}).exit_code, 0);
  for (const std::vector<std::string>& cmd : {std::vector<std::string>{"ls", db_, "--json"},
                                              {"show", db_, "1", "--json"}}) {
    auto r = RunMotiondb(cmd);
    ASSERT_EQ(r.exit_code, 0) << cmd[0] << ": " << r.err;
    EXPECT_TRUE(nlohmann::json::accept(r.out)) << cmd[0];
    EXPECT_NE(r.out.find("H\xef\xbf\xbd"), std::string::npos) << cmd[0] << " shows U+FFFD";
  }
  auto dump = RunMotiondb({"dump", db_});
  ASSERT_EQ(dump.exit_code, 0) << dump.err;
  std::istringstream lines(dump.out);
  for (std::string line; std::getline(lines, line);) EXPECT_TRUE(nlohmann::json::accept(line)) << line.substr(0, 80);
  auto exported = RunMotiondb({"export", db_, "1"});
  ASSERT_EQ(exported.exit_code, 0);
  EXPECT_NE(exported.out.find("JOINT H\xfc" "fte_"), std::string::npos);
}

TEST_F(CliTest, ExportGivesBackTheIngestedValues) {
  ASSERT_EQ(RunMotiondb({"ingest", db_, caps_}).exit_code, 0);
  auto list = nlohmann::json::parse(RunMotiondb({"ls", db_, "--json"}).out);
  const std::string name = list[2]["name"];
  const std::string out = (dir_.path() / "back.bvh").string();
  ASSERT_EQ(RunMotiondb({"export", db_, name, "-o", out}).exit_code, 0);
  Motion a, b;
  ASSERT_TRUE(io::ImportFile(caps_ + "/" + name, {}, &a).ok());
  ASSERT_TRUE(io::ImportFile(out, {}, &b).ok());
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.frame_time, b.frame_time);
  // A frame range, to stdout.
  auto part = RunMotiondb({"export", db_, name, "--frames", "5:9"});
  ASSERT_EQ(part.exit_code, 0);
  Motion c;
  ASSERT_TRUE(io::ReadBvh(part.out, "stdout", {}, &c).ok());
  ASSERT_EQ(c.frame_count, 4u);
  EXPECT_TRUE(std::equal(c.values.begin(), c.values.end(), a.values.begin() + 5 * a.channel_count()));
  EXPECT_EQ(RunMotiondb({"export", db_, name, "--frames", "9:5"}).exit_code, 2);
  EXPECT_EQ(RunMotiondb({"export", db_, "nope.bvh"}).exit_code, 1);
}

TEST_F(CliTest, ShowStatVerifyDumpRemove) {
  ASSERT_EQ(RunMotiondb({"ingest", db_, caps_}).exit_code, 0);
  auto show = RunMotiondb({"show", db_, "1", "--json"});
  ASSERT_EQ(show.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(show.out)["id"], 1);
  auto stat = nlohmann::json::parse(RunMotiondb({"stat", db_, "--json"}).out);
  EXPECT_EQ(stat["sequences"], 6);
  EXPECT_GT(stat["compression_ratio"].get<double>(), 1.0);
  auto verify = RunMotiondb({"verify", db_});
  EXPECT_EQ(verify.exit_code, 0) << verify.err;
  auto dump = RunMotiondb({"dump", db_});
  ASSERT_EQ(dump.exit_code, 0);
  EXPECT_EQ(dump.out.rfind("{\"format_version\":1,\"motiondb_dump\":2}", 0), 0u) << dump.out.substr(0, 80);
  EXPECT_EQ(RunMotiondb({"rm", db_, "1"}).exit_code, 0);
  EXPECT_EQ(RunMotiondb({"rm", db_, "1"}).exit_code, 1);
  EXPECT_EQ(RunMotiondb({"verify", db_}).exit_code, 0);
}

TEST_F(CliTest, EvalSamplesQueriesAndCapsCandidates) {
  ASSERT_EQ(RunMotiondb({"ingest", db_, caps_}).exit_code, 0);
  ASSERT_EQ(RunMotiondb({"index", "build", db_}).exit_code, 0);
  // Two classes of three, alternating, over the six captures synth wrote.
  std::ifstream in(caps_ + "/labels.tsv");
  const std::string labels = (dir_.path() / "ab.tsv").string();
  std::ofstream out(labels);
  out << "file\tclass\n";
  std::string line;
  std::getline(in, line);  // header
  for (int i = 0; std::getline(in, line); ++i) out << line.substr(0, line.find('\t')) << "\t" << "ab"[i % 2] << "\n";
  out.close();
  auto queries = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"eval", db_, "--labels", labels, "--column", "class", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = RunMotiondb(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out)["overall"]["queries"].get<int>() : -1;
  };
  EXPECT_EQ(queries({}), 6);
  EXPECT_EQ(queries({"--every", "2"}), 3);
  EXPECT_EQ(queries({"--every", "4", "--max-candidates", "1"}), 2);
  EXPECT_EQ(RunMotiondb({"eval", db_, "--labels", labels, "--every", "0"}).exit_code, 2);
  EXPECT_EQ(RunMotiondb({"eval", db_, "--labels", labels, "--baseline", "dtw", "--max-candidates", "5"}).exit_code, 2);
}

// export --format glb|gltf (or by extension), ingest of what it wrote, and a
// glTF file as a query's example: it finds the capture it was exported from.
TEST_F(CliTest, GltfOutAndBackIn) {
  ASSERT_EQ(RunMotiondb({"ingest", db_, caps_}).exit_code, 0);
  auto list = nlohmann::json::parse(RunMotiondb({"ls", db_, "--json"}).out);
  const std::string name = list[3]["name"];
  const std::string gl = (dir_.path() / "gl").string();
  std::filesystem::create_directory(gl);
  ASSERT_EQ(RunMotiondb({"export", db_, name, "-o", gl + "/whole.glb"}).exit_code, 0);
  ASSERT_EQ(RunMotiondb({"export", db_, name, "--frames", "10:40", "-o", gl + "/hit.gltf"}).exit_code, 0);
  auto piped = RunMotiondb({"export", db_, name, "--format", "glb"});
  ASSERT_EQ(piped.exit_code, 0);
  EXPECT_EQ(piped.out.substr(0, 4), "glTF");
  EXPECT_EQ(RunMotiondb({"export", db_, name, "--format", "fbx"}).exit_code, 2);
  EXPECT_EQ(RunMotiondb({"export", db_, name, "--format", "glb", "--scale", "0"}).exit_code, 2);

  const std::string db2 = (dir_.path() / "db2").string();
  ASSERT_EQ(RunMotiondb({"init", db2}).exit_code, 0);
  auto in = RunMotiondb({"ingest", db2, gl});
  ASSERT_EQ(in.exit_code, 0) << in.err;
  EXPECT_NE(in.out.find("ingested 2, duplicates 0, failed 0"), std::string::npos) << in.out;
  auto back = nlohmann::json::parse(RunMotiondb({"ls", db2, "--json"}).out);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0]["name"], "hit.gltf");
  EXPECT_EQ(back[0]["format"], "gltf");
  EXPECT_EQ(back[0]["frames"], 30);
  EXPECT_EQ(back[1]["name"], "whole.glb");
  EXPECT_EQ(back[1]["frames"], list[3]["frames"]);
  EXPECT_DOUBLE_EQ(back[1]["fps"].get<double>(), list[3]["fps"].get<double>());

  ASSERT_EQ(RunMotiondb({"index", "build", db_}).exit_code, 0);
  auto q = RunMotiondb({"query", db_, gl + "/whole.glb", "--top", "1", "--json"});
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_EQ(nlohmann::json::parse(q.out)["hits"][0]["name"], name);
}

// Queries rank by the exact distance unless told to use the index alone:
// exact hits carry their distance, best first; --where keeps only matching
// tags and `ls --where` lists them. (A stored-sequence query leaves its own
// sequence out.)
TEST_F(CliTest, QueryRanksByDistanceIndexOnlyAndWhere) {
  ASSERT_EQ(RunMotiondb({"ingest", db_, caps_, "--tag", "studio=synth"}).exit_code, 0);
  ASSERT_EQ(RunMotiondb({"index", "build", db_}).exit_code, 0);
  auto query = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"query", db_, "--seq", "1", "--top", "3", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = RunMotiondb(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  };
  const nlohmann::json exact = query({});
  ASSERT_EQ(exact["hits"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const nlohmann::json& hit = exact["hits"][i];
    EXPECT_TRUE(hit.contains("distance") && !hit.contains("index_score") && hit["id"] != 1);
    if (i > 0) {
      EXPECT_LE(exact["hits"][i - 1]["distance"].get<double>(), hit["distance"].get<double>());
    }
  }
  for (const char* stage : {"index", "bound", "exact"}) EXPECT_TRUE(exact["stages"].contains(stage)) << stage;
  const nlohmann::json scored = query({"--index-scores"});
  ASSERT_EQ(scored["hits"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(scored["hits"][i]["id"], exact["hits"][i]["id"]) << "index scores changed the hits";
    EXPECT_TRUE(scored["hits"][i].contains("index_score") && scored["hits"][i]["node_scores"].contains("body"));
  }
  const nlohmann::json plain = query({"--index-only"});
  ASSERT_EQ(plain["hits"].size(), 3u);
  for (const auto& h : plain["hits"]) EXPECT_FALSE(h.contains("distance") || h["id"] == 1);
  EXPECT_EQ(query({"--where", "studio=synth"})["hits"].size(), 3u);
  EXPECT_EQ(query({"--where", "studio=elsewhere"})["hits"].size(), 0u);
  EXPECT_EQ(RunMotiondb({"query", db_, "--seq", "1", "--where", "nokey"}).exit_code, 2);
  const auto ls = RunMotiondb({"ls", db_, "--json", "--where", "studio=elsewhere"});
  EXPECT_EQ(ls.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(ls.out).size(), 0u);
}

}  // namespace
}  // namespace motiondb
