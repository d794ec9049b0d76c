// SegmentSequence: the edge cases of its contract, and the cut rule on synthetic
// feature sequences with known transitions and known cycle phase.
#include "engine/segment/segment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "segment/synthetic_motion.h"

namespace motiondb::segment {
namespace {


// A boundary counts as found when a cut lies within 0.3 s of it: about a
// quarter of a gait cycle, and the 0.2 s cross-fade of the synthetic data
// leaves the "true" frame uncertain by half of that anyway.
constexpr double kToleranceSeconds = 0.3;
constexpr double kFps = 30;

void ExpectWellFormed(const std::vector<uint32_t>& cuts, uint32_t frames, const SegmentOptions& o) {
  ASSERT_FALSE(cuts.empty());
  EXPECT_EQ(cuts.front(), 0u);
  EXPECT_EQ(cuts.back(), frames);
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    ASSERT_LT(cuts[i], cuts[i + 1]);
    EXPECT_LE(cuts[i + 1] - cuts[i], std::lround(o.max_clip_seconds * o.fps));
    if (frames >= 2 * o.min_clip_seconds * o.fps) {
      EXPECT_GE(cuts[i + 1] - cuts[i], std::lround(o.min_clip_seconds * o.fps));
    }
  }
}

bool Near(const std::vector<uint32_t>& frames, uint32_t target, double tolerance_frames) {
  return std::any_of(frames.begin(), frames.end(), [&](uint32_t f) {
    return std::abs(static_cast<double>(f) - target) <= tolerance_frames;
  });
}

TEST(Segment, RejectsBadOptions) {
  std::vector<uint32_t> cuts;
  SegmentOptions o;
  o.max_clip_seconds = 0.4;  // < 2 * min
  EXPECT_TRUE(SegmentSequence(Eigen::MatrixXf::Zero(10, 3), o, &cuts).IsInvalidArgument());
  o = {};
  o.fps = 0;
  EXPECT_TRUE(SegmentSequence(Eigen::MatrixXf::Zero(10, 3), o, &cuts).IsInvalidArgument());
  o = {};
  o.landmarks = 3;
  EXPECT_TRUE(SegmentSequence(Eigen::MatrixXf::Zero(10, 3), o, &cuts).IsInvalidArgument());
  Eigen::MatrixXf bad = Eigen::MatrixXf::Zero(100, 3);
  bad(50, 1) = INFINITY;
  EXPECT_TRUE(SegmentSequence(bad, {}, &cuts).IsInvalidArgument());
}

TEST(Segment, TrivialSequences) {
  std::vector<uint32_t> cuts;
  ASSERT_TRUE(SegmentSequence(Eigen::MatrixXf(0, 6), {}, &cuts).ok());
  EXPECT_EQ(cuts, std::vector<uint32_t>{0});
  ASSERT_TRUE(SegmentSequence(Eigen::MatrixXf::Ones(1, 6), {}, &cuts).ok());
  EXPECT_EQ(cuts, (std::vector<uint32_t>{0, 1}));
  ASSERT_TRUE(SegmentSequence(Eigen::MatrixXf::Random(5, 6), {}, &cuts).ok());
  EXPECT_EQ(cuts, (std::vector<uint32_t>{0, 5}));
}

TEST(Segment, ConstantSequenceSplitsAtMaxLength) {
  SegmentOptions o;
  for (uint32_t n : {300u, 900u}) {  // full and landmark ISOMAP
    SegmentAnalysis a;
    ASSERT_TRUE(AnalyzeSequence(Eigen::MatrixXf::Constant(n, 6, 0.5f), o, &a).ok());
    ExpectWellFormed(a.cuts, n, o);
    EXPECT_EQ(a.cuts.size(), n / 60 + 1);
    EXPECT_TRUE(a.embedding.allFinite());
    EXPECT_TRUE(std::all_of(a.speed.begin(), a.speed.end(), [](double s) { return s == 0; }));
  }
}

TEST(Segment, Deterministic) {
  const auto seq = testing::Synthesize({testing::Walk(6), testing::Run(6), testing::Walk(6)}, kFps, 11);
  std::vector<uint32_t> a, b;
  ASSERT_TRUE(SegmentSequence(seq.frames, {}, &a).ok());
  ASSERT_TRUE(SegmentSequence(seq.frames, {}, &b).ok());
  EXPECT_EQ(a, b);
}

// Transition detection on random regime sequences (walk/run/jump, 4-8 s each,
// +-15% tempo and range per take), both full and landmark ISOMAP lengths.
TEST(Segment, FindsTransitionsBetweenMotionTypes) {
  const SegmentOptions o;
  const double tolerance = kToleranceSeconds * kFps;
  int truths = 0, found = 0, detections = 0, correct = 0, cut_hits = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> seconds(4, 8);
    std::vector<testing::Regime> regimes;
    int previous = -1;
    const int count = 2 + static_cast<int>(seed % 3);
    for (int r = 0; r < count; ++r) {
      int kind = static_cast<int>(rng() % 3);
      if (kind == previous) kind = (kind + 1) % 3;
      previous = kind;
      const double s = seconds(rng);
      regimes.push_back(kind == 0 ? testing::Walk(s) : kind == 1 ? testing::Run(s) : testing::Jump(s));
    }
    const auto seq = testing::Synthesize(regimes, kFps, seed, 0.15);
    SegmentAnalysis a;
    ASSERT_TRUE(AnalyzeSequence(seq.frames, o, &a).ok());
    ExpectWellFormed(a.cuts, static_cast<uint32_t>(seq.frames.rows()), o);
    for (uint32_t t : seq.transitions) {
      ++truths;
      found += Near(a.transitions, t, tolerance);
      cut_hits += Near(a.cuts, t, tolerance);
    }
    for (uint32_t d : a.transitions) {
      ++detections;
      correct += Near(seq.transitions, d, tolerance);
    }
  }
  const double recall = static_cast<double>(found) / truths;
  const double precision = detections ? static_cast<double>(correct) / detections : 1.0;
  std::printf("[ transitions ] %d true, %d detected: precision %.3f recall %.3f; "
              "a cut within %.1f s of %d/%d\n",
              truths, detections, precision, recall, kToleranceSeconds, cut_hits, truths);
  EXPECT_GE(recall, 0.9);
  EXPECT_GE(precision, 0.9);
  EXPECT_EQ(cut_hits, truths);
}

// Phase consistency: the fraction of a regime's cuts that fall within +-0.1
// cycle of the best two phases, and cuts per cycle.
void ExpectConsistentPhase(const testing::Regime& regime, uint64_t seed) {
  const auto seq = testing::Synthesize({regime}, kFps, seed);
  std::vector<uint32_t> cuts;
  ASSERT_TRUE(SegmentSequence(seq.frames, {}, &cuts).ok());
  std::vector<double> phases;
  for (size_t i = 1; i + 1 < cuts.size(); ++i) {
    const double c = seq.cycle[cuts[i]];
    phases.push_back(c - std::floor(c));
  }
  ASSERT_FALSE(phases.empty());
  auto circular = [](double a, double b) { double d = std::abs(a - b); return std::min(d, 1 - d); };
  size_t best = 0;
  for (double c1 : phases) {
    for (double c2 : phases) {
      size_t covered = 0;
      for (double p : phases) covered += circular(p, c1) <= 0.1 || circular(p, c2) <= 0.1;
      best = std::max(best, covered);
    }
  }
  const double cycles = seq.cycle.back();
  const double per_cycle = phases.size() / cycles;
  const double consistent = static_cast<double>(best) / phases.size();
  std::printf("[ phase ] %.2f Hz: %zu cuts over %.1f cycles (%.2f per cycle), %.0f%% at 2 phases\n",
              regime.frequency_hz, phases.size(), cycles, per_cycle, 100 * consistent);
  EXPECT_GE(per_cycle, 0.8);
  EXPECT_LE(per_cycle, 2.2);
  EXPECT_GE(consistent, 0.9);
}

TEST(Segment, CutsWalkingAtConsistentPhase) { ExpectConsistentPhase(testing::Walk(12), 3); }
TEST(Segment, CutsRunningAtConsistentPhase) { ExpectConsistentPhase(testing::Run(12), 4); }
TEST(Segment, CutsRepeatedJumpsAtConsistentPhase) { ExpectConsistentPhase(testing::Jump(15), 5); }
// 25 s = 750 frames: above landmark_threshold, so this runs landmark ISOMAP.
TEST(Segment, CutsLongRunsAtConsistentPhase) { ExpectConsistentPhase(testing::Run(25), 6); }

}  // namespace
}  // namespace motiondb::segment
