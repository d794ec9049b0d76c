// Tests of the synthetic motion generator: determinism, coverage of the
// classes, well-formed values and labels, lossless files, and rough physics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "engine/body/body_map.h"
#include "engine/core/rotation.h"
#include "engine/io/import.h"
#include "testing/test_env.h"
#include "tools/synth/body.h"
#include "tools/synth/synth.h"

namespace motiondb::synth {
namespace {

SynthOptions Small() {
  SynthOptions o;
  o.count = 24;
  o.min_seconds = 2;
  o.max_seconds = 4;
  o.chain_fraction = 0.25;
  return o;
}

// One of each class, by index (indices cycle through the classes).
SynthSequence OfClass(const std::string& label, SynthOptions o = Small()) {
  o.classes = {label};
  o.chain_fraction = 0;
  return Generate(0, o);
}

bool BitEqual(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](float x, float y) {
           return std::memcmp(&x, &y, sizeof x) == 0;
         });
}

struct Positions {
  std::vector<Pose> frames;
};

Positions Kinematics(const Motion& m) {
  Positions p;
  p.frames.resize(m.frame_count);
  for (uint32_t f = 0; f < m.frame_count; ++f) ForwardKinematics(m.skeleton, m.frame(f), &p.frames[f]);
  return p;
}

double HorizontalSpeed(const Motion& m) {
  // Path length, not displacement: turning paths count fully.
  double path = 0;
  for (uint32_t f = 1; f < m.frame_count; ++f) {
    const auto a = m.frame(f - 1), b = m.frame(f);
    path += std::hypot(b[0] - a[0], b[2] - a[2]);
  }
  return path / ((m.frame_count - 1) * m.frame_time);
}

TEST(SynthTest, SameSeedSameValuesOtherSeedDiffers) {
  const SynthOptions o = Small();
  for (uint64_t i : {0, 1, 5, 7}) {
    const SynthSequence a = Generate(i, o), b = Generate(i, o);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.segments, b.segments);
    EXPECT_TRUE(BitEqual(a.motion.values, b.motion.values)) << i;
  }
  SynthOptions other = o;
  other.seed = 2;
  EXPECT_FALSE(BitEqual(Generate(0, o).motion.values, Generate(0, other).motion.values));
  EXPECT_FALSE(BitEqual(Generate(0, o).motion.values, Generate(8, o).motion.values));
}

TEST(SynthTest, EveryClassAndStyleAppears) {
  SynthOptions o = Small();
  o.count = 64;
  std::set<std::string> labels, styles;
  for (uint32_t i = 0; i < o.count; ++i) {
    const SynthSequence s = Generate(i, o);
    labels.insert(s.label);
    styles.insert(s.style);
  }
  for (const std::string& c : ClassNames()) EXPECT_TRUE(labels.count(c)) << c;
  EXPECT_TRUE(labels.count("chain"));
  EXPECT_EQ(styles.size(), StyleNames().size());
}

TEST(SynthTest, SingleClassesAreBalanced) {
  SynthOptions o = Small();
  o.count = 90;
  std::map<std::string, int> counts;
  for (uint32_t i = 0; i < o.count; ++i) ++counts[Generate(i, o).label];
  EXPECT_NEAR(counts["chain"], o.count * o.chain_fraction, 1);
  for (const std::string& c : ClassNames()) EXPECT_NEAR(counts[c], 67.0 / 8, 1) << c;
}

TEST(SynthTest, ValuesAreFiniteRoundedAndSized) {
  const SynthOptions o = Small();
  for (uint32_t i = 0; i < o.count; ++i) {
    const SynthSequence s = Generate(i, o);
    const Motion& m = s.motion;
    ASSERT_EQ(m.skeleton.joints.size(), static_cast<size_t>(kJointCount));
    ASSERT_EQ(m.values.size(), m.frame_count * m.channel_count());
    EXPECT_DOUBLE_EQ(m.fps(), 30);
    if (s.label != "chain") {
      EXPECT_GE(m.frame_count, 2 * 30 - 1);
      EXPECT_LE(m.frame_count, 4 * 30 + 1);
    }
    for (float v : m.values) {
      ASSERT_TRUE(std::isfinite(v)) << s.name;
      // Rounded to 4 decimals: the shortest text of a value has few digits.
      ASSERT_NEAR(v, std::nearbyint(double{v} * 1e4) / 1e4, 1e-3 + 1e-6 * std::abs(v));
    }
  }
}

TEST(SynthTest, ChainGroundTruthMatchesFrames) {
  const SynthOptions o = Small();
  int chains = 0;
  for (uint32_t i = 0; i < o.count; ++i) {
    const SynthSequence s = Generate(i, o);
    ASSERT_FALSE(s.segments.empty());
    EXPECT_EQ(s.segments[0].first, 0u);
    if (s.label != "chain") {
      ASSERT_EQ(s.segments.size(), 1u);
      EXPECT_EQ(s.segments[0].second, s.label);
      continue;
    }
    ++chains;
    EXPECT_GE(s.segments.size(), 2u);
    EXPECT_LE(s.segments.size(), 4u);
    for (size_t k = 0; k < s.segments.size(); ++k) {
      const auto& [frame, label] = s.segments[k];
      EXPECT_LT(frame, s.motion.frame_count);
      EXPECT_NE(std::find(ClassNames().begin(), ClassNames().end(), label), ClassNames().end());
      if (k > 0) {
        // Parts last at least 2.5 s, and neighbours differ.
        EXPECT_GE(frame - s.segments[k - 1].first, 74u);
        EXPECT_NE(label, s.segments[k - 1].second);
      }
    }
    EXPECT_GE(s.motion.frame_count - s.segments.back().first, 74u);
  }
  EXPECT_EQ(chains, 6);
}

TEST(SynthTest, BvhTextRoundTripsBitExact) {
  const SynthOptions o = Small();
  for (uint32_t i = 0; i < 9; ++i) {
    const SynthSequence s = Generate(i, o);
    const std::string text = io::WriteBvh(s.motion, 0, s.motion.frame_count);
    Motion back;
    ASSERT_TRUE(io::ReadBvh(text, s.name, io::ImportLimits{}, &back).ok());
    EXPECT_EQ(back.frame_count, s.motion.frame_count);
    EXPECT_EQ(back.skeleton.joints.size(), s.motion.skeleton.joints.size());
    EXPECT_TRUE(BitEqual(back.values, s.motion.values)) << s.name;
  }
}

std::vector<std::vector<std::string>> ReadTsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, '\t');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(SynthTest, WriteDatasetWritesFilesAndLabels) {
  testing::TempDir dir;
  SynthOptions o = Small();
  o.count = 10;
  uint64_t last_done = 0;
  ASSERT_TRUE(WriteDataset(dir.path() / "out", o, [&](uint64_t done, uint64_t total) {
                EXPECT_EQ(done, last_done + 1);
                EXPECT_EQ(total, o.count);
                last_done = done;
              }).ok());
  EXPECT_EQ(last_done, o.count);
  const auto rows = ReadTsv(dir.path() / "out" / "labels.tsv");
  ASSERT_EQ(rows.size(), o.count + 1);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"file", "content", "style", "segments", "rig"}));
  for (uint32_t i = 0; i < o.count; ++i) {
    const SynthSequence s = Generate(i, o);
    const auto& row = rows[i + 1];
    ASSERT_EQ(row.size(), 5u);
    EXPECT_EQ(row, (std::vector<std::string>{s.name + ".bvh", s.label, s.style, FormatSegments(s),
                                             "standard/identity"}));
    Motion back;
    ASSERT_TRUE(io::ImportFile(dir.path() / "out" / row[0], io::ImportOptions{}, &back).ok());
    EXPECT_TRUE(BitEqual(back.values, s.motion.values)) << row[0];
  }
  // Nothing temporary is left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir.path() / "out"))
    EXPECT_NE(e.path().extension(), ".tmp");
}

// A mixed collection: file i on MixedVariant(i), named in the rig column; the
// rig's own files (identity rest frames, no helpers, scale 1) keep the
// performer's values bit for bit.
TEST(SynthTest, MixedRigsAreWrittenAndLabelled) {
  testing::TempDir dir;
  SynthOptions o = Small();
  o.count = 9;
  o.mixed_rigs = true;
  ASSERT_TRUE(WriteDataset(dir.path() / "out", o).ok());
  const auto rows = ReadTsv(dir.path() / "out" / "labels.tsv");
  ASSERT_EQ(rows.size(), o.count + 1);
  for (uint32_t i = 0; i < o.count; ++i) {
    const RigVariant v = MixedVariant(i);
    EXPECT_EQ(rows[i + 1][4], VariantName(v));
    Motion back, expected;
    ASSERT_TRUE(io::ImportFile(dir.path() / "out" / rows[i + 1][0], io::ImportOptions{}, &back).ok());
    ASSERT_TRUE(ToRig(Generate(i, o).motion, v, &expected).ok());
    EXPECT_TRUE(BitEqual(back.values, expected.values)) << rows[i + 1][0];
    EXPECT_EQ(back.skeleton.joints.size(), expected.skeleton.joints.size());
  }
  RigVariant plain;
  Motion same;
  const SynthSequence s = Generate(0, o);
  ASSERT_TRUE(ToRig(s.motion, plain, &same).ok());
  EXPECT_TRUE(BitEqual(same.values, s.motion.values));
}

TEST(SynthTest, RejectsBadOptions) {
  SynthOptions o;
  o.fps = 0;
  EXPECT_TRUE(ValidateOptions(o).IsInvalidArgument());
  o = {};
  o.min_seconds = 5;
  o.max_seconds = 4;
  EXPECT_TRUE(ValidateOptions(o).IsInvalidArgument());
  o = {};
  o.classes = {"moonwalk"};
  EXPECT_TRUE(ValidateOptions(o).IsInvalidArgument());
  testing::TempDir dir;
  EXPECT_TRUE(WriteDataset(dir.path(), o).IsInvalidArgument());
  EXPECT_TRUE(ValidateOptions(SynthOptions{}).ok());
}

TEST(SynthTest, BodyIsUprightFeetBelowHeadAboveHips) {
  const SynthOptions o = Small();
  for (uint32_t i = 0; i < o.count; ++i) {
    const SynthSequence s = Generate(i, o);
    const Positions p = Kinematics(s.motion);
    for (const Pose& pose : p.frames) {
      const double hips = pose.position[kHips].y();
      const double left = pose.position[kLeftFoot].y(), right = pose.position[kRightFoot].y();
      EXPECT_GT(pose.position[kHead].y(), hips + 20) << s.name;
      // One foot stays well below the hips (the other may kick up to them),
      // both below the head, and ankles never sink into the ground.
      EXPECT_LT(std::min(left, right), hips - 20) << s.name;
      EXPECT_LT(std::max(left, right), pose.position[kHead].y()) << s.name;
      EXPECT_GT(std::min(left, right), 1.0) << s.name;
      // Toes rest on the ground, never in it (blending two such poses in a
      // chain's transition may dip a few millimetres).
      for (int toe : {kLeftToe, kRightToe})
        EXPECT_GT(EndSitePosition(s.motion.skeleton, pose, toe).y(), -1.0) << s.name;
    }
  }
}

TEST(SynthTest, SkeletonMapsOntoTheBodyByName) {
  const SynthSequence s = Generate(0, Small());
  body::BodyMap map;
  const Status st = body::MapSkeleton(s.motion.skeleton, nullptr, &map);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_NE(map.method, "topology");
  EXPECT_EQ(map.landmark(body::Landmark::kLeftForearm), kLeftForeArm);
  EXPECT_EQ(map.landmark(body::Landmark::kRightShin), kRightLeg);
  EXPECT_EQ(map.landmark(body::Landmark::kLeftToe), kLeftToe);
}

// Fraction of frames where the hand is above its shoulder.
double HandRaisedFraction(const SynthSequence& s, int side) {
  const Positions p = Kinematics(s.motion);
  int raised = 0;
  for (const Pose& pose : p.frames)
    raised += EndSitePosition(s.motion.skeleton, pose, HandOf(side)).y() >
              pose.position[UpperArmOf(side)].y();
  return static_cast<double>(raised) / p.frames.size();
}

TEST(SynthTest, WaveRaisesTheNamedHand) {
  for (uint64_t seed : {1, 2, 3}) {
    SynthOptions o = Small();
    o.seed = seed;
    const SynthSequence left = OfClass("wave_left", o), right = OfClass("wave_right", o);
    EXPECT_GT(HandRaisedFraction(left, kLeft), 0.5);
    EXPECT_EQ(HandRaisedFraction(left, kRight), 0.0);
    EXPECT_GT(HandRaisedFraction(right, kRight), 0.5);
    EXPECT_EQ(HandRaisedFraction(right, kLeft), 0.0);
  }
}

TEST(SynthTest, EveryRunIsFasterThanEveryWalk) {
  SynthOptions o = Small();
  o.count = 48;
  o.chain_fraction = 0;
  o.classes = {"walk", "run"};
  double fastest_walk = 0, slowest_run = 1e9;
  for (uint32_t i = 0; i < o.count; ++i) {
    const SynthSequence s = Generate(i, o);
    const double v = HorizontalSpeed(s.motion);
    if (s.label == "walk") fastest_walk = std::max(fastest_walk, v);
    else slowest_run = std::min(slowest_run, v);
  }
  EXPECT_GT(fastest_walk, 50);   // cm/s: walking, not standing
  EXPECT_LT(slowest_run, 600);   // not sprinting faster than elite runners
  EXPECT_GT(slowest_run, fastest_walk);
}

// World-space horizontal speed of a joint between frames f-1 and f.
double JointSpeed(const Positions& p, int joint, size_t f, double dt) {
  const Eigen::Vector3d d = p.frames[f].position[joint] - p.frames[f - 1].position[joint];
  return std::hypot(d.x(), d.z()) / dt;
}

TEST(SynthTest, WalkingFeetDoNotSkate) {
  for (uint64_t seed : {1, 2, 3, 4}) {
    SynthOptions o = Small();
    o.seed = seed;
    o.noise = 0;
    const SynthSequence s = OfClass("walk", o);
    const Positions p = Kinematics(s.motion);
    const double speed = HorizontalSpeed(s.motion);
    // In walking one foot is always on the ground: in nearly every frame the
    // slower ankle is almost still compared with the body's travel.
    size_t planted = 0;
    for (size_t f = 1; f < p.frames.size(); ++f)
      planted += std::min(JointSpeed(p, kLeftFoot, f, s.motion.frame_time),
                          JointSpeed(p, kRightFoot, f, s.motion.frame_time)) < 0.2 * speed;
    EXPECT_GT(static_cast<double>(planted) / (p.frames.size() - 1), 0.8) << s.name;
  }
}

TEST(SynthTest, JumpHasAFlightPhaseAndSquatGoesDown) {
  for (uint64_t seed : {1, 2, 3}) {
    SynthOptions o = Small();
    o.seed = seed;
    o.min_seconds = o.max_seconds = 4;
    const SynthSequence jump = OfClass("jump", o);
    const Positions pj = Kinematics(jump.motion);
    // Flight: both toe tips clearly off the ground at once.
    size_t airborne = 0;
    for (const Pose& pose : pj.frames)
      airborne += std::min(EndSitePosition(jump.motion.skeleton, pose, kLeftToe).y(),
                           EndSitePosition(jump.motion.skeleton, pose, kRightToe).y()) > 3.0;
    EXPECT_GE(airborne, 3u) << jump.name;

    const SynthSequence squat = OfClass("squat", o);
    const Positions ps = Kinematics(squat.motion);
    double lo = 1e9, hi = -1e9;
    for (const Pose& pose : ps.frames) {
      lo = std::min(lo, pose.position[kHips].y());
      hi = std::max(hi, pose.position[kHips].y());
    }
    EXPECT_GT(hi - lo, 0.2 * (pj.frames[0].position[kHips].y() - 10)) << squat.name;
  }
}

TEST(SynthTest, PunchExtendsAnArmForwardAndKickRaisesAFoot) {
  const SynthSequence punch = OfClass("punch");
  const Positions pp = Kinematics(punch.motion);
  const SynthSequence kick = OfClass("kick");
  const Positions pk = Kinematics(kick.motion);
  double reach = 0, lift = 0;
  for (size_t f = 0; f < pp.frames.size(); ++f) {
    const Pose& pose = pp.frames[f];
    for (int side : {kLeft, kRight}) {
      const Eigen::Vector3d hand = EndSitePosition(punch.motion.skeleton, pose, HandOf(side));
      const Eigen::Vector3d shoulder = pose.position[UpperArmOf(side)];
      reach = std::max(reach, (hand - shoulder).norm());
    }
  }
  for (const Pose& pose : pk.frames)
    lift = std::max(lift, std::max(pose.position[kLeftFoot].y(), pose.position[kRightFoot].y()));
  const double arm = -punch.motion.skeleton.joints[kLeftForeArm].offset[1] -
                     punch.motion.skeleton.joints[kLeftHand].offset[1];
  EXPECT_GT(reach, 0.9 * arm);  // the arm straightens
  const double leg = -kick.motion.skeleton.joints[kLeftLeg].offset[1] -
                     kick.motion.skeleton.joints[kLeftFoot].offset[1];
  EXPECT_GT(lift, 0.5 * leg);   // the foot rises above knee height
}

}  // namespace
}  // namespace motiondb::synth
