// The travel of a stretch (features/travel.h) and its group of the exact
// stage's distance (query/motion_distance.h), on features built in code: a pendulum walk and a spring run that differ only in when the pelvis
// is high, walking backwards and sideways, turning, standing still, short and
// partial stretches.
#include "engine/features/travel.h"
#include "engine/query/motion_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

namespace motiondb::query {
namespace {

using features::TravelSignature;

using features::SequenceFeatures;
using features::TravelOf;
using features::TermWeight;

constexpr float kTwoPi = 6.2831853f;

enum class Bounce { kHighWithLegsTogether, kHighWithLegsApart, kLevel };

// `frames` coarse frames of stepping with a stride of `stride` frames: each
// leg (thigh and shin alike) swings forward and back by `swing` radians in
// antiphase, the pelvis travels at `speed` leg lengths per step in direction
// `heading` (radians, 0 = forward, + = to the left) while turning at `turn`
// radians per step, and its height bobs twice per stride, highest when the
// legs pass each other (a walk's pendulum), when they are furthest apart (a
// run's spring), or never.
SequenceFeatures Stepping(uint32_t frames, float stride, float swing, float speed, Bounce bounce,
                          float bob = 0.03f, float heading = 0.0f, float turn = 0.0f) {
  SequenceFeatures f;
  f.frames = frames;
  f.fps = features::kCoarseFps;
  f.source_fps = features::kAnalysisFps;
  f.source_frames = frames * features::kCoarseStep;
  for (int l = 0; l < kLeafCount; ++l)
    f.leaf[static_cast<size_t>(l)] = Eigen::MatrixXf::Zero(frames, features::kLeafDims[static_cast<size_t>(l)]);
  auto set_leg = [&](Node leg, Node foot, uint32_t i, float angle) {
    const Eigen::RowVector3f down_forward(std::sin(angle), 0.0f, -std::cos(angle));
    f.leaf[static_cast<size_t>(static_cast<int>(leg) - kFirstLeaf)].row(i).head<3>() = TermWeight(leg) * down_forward;
    f.leaf[static_cast<size_t>(static_cast<int>(foot) - kFirstLeaf)].row(i).head<3>() = TermWeight(foot) * down_forward;
  };
  const float torso_weight = TermWeight(Node::kTorso);
  for (uint32_t i = 0; i < frames; ++i) {
    const float phase = kTwoPi * static_cast<float>(i) / stride;
    set_leg(Node::kLeftLeg, Node::kLeftFoot, i, swing * std::sin(phase));
    set_leg(Node::kRightLeg, Node::kRightFoot, i, -swing * std::sin(phase));
    const float legs_together = std::cos(2 * phase);  // +1 as the legs pass, -1 spread
    float height = 0.9f;
    if (bounce == Bounce::kHighWithLegsTogether) height += bob * legs_together;
    if (bounce == Bounce::kHighWithLegsApart) height -= bob * legs_together;
    Eigen::MatrixXf& torso = f.leaf[static_cast<size_t>(static_cast<int>(Node::kTorso) - kFirstLeaf)];
    torso(i, features::kTorsoVelocityCol) = torso_weight * speed * std::cos(heading);
    torso(i, features::kTorsoVelocityCol + 1) = torso_weight * speed * std::sin(heading);
    torso(i, features::kTorsoTurnCol) = torso_weight * turn;
    torso(i, features::kTorsoHeightCol) = torso_weight * height;
  }
  return f;
}

SequenceFeatures Walking(uint32_t frames = 60) {
  return Stepping(frames, 11.0f, 0.45f, 0.8f, Bounce::kHighWithLegsTogether);
}
SequenceFeatures Running(uint32_t frames = 60) { return Stepping(frames, 7.0f, 0.6f, 1.6f, Bounce::kHighWithLegsApart); }

TravelSignature Whole(const SequenceFeatures& f) { return TravelOf(f, 0, f.frames); }

// The alignment term of a query's 20th hit on bandai is 0.2-0.45 (saturated
// at 0.5, motion_distance.h): a difference of travel must weigh at least like that.
constexpr float kClearlyDifferent = 0.4f;
// Two stretches whose travel agrees.
constexpr float kAlike = 0.01f;

TEST(TravelTest, APendulumIsAWalkAndASpringIsARun) {
  const TravelSignature walk = Whole(Walking());
  const TravelSignature run = Whole(Running());
  EXPECT_LT(walk.gait, -0.9f);
  EXPECT_GT(run.gait, 0.9f);
  EXPECT_FLOAT_EQ(walk.stepping, 1.0f);
  EXPECT_FLOAT_EQ(run.stepping, 1.0f);
  EXPECT_GT(TravelDistance(walk, run), kClearlyDifferent);
  EXPECT_FLOAT_EQ(TravelDistance(walk, run), TravelDistance(run, walk));
  EXPECT_EQ(TravelDistance(walk, walk), 0.0f);
}

TEST(TravelTest, SpeedStrideAndBounceDoNotChangeTheGait) {
  // A slow, short-stepping run with a small bounce (an elderly actor's) is still
  // a run, and a fast, long-striding walk still a walk.
  const TravelSignature slow_run = Whole(Stepping(80, 10.0f, 0.3f, 0.5f, Bounce::kHighWithLegsApart, 0.01f));
  const TravelSignature brisk_walk = Whole(Stepping(50, 9.0f, 0.6f, 1.2f, Bounce::kHighWithLegsTogether, 0.05f));
  EXPECT_LT(TravelDistance(Whole(Running()), slow_run), kAlike);
  EXPECT_LT(TravelDistance(Whole(Walking()), brisk_walk), kAlike);
  EXPECT_GT(TravelDistance(slow_run, brisk_walk), kClearlyDifferent);
}

TEST(TravelTest, WalkingBackwardsOrSidewaysIsAnotherWay) {
  const float back = 3.14159265f, left = 0.5f;  // half a radian: ~30 degrees to the left
  const TravelSignature forward = Whole(Walking());
  const TravelSignature backward = Whole(Stepping(60, 11.0f, 0.45f, 0.8f, Bounce::kHighWithLegsTogether, 0.03f, back));
  const TravelSignature leftward = Whole(Stepping(60, 11.0f, 0.45f, 0.8f, Bounce::kHighWithLegsTogether, 0.03f, left));
  EXPECT_NEAR(backward.forward, -1.0f, 1e-5f);
  EXPECT_GT(leftward.left, 0.4f);
  EXPECT_GT(TravelDistance(forward, leftward), kClearlyDifferent);
  EXPECT_GT(TravelDistance(forward, backward), TravelDistance(forward, leftward));
  // The same direction at another speed is the same way.
  const TravelSignature slower_leftward =
      Whole(Stepping(60, 13.0f, 0.3f, 0.5f, Bounce::kHighWithLegsTogether, 0.03f, left));
  EXPECT_LT(TravelDistance(leftward, slower_leftward), kAlike);
}

TEST(TravelTest, TurningLeftRightOrNotAreDifferent) {
  auto turning = [](float rate) {
    return Whole(Stepping(60, 11.0f, 0.45f, 0.8f, Bounce::kHighWithLegsTogether, 0.03f, 0.0f, rate));
  };
  const TravelSignature straight = turning(0.0f), left = turning(0.3f), right = turning(-0.3f);
  EXPECT_FLOAT_EQ(left.turn, 0.3f);
  EXPECT_GT(TravelDistance(straight, left), kClearlyDifferent);
  EXPECT_FLOAT_EQ(TravelDistance(straight, left), TravelDistance(straight, right));
  EXPECT_GT(TravelDistance(left, right), TravelDistance(straight, left));
  EXPECT_LT(TravelDistance(left, turning(0.32f)), kAlike);
}

TEST(TravelTest, StandingStillOrNotSteppingHasNoGaitOrDirection) {
  // In place: the legs swing and the pelvis bobs, but nobody travels (a kick, a squat).
  const TravelSignature in_place = Whole(Stepping(60, 11.0f, 0.45f, 0.0f, Bounce::kHighWithLegsApart));
  EXPECT_FLOAT_EQ(in_place.stepping, 0.0f);
  EXPECT_FLOAT_EQ(in_place.moving, 0.0f);
  const TravelSignature still = Whole(Stepping(60, 11.0f, 0.0f, 0.0f, Bounce::kLevel));
  EXPECT_FLOAT_EQ(TravelDistance(in_place, still), 0.0f);
  // Travelling against standing is a difference of its own, the same for a
  // walk, a run or a walk backwards: their gaits are as far from none, and
  // their directions as far from no travel.
  const float against_walk = TravelDistance(in_place, Whole(Walking()));
  EXPECT_GT(against_walk, kClearlyDifferent);
  EXPECT_NEAR(TravelDistance(in_place, Whole(Running())), against_walk, 0.01f);
  const float against_level_backwards =
      TravelDistance(in_place, Whole(Stepping(60, 11.0f, 0.45f, 0.8f, Bounce::kLevel, 0.0f, 3.0f)));
  EXPECT_NEAR(against_level_backwards, against_walk, query::kDistanceWeights.gait * 0.25f + 0.01f);
  // Gliding: travelling without striding has a direction but no gait, so a
  // run against a glide pays for the gait alone.
  const TravelSignature glide = Whole(Stepping(60, 11.0f, 0.0f, 1.0f, Bounce::kHighWithLegsApart));
  EXPECT_FLOAT_EQ(glide.stepping, 0.0f);
  EXPECT_FLOAT_EQ(glide.moving, 1.0f);
  EXPECT_NEAR(TravelDistance(Whole(Running()), glide), query::kDistanceWeights.gait * 0.25f, 0.02f);
  // Level: the pelvis never moves up or down, so there is no timing to read,
  // and a walk costs less against it than against a run.
  const TravelSignature level = Whole(Stepping(60, 11.0f, 0.45f, 0.8f, Bounce::kLevel));
  EXPECT_FLOAT_EQ(level.gait, 0.0f);
  EXPECT_LT(TravelDistance(level, Whole(Walking())), 0.5f * TravelDistance(Whole(Running()), Whole(Walking())));
}

TEST(TravelTest, SlowTravelRampsTheTermIn) {
  const TravelSignature crawl = Whole(Stepping(60, 11.0f, 0.45f, 0.05f, Bounce::kHighWithLegsTogether));
  const TravelSignature shuffle = Whole(Stepping(60, 11.0f, 0.45f, 0.2f, Bounce::kHighWithLegsTogether));
  EXPECT_FLOAT_EQ(crawl.stepping, 0.0f);
  EXPECT_FLOAT_EQ(crawl.moving, 0.0f);
  EXPECT_GT(shuffle.stepping, 0.0f);
  EXPECT_LT(shuffle.stepping, 1.0f);
  EXPECT_NEAR(shuffle.moving, shuffle.stepping, 1e-5f);  // full strides: speed alone ramps both
}

TEST(TravelTest, ReadsOnlyTheStretchAndNeedsThreeFrames) {
  // A walk that becomes a run: each half reads as its own gait.
  SequenceFeatures f = Walking(60);
  const SequenceFeatures run = Running(60);
  for (size_t l = 0; l < f.leaf.size(); ++l) {
    Eigen::MatrixXf both(120, f.leaf[l].cols());
    both << f.leaf[l], run.leaf[l];
    f.leaf[l] = both;
  }
  f.frames = 120;
  EXPECT_LT(TravelOf(f, 0, 60).gait, -0.9f);
  EXPECT_GT(TravelOf(f, 60, 120).gait, 0.9f);
  EXPECT_GT(TravelOf(f, 60, 500).gait, 0.9f);  // clamped to the sequence
  for (const auto& [begin, end] : {std::pair{10u, 12u}, {130u, 140u}, {50u, 40u}}) {
    const TravelSignature t = TravelOf(f, begin, end);
    EXPECT_FLOAT_EQ(t.stepping, 0.0f) << begin << ":" << end;
    EXPECT_FLOAT_EQ(t.moving, 0.0f);
    EXPECT_FLOAT_EQ(t.turn, 0.0f);
  }
}

}  // namespace
}  // namespace motiondb::query
