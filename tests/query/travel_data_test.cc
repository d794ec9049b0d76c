// The travel signature (travel.h) of real captures in ../shared/data/bandai,
// through the importer, the body model and the coarse features that
// re-ranking reads: walks and runs of every style fall on their side of the
// gait, turning walks turn their way, backward and sideways walks go theirs,
// and the standing takes (raising and waving a hand) neither step nor travel.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "engine/body/body_map.h"
#include "engine/features/features.h"
#include "engine/io/import.h"
#include "engine/features/travel.h"
#include "testing/test_env.h"

namespace motiondb::features {
namespace {

// The travel of every take of `dataset`, by content (from the file name:
// dataset-N_CONTENT_STYLE_TAKE.bvh).
std::map<std::string, std::vector<TravelSignature>> TravelByContent(const std::string& dataset) {
  std::map<std::string, std::vector<TravelSignature>> out;
  for (const auto& path : testing::FilesUnder(testing::DataDir() / "bandai" / dataset, {".bvh"})) {
    const std::string name = path.stem().string();
    const size_t first = name.find('_'), second = name.find('_', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    Motion motion;
    Status s = io::ImportFile(path, {}, &motion);
    EXPECT_TRUE(s.ok()) << s.ToString();
    body::BodyMap map;
    if (s.ok()) s = body::MapSkeleton(motion.skeleton, nullptr, &map);
    features::SequenceFeatures f;
    if (s.ok()) s = features::ComputeFeatures(motion, map, &f);
    EXPECT_TRUE(s.ok()) << path << ": " << s.ToString();
    if (!s.ok()) continue;
    const features::SequenceFeatures coarse = features::Coarsen(f);
    out[name.substr(first + 1, second - first - 1)].push_back(TravelOf(coarse, 0, coarse.frames));
  }
  return out;
}

float DirectionDegrees(const TravelSignature& t) { return std::atan2(t.left, t.forward) * 57.29578f; }

TEST(TravelData, BandaiDataset2WalksAndRunsOfEveryStyle) {
  MOTIONDB_REQUIRE_DATA();
  const auto by_content = TravelByContent("dataset-2");
  for (const char* c : {"walk", "walk-turn-left", "walk-turn-right", "run"}) {
    ASSERT_EQ(by_content.count(c), 1u) << c;
    ASSERT_EQ(by_content.at(c).size(), 21u) << c;  // 7 styles x 3 takes
    for (const TravelSignature& t : by_content.at(c)) {
      EXPECT_GT(t.stepping, 0.9f) << c;
      EXPECT_GT(t.moving, 0.9f) << c;
      if (std::string(c) == "run") {
        EXPECT_GT(t.gait, 0.0f) << c;
      } else {
        EXPECT_LT(t.gait, 0.0f) << c;
      }
      EXPECT_GT(t.forward, 0.95f) << c;  // all of them go forwards
    }
  }
  for (const TravelSignature& t : by_content.at("walk")) EXPECT_LT(std::abs(t.turn), 0.05f);
  for (const TravelSignature& t : by_content.at("walk-turn-left")) EXPECT_GT(t.turn, 0.08f);
  for (const TravelSignature& t : by_content.at("walk-turn-right")) EXPECT_LT(t.turn, -0.08f);
  // Standing takes: the pelvis sways and the legs shift, but nobody travels.
  for (const char* c : {"raise-up-left-hand", "raise-up-both-hands", "wave-right-hand", "wave-both-hands"}) {
    ASSERT_EQ(by_content.count(c), 1u) << c;
    for (const TravelSignature& t : by_content.at(c)) {
      EXPECT_EQ(t.stepping, 0.0f) << c;
      EXPECT_EQ(t.moving, 0.0f) << c;
    }
  }
}

TEST(TravelData, BandaiDataset1DirectionsAndGaits) {
  MOTIONDB_REQUIRE_DATA();
  const auto by_content = TravelByContent("dataset-1");
  for (const char* c : {"walk", "walk-back", "walk-left", "walk-right", "run", "dash"}) {
    ASSERT_EQ(by_content.count(c), 1u) << c;
    ASSERT_GE(by_content.at(c).size(), 15u) << c;
  }
  // Measured when written: forward walks -3..+9 degrees, backward 173-180,
  // to the left +8..+44, to the right -11..-36.
  for (const TravelSignature& t : by_content.at("walk")) EXPECT_LT(std::abs(DirectionDegrees(t)), 20.0f);
  for (const TravelSignature& t : by_content.at("walk-back")) EXPECT_GT(std::abs(DirectionDegrees(t)), 160.0f);
  for (const TravelSignature& t : by_content.at("walk-left")) EXPECT_GT(DirectionDegrees(t), 4.0f);
  for (const TravelSignature& t : by_content.at("walk-right")) EXPECT_LT(DirectionDegrees(t), -4.0f);
  // The gait is read from the pelvis's timing, which shuffling walks barely
  // show (travel.h): measured 26 of 30 walks below 0, 29 of 30 runs and
  // dashes above. The bounds leave room for one or two more of each.
  auto share = [&](const char* c, bool run) {
    int right = 0;
    for (const TravelSignature& t : by_content.at(c)) right += run ? t.gait > 0 : t.gait < 0;
    return static_cast<double>(right) / static_cast<double>(by_content.at(c).size());
  };
  EXPECT_GE(share("walk", false), 0.8);
  EXPECT_GE((share("run", true) + share("dash", true)) / 2, 0.9);
}

}  // namespace
}  // namespace motiondb::features
