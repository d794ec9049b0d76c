// The CLI's pictures end to end: render, query --render, segments --plot and
// eval --plot write what they say, and refuse bad requests with one line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "testing/test_env.h"
#include "tools/cli_runner.h"

namespace motiondb {
namespace {

using testing::RunMotiondb;

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class RenderCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    const std::string caps = (dir_->path() / "caps").string();
    db_ = (dir_->path() / "db").string();
    ASSERT_EQ(RunMotiondb({"synth", caps, "--count", "8", "--seed", "5"}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"init", db_}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"ingest", db_, caps, "--labels", caps + "/labels.tsv"}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"index", "build", db_}).exit_code, 0);
    // Two classes of four (every other capture), so every query has relevant items.
    std::ifstream in(caps + "/labels.tsv");
    std::ofstream out(labels_ = (dir_->path() / "two_classes.tsv").string());
    std::string line;
    std::getline(in, line);
    out << "file\tcontent\n";
    for (int i = 0; std::getline(in, line); ++i) out << line.substr(0, line.find('\t')) << (i % 2 ? "\todd\n" : "\teven\n");
  }
  static void TearDownTestSuite() { delete dir_; }
  std::string Out(const std::string& name) { return (dir_->path() / name).string(); }
  static testing::TempDir* dir_;
  static std::string db_, labels_;
};
testing::TempDir* RenderCliTest::dir_ = nullptr;
std::string RenderCliTest::db_, RenderCliTest::labels_;

TEST_F(RenderCliTest, RenderWritesEachFormat) {
  auto r = RunMotiondb({"render", db_, "1", "--frames", "0:40", "--poses", "4", "-o", Out("r.svg")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = Read(Out("r.svg"));
  EXPECT_EQ(Count(svg, "<g class=\"pose\""), 4u);
  EXPECT_NE(svg.find("frames [0, 40)"), std::string::npos);
  EXPECT_NE(svg.find(">frame 39<"), std::string::npos);
  r = RunMotiondb({"render", db_, "2", "--node", "left_arm_chain", "-o", Out("r.png")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Read(Out("r.png")).substr(1, 3), "PNG");
  r = RunMotiondb({"render", db_, "2", "--frames", "0:30", "-o", Out("r.gif")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Read(Out("r.gif")).substr(0, 6), "GIF89a");
}

TEST_F(RenderCliTest, RenderRefusesBadRequests) {
  auto r = RunMotiondb({"render", db_, "1", "-o", Out("x.jpg")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("x.jpg"), std::string::npos);
  EXPECT_EQ(RunMotiondb({"render", db_, "1", "--node", "tail", "-o", Out("x.svg")}).exit_code, 2);
  r = RunMotiondb({"render", db_, "nope", "-o", Out("x.svg")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(Count(r.err, "\n"), 1u) << r.err;
  // A range past the end is a usage error, as for query and export (cli_args.h).
  r = RunMotiondb({"render", db_, "1", "--frames", "100000:", "-o", Out("x.svg")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("which has frames 0:"), std::string::npos) << r.err;
  r = RunMotiondb({"render", db_, "1", "-o", Out("no/such/dir/x.svg")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no/such/dir/x.svg"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(Out("x.svg")));
}

TEST_F(RenderCliTest, QueryRenderDrawsTheExampleAndEveryHit) {
  auto r = RunMotiondb({"query", db_, "--seq", "3", "--top", "3", "--render", Out("q.svg")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = Read(Out("q.svg"));
  EXPECT_EQ(Count(svg, "<g class=\"row example\""), 1u);
  EXPECT_EQ(Count(svg, "<g class=\"row\""), 3u);
  EXPECT_NE(svg.find(">example  "), std::string::npos);
  EXPECT_NE(svg.find(">#3  "), std::string::npos);
  EXPECT_NE(svg.find("score "), std::string::npos);
  // A file as the example, and a part highlighted.
  std::string file;
  for (const auto& e : std::filesystem::directory_iterator(dir_->path() / "caps"))
    if (e.path().extension() == ".bvh") file = e.path().string();
  r = RunMotiondb({"query", db_, file, "--frames", "10:70", "--node", "left_leg_chain", "--top", "2", "--render",
                   Out("q.png")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Read(Out("q.png")).substr(1, 3), "PNG");
  EXPECT_EQ(RunMotiondb({"query", db_, "--seq", "3", "--render", Out("q.bmp")}).exit_code, 2);
}

TEST_F(RenderCliTest, SegmentsPlotDrawsTheCurveWithItsCuts) {
  auto r = RunMotiondb({"segments", db_, "2", "--node", "left_arm", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const size_t segments = Count(r.out, "\"pattern\"");
  r = RunMotiondb({"segments", db_, "2", "--node", "left_arm", "--plot", Out("s.svg")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = Read(Out("s.svg"));
  EXPECT_EQ(Count(svg, "<circle class=\"cut\""), segments);
  EXPECT_EQ(Count(svg, "class=\"band\""), segments);
  EXPECT_EQ(RunMotiondb({"segments", db_, "2", "--plot", Out("s2.svg")}).exit_code, 2);  // which node?
}

TEST_F(RenderCliTest, EvalPlotDrawsEveryClass) {
  auto r = RunMotiondb({"eval", db_, "--labels", labels_, "--plot", Out("e.svg"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = Read(Out("e.svg"));
  EXPECT_EQ(Count(svg, "class=\"bar\""), Count(r.out, "\"p_at_1\"") - 1);  // classes, not "overall"
  EXPECT_EQ(Count(svg, "class=\"pr-point\""), 11u);
  EXPECT_EQ(RunMotiondb({"eval", db_, "--labels", labels_, "--plot", Out("e.gif")}).exit_code, 2);
}

}  // namespace
}  // namespace motiondb
