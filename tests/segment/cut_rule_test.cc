// The cut rule alone, on hand-made candidates (no geometry).
#include "engine/segment/cut_rule.h"

#include <gtest/gtest.h>

namespace motiondb::segment {
namespace {

using Cuts = std::vector<uint32_t>;

void ExpectWellFormed(const Cuts& cuts, uint32_t frames, const CutLimits& limits) {
  ASSERT_FALSE(cuts.empty());
  EXPECT_EQ(cuts.front(), 0u);
  EXPECT_EQ(cuts.back(), frames);
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    ASSERT_LT(cuts[i], cuts[i + 1]);
    EXPECT_LE(cuts[i + 1] - cuts[i], limits.max_frames);
    if (frames >= limits.min_frames) {
      EXPECT_GE(cuts[i + 1] - cuts[i], limits.min_frames);
    }
  }
}

TEST(CutRule, ZeroFramesIsNoClip) { EXPECT_EQ(AssembleCuts(0, {}, {}, {5, 10, 0.5}), Cuts{0}); }

TEST(CutRule, ShortSequenceIsOneClip) {
  EXPECT_EQ(AssembleCuts(7, {3}, {{2, 1.0}}, {5, 10, 0.5}), (Cuts{0, 7}));
}

TEST(CutRule, SalientPointsWinAndKeepMinimumSpacing) {
  const CutLimits limits{5, 100, 0.5};
  // 20 and 22 compete: the more salient one wins; 40 is below the salience floor.
  const Cuts cuts = AssembleCuts(60, {}, {{20, 0.6}, {22, 0.9}, {40, 0.3}}, limits);
  EXPECT_EQ(cuts, (Cuts{0, 22, 60}));
}

TEST(CutRule, ForcedCutsComeFirst) {
  const CutLimits limits{5, 100, 0.5};
  const Cuts cuts = AssembleCuts(60, {30}, {{28, 1.0}, {45, 0.8}}, limits);
  EXPECT_EQ(cuts, (Cuts{0, 30, 45, 60}));
}

TEST(CutRule, ForcedCutsNearTheEndsAreDropped) {
  const CutLimits limits{5, 100, 0.5};
  EXPECT_EQ(AssembleCuts(60, {2, 58}, {}, limits), (Cuts{0, 60}));
}

TEST(CutRule, LongClipsSplitAtTheirBestWeakPoint) {
  const CutLimits limits{5, 40, 0.5};
  // Nothing salient, but 0.4 at 33 is the best interior point of [0, 50).
  const Cuts cuts = AssembleCuts(50, {}, {{12, 0.1}, {33, 0.4}}, limits);
  EXPECT_EQ(cuts, (Cuts{0, 33, 50}));
}

TEST(CutRule, HeldPoseSplitsEvenly) {
  const CutLimits limits{8, 60, 0.5};
  const Cuts cuts = AssembleCuts(300, {}, {}, limits);
  EXPECT_EQ(cuts, (Cuts{0, 60, 120, 180, 240, 300}));
  ExpectWellFormed(AssembleCuts(301, {}, {}, limits), 301, limits);
}

TEST(CutRule, AlwaysWellFormed) {
  const CutLimits limits{7, 60, 0.5};
  for (uint32_t frames : {14u, 15u, 61u, 119u, 121u, 500u}) {
    std::vector<KeyPoint> candidates;
    for (uint32_t f = 1; f < frames; f += 3) candidates.push_back({f, (f * 37 % 11) / 10.0});
    ExpectWellFormed(AssembleCuts(frames, {frames / 2, 3}, candidates, limits), frames, limits);
  }
}

}  // namespace
}  // namespace motiondb::segment
