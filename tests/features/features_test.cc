// Features on skeletons built in code: invariance to where the actor stands,
// which way they face and how big they are; no wrap-around; independence of the
// rig's local axis conventions; resampling; root-travel signs; errors.
#include "engine/features/features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/features/resample.h"
#include "humanoid_rig.h"

namespace motiondb::features {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using testing::CanonicalPose;
using testing::Humanoid;
using testing::MakeHumanoid;
using testing::MakeMotion;
using testing::RigStyle;
using testing::TransformPose;
using testing::WalkPose;

constexpr double kPi = std::numbers::pi;
// Channels are float32 (7 digits): differences below this are rounding.
constexpr float kFloatTolerance = 2e-4f;

SequenceFeatures Compute(const Humanoid& rig, const Motion& m) {
  SequenceFeatures f;
  const Status s = ComputeFeatures(m, rig.map, &f);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return f;
}

float MaxDiff(const SequenceFeatures& a, const SequenceFeatures& b) {
  EXPECT_EQ(a.frames, b.frames);
  float worst = 0;
  for (int l = 0; l < kLeafCount; ++l)
    worst = std::max(worst, (a.leaf[static_cast<size_t>(l)] - b.leaf[static_cast<size_t>(l)])
                                .cwiseAbs()
                                .maxCoeff());
  return worst;
}

// The largest change of any feature between consecutive frames.
float MaxStep(const SequenceFeatures& f) {
  const Eigen::MatrixXf x = f.Node(Node::kBody);
  return (x.bottomRows(x.rows() - 1) - x.topRows(x.rows() - 1)).cwiseAbs().maxCoeff();
}

Quaterniond AboutY(double radians) { return Quaterniond(AngleAxisd(radians, Vector3d::UnitY())); }

// A walk that turns left through a whole turn, so its heading crosses +-180.
CanonicalPose TurningWalk(double t) { return WalkPose(t, 110, 1.6, 2.5); }

TEST(FeaturesTest, ShapesAndNodeConcatenation) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const SequenceFeatures f = Compute(rig, MakeMotion(rig, 30, 2, TurningWalk));
  EXPECT_EQ(f.frames, 61u);
  for (int n = 0; n < kNodeCount; ++n) {
    const Node node = static_cast<Node>(n);
    const Eigen::MatrixXf x = f.Node(node);
    EXPECT_EQ(x.rows(), 61);
    EXPECT_EQ(x.cols(), f.NodeDim(node));
    // Every node's vectors have norm ~1 (features.h, "Scale"); the torso's
    // height term makes it a little larger.
    EXPECT_NEAR(x.rowwise().norm().mean(), 1.0, 0.25) << NodeName(node);
  }
  EXPECT_EQ(NodeDim(Node::kBody), 59);
}

// 61 analysis frames -> 21 coarse frames at 10 fps: 20 means of 3 frames and
// the last frame alone, in half precision, mapped to the same source frames.
TEST(FeaturesTest, CoarsenAveragesBlocksOfThreeFrames) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const SequenceFeatures f = Compute(rig, MakeMotion(rig, 60, 2, TurningWalk));
  ASSERT_EQ(f.frames, 61u);
  const SequenceFeatures c = Coarsen(f);
  EXPECT_EQ(c.frames, 21u);
  EXPECT_DOUBLE_EQ(c.fps, kCoarseFps);
  EXPECT_EQ(c.source_frames, f.source_frames);
  for (size_t l = 0; l < f.leaf.size(); ++l) {
    ASSERT_EQ(c.leaf[l].rows(), 21);
    ASSERT_EQ(c.leaf[l].cols(), f.leaf[l].cols());
    // Half precision: within 2^-11 of each value (all below 2 here).
    const Eigen::RowVectorXf mean4 = f.leaf[l].middleRows(12, 3).colwise().mean();
    EXPECT_LT((c.leaf[l].row(4) - mean4).cwiseAbs().maxCoeff(), 1e-3f);
    EXPECT_LT((c.leaf[l].row(20) - f.leaf[l].row(60)).cwiseAbs().maxCoeff(), 1e-3f);
    EXPECT_EQ(c.leaf[l].row(4)(0), RoundToHalf(mean4(0)));
  }
  // Coarse frame 4 starts at analysis frame 12, 0.4 s in: source frame 24 at 60 fps.
  EXPECT_EQ(c.SourceFrame(4), 24u);
  EXPECT_EQ(c.AnalysisFrame(24), 4u);
  EXPECT_EQ(Coarsen(f, 1).leaf[3], f.leaf[3].unaryExpr([](float v) { return RoundToHalf(v); }));
  SequenceFeatures empty = f;
  empty.frames = 0;
  for (auto& leaf : empty.leaf) leaf.resize(0, leaf.cols());
  EXPECT_EQ(Coarsen(empty).frames, 0u);
}

TEST(FeaturesTest, TranslationDoesNotMatter) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const SequenceFeatures base = Compute(rig, MakeMotion(rig, 30, 3, TurningWalk));
  // Vertical too: the floor moves with the actor.
  const Vector3d shift(-5321.5, 87.25, 1234.0);
  const SequenceFeatures moved = Compute(rig, MakeMotion(rig, 30, 3, [&](double t) {
    return TransformPose(TurningWalk(t), Quaterniond::Identity(), shift);
  }));
  EXPECT_LT(MaxDiff(base, moved), kFloatTolerance);
}

TEST(FeaturesTest, FacingDoesNotMatterAtAnyAngle) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const SequenceFeatures base = Compute(rig, MakeMotion(rig, 30, 3, TurningWalk));
  for (double degrees : {37.0, 90.0, 180.0, -179.5, 179.5, -90.0, 263.0}) {
    const SequenceFeatures turned = Compute(rig, MakeMotion(rig, 30, 3, [&](double t) {
      return TransformPose(TurningWalk(t), AboutY(degrees * kPi / 180), Vector3d(40, 0, -70));
    }));
    EXPECT_LT(MaxDiff(base, turned), kFloatTolerance) << degrees << " degrees";
  }
}

TEST(FeaturesTest, BodySizeDoesNotMatter) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const SequenceFeatures base = Compute(rig, MakeMotion(rig, 30, 3, TurningWalk));
  for (double scale : {0.01, 0.6, 2.54}) {  // metres, a child, inches -> cm
    const Humanoid sized = MakeHumanoid(RigStyle::kTPose, scale);
    const SequenceFeatures f = Compute(sized, MakeMotion(sized, 30, 3, [&](double t) {
      return TransformPose(TurningWalk(t), Quaterniond::Identity(), Vector3d::Zero(), scale);
    }));
    EXPECT_LT(MaxDiff(base, f), kFloatTolerance) << "scale " << scale;
  }
}

TEST(FeaturesTest, ZUpCaptureGivesTheSameFeatures) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const SequenceFeatures base = Compute(rig, MakeMotion(rig, 30, 3, TurningWalk));
  const Quaterniond y_to_z(AngleAxisd(kPi / 2, Vector3d::UnitX()));
  const SequenceFeatures z_up = Compute(rig, MakeMotion(rig, 30, 3, [&](double t) {
    return TransformPose(TurningWalk(t), y_to_z, Vector3d::Zero());
  }));
  EXPECT_LT(MaxDiff(base, z_up), kFloatTolerance);
}

TEST(FeaturesTest, RigConventionDoesNotMatter) {
  // Same world motion, one rig in T-pose with identity local frames, the other
  // with bones along local X, a rolled rest and another Euler order.
  const Humanoid t_pose = MakeHumanoid(RigStyle::kTPose);
  const Humanoid along_x = MakeHumanoid(RigStyle::kBonesAlongX);
  const SequenceFeatures a = Compute(t_pose, MakeMotion(t_pose, 30, 3, TurningWalk));
  const SequenceFeatures b = Compute(along_x, MakeMotion(along_x, 30, 3, TurningWalk));
  EXPECT_LT(MaxDiff(a, b), kFloatTolerance);
}

TEST(FeaturesTest, NoJumpWhenAJointRotatesThroughHalfATurn) {
  // The left shoulder circles about the forward axis and the body spins in place,
  // both continuously through +-180 degrees, so Euler channels wrap; features
  // must move by no more than the motion itself (~6 degrees per frame here).
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const auto spin = [](double t) {
    CanonicalPose p = WalkPose(t, 0, 0);
    p.local[testing::kHips] = AboutY(2.0 * t);
    p.local[testing::kLShoulder] = Quaterniond(AngleAxisd(3.0 * t, Vector3d::UnitZ()));
    return p;
  };
  const Motion m = MakeMotion(rig, 30, 4, spin);
  const SequenceFeatures f = Compute(rig, m);
  EXPECT_LT(MaxStep(f), 0.12f);
  // The turn rate stays constant across the seam: 2 rad/s * kStepSeconds.
  const Eigen::MatrixXf& torso = f.Leaf(Node::kTorso);
  const float w = TermWeight(Node::kTorso);
  for (Eigen::Index k = 1; k + 1 < torso.rows(); ++k)
    ASSERT_NEAR(torso(k, kTorsoTurnCol) / w, 2.0 * kStepSeconds, 1e-3) << k;
}

TEST(FeaturesTest, ResamplingFrom120And30FpsAgrees) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const SequenceFeatures f30 = Compute(rig, MakeMotion(rig, 30, 3, TurningWalk));
  const SequenceFeatures f120 = Compute(rig, MakeMotion(rig, 120, 3, TurningWalk));
  const SequenceFeatures f24 = Compute(rig, MakeMotion(rig, 24, 3, TurningWalk));
  ASSERT_EQ(f120.frames, f30.frames);
  ASSERT_EQ(f24.frames, f30.frames);
  // The anti-aliasing kernel smooths a 1-2 Hz gait by well under 1%; linear
  // interpolation of a 24 fps source by a few percent of a term.
  EXPECT_LT(MaxDiff(f30, f120), 0.01f);
  EXPECT_LT(MaxDiff(f30, f24), 0.05f);
  EXPECT_EQ(f120.source_fps, 120.0);
  EXPECT_EQ(f120.SourceFrame(10), 40u);
  EXPECT_EQ(f120.AnalysisFrame(41), 10u);
  EXPECT_EQ(f120.SourceFrame(f120.frames - 1), f120.source_frames - 1);
  EXPECT_EQ(f30.SourceFrame(17), 17u);
}

TEST(FeaturesTest, PrintedFrameTimesSnapToTheirRate) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  Motion m = MakeMotion(rig, 120, 1, TurningWalk);
  m.frame_time = 0.008333;  // as CMU files print 1/120
  const SequenceFeatures f = Compute(rig, m);
  EXPECT_EQ(f.source_fps, 120.0);
  EXPECT_EQ(f.frames, 31u);
}

TEST(FeaturesTest, RootTravelSigns) {
  const Humanoid rig = MakeHumanoid(RigStyle::kBonesAlongX);
  const float w = TermWeight(Node::kTorso);
  const auto mean_col = [&](const SequenceFeatures& f, int col) {
    return f.Leaf(Node::kTorso).col(col).mean() / w;
  };
  // Straight walk at 120 units/s with legs of 84 units: 120 * 0.5 / 84 = 0.71.
  const SequenceFeatures straight = Compute(rig, MakeMotion(rig, 30, 3, [](double t) {
    return WalkPose(t, 120, 0, 1.0);
  }));
  EXPECT_NEAR(mean_col(straight, kTorsoVelocityCol), 0.714, 0.02);
  EXPECT_NEAR(mean_col(straight, kTorsoVelocityCol + 1), 0.0, 0.02);
  EXPECT_NEAR(mean_col(straight, kTorsoTurnCol), 0.0, 0.01);
  // The pelvis stands about one leg (84) plus the ankle's height (~15 here,
  // knees bent) above the floor.
  EXPECT_NEAR(mean_col(straight, kTorsoHeightCol), 1.15, 0.1);
  const SequenceFeatures left = Compute(rig, MakeMotion(rig, 30, 3, [](double t) {
    return WalkPose(t, 100, 0.8, 0);
  }));
  const SequenceFeatures right = Compute(rig, MakeMotion(rig, 30, 3, [](double t) {
    return WalkPose(t, 100, -0.8, 0);
  }));
  EXPECT_NEAR(mean_col(left, kTorsoTurnCol), 0.8 * kStepSeconds, 0.01);
  EXPECT_NEAR(mean_col(right, kTorsoTurnCol), -0.8 * kStepSeconds, 0.01);
  EXPECT_GT(mean_col(left, kTorsoVelocityCol), 0.5);
}

TEST(FeaturesTest, ACaptureThatStartsMidStrideDoesNotReadAsTurning) {
  // Trimmed captures (CMU's among them) start and end mid-walk. Here both ends
  // fall at the hips' largest yaw swing (+-6 degrees, once per stride): the
  // stride-averaged heading must not carry that swing into the ends' turn
  // rate. It read -0.1 rad/step there when the average reflected the ends.
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const float w = TermWeight(Node::kTorso);
  for (double turn_rate : {0.0, 0.8}) {
    const SequenceFeatures f = Compute(rig, MakeMotion(rig, 30, 2.5, [&](double t) {
      return WalkPose(t + 0.25, 120, turn_rate, 1.0);
    }));
    const Eigen::MatrixXf& torso = f.Leaf(Node::kTorso);
    for (Eigen::Index k = 0; k < torso.rows(); ++k)
      ASSERT_NEAR(torso(k, kTorsoTurnCol) / w, turn_rate * kStepSeconds, 0.02) << turn_rate << " " << k;
  }
}

TEST(FeaturesTest, MovingAverageKeepsTrendsAndCancelsItsPeriodToTheEnds) {
  const int half = 15;
  Eigen::VectorXd line(100), wave(100);
  for (int i = 0; i < 100; ++i) {
    line[i] = 0.3 * i - 2.0;
    wave[i] = line[i] + std::sin(2 * kPi * (i + 7) / (2 * half + 1));  // one period per window
  }
  EXPECT_LT((MovingAverage(line, half) - line).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((MovingAverage(wave, half) - line).cwiseAbs().maxCoeff(), 1e-9);
  // Shorter than a window: the longest window that fits twice; a line stays exact.
  EXPECT_LT((MovingAverage(line.head(9), half) - line.head(9)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(MovingAverage(line.head(1), half)[0], line[0]);
  EXPECT_EQ(MovingAverage(Eigen::VectorXd(), half).size(), 0);
}

TEST(FeaturesTest, RefusesBadInput) {
  const Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  const Motion good = MakeMotion(rig, 30, 1, TurningWalk);
  SequenceFeatures f;

  Motion short_values = good;
  short_values.values.pop_back();
  EXPECT_TRUE(ComputeFeatures(short_values, rig.map, &f).IsInvalidArgument());

  Motion no_time = good;
  no_time.frame_time = 0;
  EXPECT_TRUE(ComputeFeatures(no_time, rig.map, &f).IsInvalidArgument());

  // Found by fuzz/query_fuzz: a frame time of 1e30 s overflowed the analysis
  // frame count (undefined behaviour), and any frame time of hours asked a few
  // frames to become millions of analysis frames.
  for (double slow : {1.5, 3600.0, 1e30}) {
    Motion too_slow = good;
    too_slow.frame_time = slow;
    EXPECT_TRUE(ComputeFeatures(too_slow, rig.map, &f).IsInvalidArgument()) << slow;
  }
  Motion one_fps = good;
  one_fps.frame_time = 1.0;
  EXPECT_TRUE(ComputeFeatures(one_fps, rig.map, &f).ok());

  body::BodyMap bad_map = rig.map;
  bad_map.landmarks[static_cast<size_t>(body::Landmark::kLeftForearm)] = 999;
  EXPECT_TRUE(ComputeFeatures(good, bad_map, &f).IsInvalidArgument());
  bad_map = rig.map;
  bad_map.landmarks[static_cast<size_t>(body::Landmark::kHead)] = -1;
  EXPECT_TRUE(ComputeFeatures(good, bad_map, &f).IsInvalidArgument());

  // A rig whose shin has no length.
  Humanoid flat = rig;
  flat.skeleton.joints[testing::kLAnkle].offset = {0, 0, 0};
  const Status s = ComputeFeatures(MakeMotion(flat, 30, 1, TurningWalk), flat.map, &f);
  EXPECT_TRUE(s.IsInvalidArgument()) << s.ToString();

  Motion empty = good;
  empty.frame_count = 0;
  empty.values.clear();
  ASSERT_TRUE(ComputeFeatures(empty, rig.map, &f).ok());
  EXPECT_EQ(f.frames, 0u);
  EXPECT_EQ(f.Node(Node::kBody).cols(), 59);
}

TEST(FeaturesTest, MissingOptionalJointsStillGiveFullVectors) {
  // No clavicles, no neck, no toes: the same widths, finite values.
  Humanoid rig = MakeHumanoid(RigStyle::kTPose);
  for (body::Landmark l : {body::Landmark::kLeftClavicle, body::Landmark::kRightClavicle,
                           body::Landmark::kNeck, body::Landmark::kLeftToe,
                           body::Landmark::kRightToe, body::Landmark::kSpine})
    rig.map.landmarks[static_cast<size_t>(l)] = -1;
  rig.skeleton.joints[testing::kLToe].end_site.reset();
  const SequenceFeatures f = Compute(rig, MakeMotion(rig, 30, 1, TurningWalk));
  const Eigen::MatrixXf x = f.Node(Node::kBody);
  EXPECT_EQ(x.cols(), 59);
  EXPECT_TRUE(x.allFinite());
}

}  // namespace
}  // namespace motiondb::features
