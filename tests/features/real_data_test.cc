// Features of the real captures in ../shared/data: the body frame's axes have
// the right signs on every rig there (Bandai Namco: bones along local X, Y up;
// CMU in three BVH conversions), so walking forward reads as positive forward
// speed, stepping sideways and backwards as the matching components, and
// turning left as a positive turn rate.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "engine/body/body_map.h"
#include "engine/features/features.h"
#include "engine/io/import.h"
#include "testing/test_env.h"

namespace motiondb::features {
namespace {

struct Labeled {
  std::filesystem::path path;
  std::string content;  // Bandai "content", CMU "class"
};

// Rows of a labels.tsv: `path_column` relative to `dir`, label in `label_column`.
std::vector<Labeled> ReadLabels(const std::filesystem::path& dir, int label_column) {
  std::ifstream in(dir / "labels.tsv");
  std::vector<Labeled> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, '\t');) cells.push_back(cell);
    if (static_cast<int>(cells.size()) > label_column)
      rows.push_back({dir / cells[0], cells[static_cast<size_t>(label_column)]});
  }
  return rows;
}

// Mean forward, left speed and turn rate (leg lengths or radians per step) over
// the frames where the actor travels: captures start and end standing.
struct Travel {
  double forward = 0, left = 0, turn = 0;
};

// Below 0.1 leg lengths per step (~0.2 m/s for a 0.9 m leg) the pelvis is
// swaying, not travelling: the slowest walks go 0.5 m/s.
constexpr double kTravellingSpeed = 0.1;

Travel MeanTravel(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  Motion motion;
  Status s = io::ReadBvh(text.str(), path.filename().string(), io::ImportLimits{}, &motion);
  EXPECT_TRUE(s.ok()) << s.ToString();
  body::BodyMap map;
  s = body::MapSkeleton(motion.skeleton, nullptr, &map);
  EXPECT_TRUE(s.ok()) << path << ": " << s.ToString();
  SequenceFeatures f;
  s = ComputeFeatures(motion, map, &f);
  EXPECT_TRUE(s.ok()) << path << ": " << s.ToString();
  if (!s.ok() || f.frames == 0) return {};
  const Eigen::MatrixXf torso = f.Leaf(Node::kTorso) / TermWeight(Node::kTorso);
  Travel sum;
  int moving = 0;
  for (Eigen::Index k = 0; k < torso.rows(); ++k) {
    const double forward = torso(k, kTorsoVelocityCol), left = torso(k, kTorsoVelocityCol + 1);
    if (std::hypot(forward, left) < kTravellingSpeed) continue;
    sum.forward += forward;
    sum.left += left;
    sum.turn += torso(k, kTorsoTurnCol);
    ++moving;
  }
  EXPECT_GT(moving, 0) << path;
  if (moving == 0) return {};
  return {sum.forward / moving, sum.left / moving, sum.turn / moving};
}


TEST(FeaturesRealDataTest, BandaiTravelDirections) {
  MOTIONDB_REQUIRE_DATA();
  const std::filesystem::path dir = ::motiondb::testing::DataDir() / "bandai";
  int checked = 0;
  for (const Labeled& row : ReadLabels(dir, 1)) {
    const std::string& c = row.content;
    const bool forward = c == "walk" || c == "run" || c == "dash" || c == "walk-turn-left" ||
                         c == "walk-turn-right";
    if (!forward && c != "walk-back" && c != "walk-left" && c != "walk-right") continue;
    const Travel t = MeanTravel(row.path);
    const std::string what = row.path.filename().string();
    if (forward) {
      EXPECT_GT(t.forward, std::abs(t.left)) << what;
    } else if (c == "walk-back") {
      EXPECT_GT(-t.forward, std::abs(t.left)) << what;
    } else {
      // Bandai's walk-left/right go diagonally forward, hips half-turned to the
      // path: the sideways drift has the labelled sign.
      EXPECT_GT(c == "walk-left" ? t.left : -t.left, 0.0) << what;
    }
    if (c == "walk-turn-left") {
      EXPECT_GT(t.turn, 0.05) << what;
    } else if (c == "walk-turn-right") {
      EXPECT_LT(t.turn, -0.05) << what;
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(FeaturesRealDataTest, CmuWalksGoForward) {
  MOTIONDB_REQUIRE_DATA();
  const std::filesystem::path dir = ::motiondb::testing::DataDir() / "cmu";
  int checked = 0;
  for (const Labeled& row : ReadLabels(dir, 3)) {
    if (row.content != "walk") continue;
    const Travel t = MeanTravel(row.path);
    EXPECT_GT(t.forward, std::abs(t.left)) << row.path;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(FeaturesRealDataTest, EveryCaptureGivesFiniteFeatures) {
  MOTIONDB_REQUIRE_DATA();
  for (const auto& path :
       ::motiondb::testing::FilesUnder(::motiondb::testing::DataDir() / "cmu", {".bvh"})) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    Motion motion;
    ASSERT_TRUE(io::ReadBvh(text.str(), path.string(), io::ImportLimits{}, &motion).ok());
    body::BodyMap map;
    ASSERT_TRUE(body::MapSkeleton(motion.skeleton, nullptr, &map).ok()) << path;
    SequenceFeatures f;
    ASSERT_TRUE(ComputeFeatures(motion, map, &f).ok()) << path;
    EXPECT_TRUE(f.Node(Node::kBody).allFinite()) << path;
    // The last analysis frame is within one analysis period of the end.
    EXPECT_LT(motion.frame_count - 1 - f.SourceFrame(f.frames - 1), f.source_fps / f.fps) << path;
  }
}

}  // namespace
}  // namespace motiondb::features
