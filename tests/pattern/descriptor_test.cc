#include "engine/pattern/descriptor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/pattern/threshold.h"

namespace motiondb::pattern {
namespace {

constexpr float kRootM = 2.8284271f;  // sqrt(kDescriptorSamples)

TEST(SegmentDescriptorTest, LayoutOfARamp) {
  Eigen::MatrixXf frames(30, 2);
  for (int f = 0; f < 30; ++f) frames.row(f) << float(f), -float(f);
  Eigen::VectorXf d;
  ASSERT_TRUE(SegmentDescriptor(frames, 3, 18, &d).ok());  // 15 frames, 3..17
  ASSERT_EQ(d.size(), DescriptorDim(2));
  for (int s = 0; s < kDescriptorSamples; ++s) {
    const float t = 3.0f + s * 14.0f / (kDescriptorSamples - 1);
    EXPECT_NEAR(d[2 * s] * kRootM, t, 1e-4f) << s;
    EXPECT_NEAR(d[2 * s + 1] * kRootM, -t, 1e-4f) << s;
  }
  EXPECT_NEAR(d[d.size() - 1], kDurationScale * std::log(15.0f), 1e-6f);
}

TEST(SegmentDescriptorTest, SingleFrameSegment) {
  Eigen::MatrixXf frames(4, 3);
  frames.setRandom();
  Eigen::VectorXf d;
  ASSERT_TRUE(SegmentDescriptor(frames, 2, 3, &d).ok());
  for (int s = 0; s < kDescriptorSamples; ++s) {
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(d[3 * s + c] * kRootM, frames(2, c));
  }
  EXPECT_EQ(d[d.size() - 1], 0.0f);
}

// The pose part of the distance is the RMS over time of the frame distance,
// whatever the segment lengths.
TEST(SegmentDescriptorTest, DistanceIsRmsFrameDistance) {
  Eigen::MatrixXf a = Eigen::MatrixXf::Zero(10, 3), b = Eigen::MatrixXf::Zero(40, 3);
  a.col(0).setOnes();  // a unit vector along x for 10 frames
  b.col(1).setOnes();  // along y for 40 frames: 90 degrees, chord sqrt(2)
  Eigen::VectorXf da, db;
  ASSERT_TRUE(SegmentDescriptor(a, 0, 10, &da).ok());
  ASSERT_TRUE(SegmentDescriptor(b, 0, 40, &db).ok());
  const int pose = kDescriptorSamples * 3;
  EXPECT_NEAR((da.head(pose) - db.head(pose)).norm(), std::sqrt(2.0f), 1e-5f);
  EXPECT_NEAR(std::fabs(da[pose] - db[pose]), kDurationScale * std::log(4.0f), 1e-5f);
  // A factor 2 in duration costs 0.5 feature units.
  EXPECT_NEAR(kDurationScale * std::log(2.0f), 0.5f, 1e-6f);
}

TEST(SegmentDescriptorTest, RejectsBadRanges) {
  const Eigen::MatrixXf frames = Eigen::MatrixXf::Zero(5, 2);
  Eigen::VectorXf d = Eigen::VectorXf::Constant(3, 7.0f);
  EXPECT_TRUE(SegmentDescriptor(frames, 3, 3, &d).IsInvalidArgument());
  EXPECT_TRUE(SegmentDescriptor(frames, 4, 2, &d).IsInvalidArgument());
  const Status s = SegmentDescriptor(frames, 0, 6, &d);
  EXPECT_TRUE(s.IsInvalidArgument());
  EXPECT_NE(s.message().find("[0, 6) of 5 frames"), std::string::npos) << s.message();
  EXPECT_EQ(d.size(), 3);  // untouched
}

TEST(ThresholdTest, DefaultIsAChordPerUnitVector) {
  EXPECT_NEAR(DefaultMaxDiameter(3), 2.0 * std::sin(15.0 * M_PI / 180.0), 1e-6);
  EXPECT_NEAR(DefaultMaxDiameter(12), 2.0 * DefaultMaxDiameter(3), 1e-6);
  EXPECT_NEAR(DefaultMaxDiameter(3, 60.0), 1.0, 1e-6);
  EXPECT_FLOAT_EQ(DefaultMergeDiameter(2.0f), 1.0f);
}

TEST(ThresholdTest, EstimateFollowsNearestNeighbourSpacing) {
  Eigen::MatrixXf line(50, 1);
  for (int i = 0; i < 50; ++i) line(i, 0) = 0.25f * i;
  float diameter = 0;
  ASSERT_TRUE(EstimateMaxDiameter(line, &diameter).ok());
  EXPECT_FLOAT_EQ(diameter, 4.0f * 0.25f);
  ASSERT_TRUE(EstimateMaxDiameter(2.0f * line, &diameter, 0.5, 2.0).ok());
  EXPECT_FLOAT_EQ(diameter, 2.0f * 0.5f);
  EXPECT_TRUE(EstimateMaxDiameter(line.topRows(1), &diameter).IsInvalidArgument());
  EXPECT_TRUE(EstimateMaxDiameter(line, &diameter, 1.5).IsInvalidArgument());
}

}  // namespace
}  // namespace motiondb::pattern
