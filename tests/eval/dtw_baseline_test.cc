// The DTW baseline on motions built in code: a sequence is at distance 0 from
// itself and (up to float rounding) from copies moved, turned, resized or
// rigged differently; a time-warped copy is nearer than another motion; node
// subsets and root motion see what they should; and the leave-one-out k-NN
// over a small synthetic database finds the right class.
#include "engine/eval/dtw_baseline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/eval/evaluate.h"
#include "features/humanoid_rig.h"
#include "testing/test_env.h"
#include "tools/synth/synth.h"

namespace motiondb::eval {
namespace {

IngestOptions Named(const std::string& name) {
  IngestOptions o;
  o.name = name;
  return o;
}

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using features::testing::CanonicalPose;
using features::testing::Humanoid;
using features::testing::MakeHumanoid;
using features::testing::MakeMotion;
using features::testing::RigStyle;
using features::testing::TransformPose;
using features::testing::WalkPose;

constexpr double kPi = std::numbers::pi;
// Channels are float32 (7 digits); a feature moved by rounding differs by
// ~1e-6 leg lengths, so a DTW cost over ~50 frames x 51 columns of such
// differences stays far below this, while different motions cost >= 1.
constexpr float kRoundingCost = 1e-4f;

Quaterniond Rz(double degrees) { return Quaterniond(AngleAxisd(degrees * kPi / 180, Vector3d::UnitZ())); }
Quaterniond AboutY(double degrees) { return Quaterniond(AngleAxisd(degrees * kPi / 180, Vector3d::UnitY())); }

CanonicalPose Walk(double t) { return WalkPose(t, 110, 0.4, 0.3); }

// Standing (the walk's first pose, frozen) and waving the left arm overhead at 2 Hz.
CanonicalPose LeftWave(double t) {
  CanonicalPose p = WalkPose(0, 0, 0);
  p.local[features::testing::kLShoulder] = Rz(60 + 30 * std::sin(2 * kPi * 2 * t));
  return p;
}

// The walk with the right arm held out sideways: the left arm moves as in Walk.
CanonicalPose WalkRightArmOut(double t) {
  CanonicalPose p = Walk(t);
  p.local[features::testing::kRShoulder] = Rz(0);
  return p;
}

Eigen::MatrixXf Features(const Humanoid& rig, const Motion& m, const BaselineOptions& o = {}) {
  Eigen::MatrixXf f;
  const Status s = BaselineFeatures(m, rig.map, o, &f);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return f;
}

float Distance(const Humanoid& rig_a, const Motion& a, const Humanoid& rig_b, const Motion& b,
               const BaselineOptions& o = {}) {
  return BaselineDistance(Features(rig_a, a, o), Features(rig_b, b, o), o);
}

TEST(DtwBaseline, ShapeAndPoints) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const Eigen::MatrixXf f = Features(rig, MakeMotion(rig, 30, 3, Walk));
  EXPECT_EQ(f.rows(), 31);  // 3 s at 10 fps, both ends included
  // Chest, neck, head, 4 points per arm, 3 per leg.
  EXPECT_EQ(BaselinePoints(Node::kBody).size(), 17u);
  EXPECT_EQ(f.cols(), 51);
  EXPECT_EQ(BaselineColumns({.node = Node::kLeftArmChain}), 12);
  EXPECT_EQ(BaselineColumns({.root_motion = true}), 51 + kRootMotionColumns);
  // The pelvis is the origin: the hips sit half a hip width to the side, in leg lengths.
  const float hip_left = f(0, 3 * 11 + 1);  // left hip: 12th point, "left" column
  EXPECT_NEAR(hip_left, 9.0 / 84.0, 0.02);
}

TEST(DtwBaseline, DistanceToItselfIsZero) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const Motion m = MakeMotion(rig, 30, 3, Walk);
  EXPECT_EQ(Distance(rig, m, rig, m), 0.0f);
  EXPECT_EQ(Distance(rig, m, rig, m, {.root_motion = true}), 0.0f);
}

TEST(DtwBaseline, PositionHeadingScaleAndRigDoNotMatter) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const Motion base = MakeMotion(rig, 30, 3, Walk);
  const float other = Distance(rig, base, rig, MakeMotion(rig, 30, 3, LeftWave));
  ASSERT_GT(other, 1.0f);
  for (bool root_motion : {false, true}) {
    const BaselineOptions o{.root_motion = root_motion};
    for (double degrees : {90.0, -179.5, 263.0}) {
      const Motion turned = MakeMotion(rig, 30, 3, [&](double t) {
        return TransformPose(Walk(t), AboutY(degrees), Vector3d(-532.5, 17.25, 1234.0));
      });
      EXPECT_LT(Distance(rig, base, rig, turned, o), kRoundingCost) << degrees << " degrees";
    }
    for (double scale : {0.01, 0.6, 2.54}) {
      const Humanoid sized = MakeHumanoid(RigStyle::kTPose, scale);
      const Motion m = MakeMotion(sized, 30, 3, [&](double t) {
        return TransformPose(Walk(t), Quaterniond::Identity(), Vector3d::Zero(), scale);
      });
      EXPECT_LT(Distance(rig, base, sized, m, o), kRoundingCost) << "scale " << scale;
    }
    const Humanoid along_x = MakeHumanoid(RigStyle::kBonesAlongX);
    EXPECT_LT(Distance(rig, base, along_x, MakeMotion(along_x, 30, 3, Walk), o), kRoundingCost);
    // A 120 fps capture of the same motion resamples to the same 10 fps rows
    // up to the low-pass of the source rate (a small, not a rounding, difference).
    EXPECT_LT(Distance(rig, base, rig, MakeMotion(rig, 120, 3, Walk), o), 0.01f * other);
  }
}

TEST(DtwBaseline, TimeWarpedCopyIsNearerThanAnotherMotion) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const Motion base = MakeMotion(rig, 30, 3, Walk);
  // Slow then fast: w'(t) = 1 + 0.25 * 2pi/3 * cos(2pi t / 3) > 0, so monotone.
  const Motion warped = MakeMotion(rig, 30, 3, [](double t) { return Walk(t + 0.25 * std::sin(2 * kPi * t / 3)); });
  const float warped_cost = Distance(rig, base, rig, warped);
  EXPECT_GT(warped_cost, 0.0f);
  EXPECT_LT(warped_cost, 0.25f * Distance(rig, base, rig, MakeMotion(rig, 30, 3, LeftWave)));
  // Warping is what makes it near: the same frames compared one to one cost more.
  const Eigen::MatrixXf a = Features(rig, base), b = Features(rig, warped);
  EXPECT_LT(warped_cost, 0.5f * (a - b).squaredNorm());
}

TEST(DtwBaseline, NodeSubsetSeesOnlyItsJoints) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const Motion walk = MakeMotion(rig, 30, 3, Walk);
  const Motion arm_out = MakeMotion(rig, 30, 3, WalkRightArmOut);
  EXPECT_LT(Distance(rig, walk, rig, arm_out, {.node = Node::kLeftArmChain}), kRoundingCost);
  EXPECT_GT(Distance(rig, walk, rig, arm_out, {.node = Node::kRightArmChain}), 1.0f);
  EXPECT_GT(Distance(rig, walk, rig, arm_out), 1.0f);
}

TEST(DtwBaseline, RootMotionTellsAWalkFromWalkingInPlace) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const Motion walk = MakeMotion(rig, 30, 3, [](double t) { return WalkPose(t, 110, 0, 0); });
  const Motion in_place = MakeMotion(rig, 30, 3, [](double t) { return WalkPose(t, 0, 0, 0); });
  EXPECT_LT(Distance(rig, walk, rig, in_place), kRoundingCost);
  // 110 units/s over 84-unit legs is ~0.65 leg lengths per step at every frame.
  EXPECT_GT(Distance(rig, walk, rig, in_place, {.root_motion = true}), 31 * 0.3f);
}

TEST(DtwBaseline, NeighborsAreSortedAndExcludeTheQuery) {
  DtwBaseline baseline({});
  baseline.Add(7, Eigen::MatrixXf::Constant(4, 2, 1.0f));
  baseline.Add(3, Eigen::MatrixXf::Constant(4, 2, 0.0f));
  baseline.Add(5, Eigen::MatrixXf::Constant(3, 2, 0.5f));
  baseline.Add(9, Eigen::MatrixXf(0, 2));  // nothing to align: ranked last
  std::vector<Neighbor> n;
  ASSERT_TRUE(baseline.Neighbors(3, &n).ok());
  ASSERT_EQ(n.size(), 3u);
  EXPECT_EQ(n[0].id, 5u);
  EXPECT_EQ(n[1].id, 7u);
  EXPECT_EQ(n[2].id, 9u);
  EXPECT_FLOAT_EQ(n[0].distance, 4 * 2 * 0.25f);  // 4 steps (3 rows to 4), 2 columns
  EXPECT_TRUE(std::isinf(n[2].distance));
  EXPECT_TRUE(baseline.Neighbors(4, &n).IsNotFound());
}

// Leave-one-out over a small synthetic database (tools/synth: varied bodies,
// styles, speeds, places and headings), 3 sequences in each of walk, wave_left,
// squat and jump.
class LeaveOneOut : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(Database::Open(dir_.path() / "db", {.create_if_missing = true}, &db_).ok());
    synth::SynthOptions so;
    so.count = 12;
    so.seed = 11;
    so.min_seconds = 3;
    so.max_seconds = 5;
    so.chain_fraction = 0;
    so.classes = {"walk", "wave_left", "squat", "jump"};
    labels_.columns = {"file", "content", "style"};
    for (uint64_t i = 0; i < so.count; ++i) {
      const synth::SynthSequence s = synth::Generate(i, so);
      IngestResult r;
      ASSERT_TRUE(db_->Ingest(s.motion, Named(s.name), &r).ok());
      labels_.rows[s.name] = {{"content", s.label}, {"style", s.style}};
    }
  }

  EvalReport Evaluate(const BaselineOptions& options) {
    EvalReport report;
    BaselineRun run;
    EXPECT_TRUE(EvaluateDtwBaseline(*db_, labels_, {}, options, &report, &run).ok());
    EXPECT_EQ(run.sequences, 12u);
    EXPECT_TRUE(run.skipped.empty());
    EXPECT_EQ(report.overall.queries, 12u);
    EXPECT_EQ(report.classes.size(), 4u);
    return report;
  }

  testing::TempDir dir_;
  std::unique_ptr<Database> db_;
  ingest::LabelTable labels_;
};

TEST_F(LeaveOneOut, PosesAloneFindWalksAndWaves) {
  EvalReport r = Evaluate({});
  EXPECT_DOUBLE_EQ(r.classes["walk"].p_at_1, 1.0);
  EXPECT_DOUBLE_EQ(r.classes["wave_left"].p_at_1, 1.0);
  EXPECT_DOUBLE_EQ(r.classes["wave_left"].map, 1.0);
  // Root-relative poses cannot see the body rise: a crouched squat's nearest
  // neighbour is a jump (it is the one miss of this set).
  EXPECT_DOUBLE_EQ(r.overall.p_at_1, 11.0 / 12.0);
}

TEST_F(LeaveOneOut, RootMotionTellsSquatsFromJumps) {
  EvalReport r = Evaluate({.root_motion = true});
  EXPECT_DOUBLE_EQ(r.overall.p_at_1, 1.0);
  EXPECT_DOUBLE_EQ(r.classes["squat"].map, 1.0);
}

TEST_F(LeaveOneOut, LeftArmChainFindsTheLeftWaves) {
  EvalReport r = Evaluate({.node = Node::kLeftArmChain});
  EXPECT_DOUBLE_EQ(r.classes["wave_left"].p_at_1, 1.0);
  EXPECT_DOUBLE_EQ(r.classes["wave_left"].map, 1.0);
}

}  // namespace
}  // namespace motiondb::eval
