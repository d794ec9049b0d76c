// RotationChannelsFor inverts LocalRotation for every channel order, in
// degrees and radians, with ASF axis frames, and stays near the given angles.
#include "engine/core/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace motiondb {
namespace {

Joint JointWithOrder(const std::string& order) {
  Joint j;
  for (char c : order) j.channels.push_back(static_cast<Channel>(3 + (c - 'X')));
  return j;
}

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

TEST(RotationChannelsFor, InvertsLocalRotationForEveryOrder) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-180, 180);
  for (const std::string order : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) {
    Skeleton sk;
    sk.joints.push_back(JointWithOrder(order));
    const Joint& j = sk.joints[0];
    for (int t = 0; t < 200; ++t) {
      float values[3] = {float(angle(rng)), float(angle(rng)), float(angle(rng))};
      const Eigen::Quaterniond q = LocalRotation(sk, j, values);
      float near[3] = {0, 0, 0}, out[3] = {0, 0, 0};
      ASSERT_TRUE(RotationChannelsFor(sk, j, q, near, out));
      EXPECT_LT(AngleBetween(LocalRotation(sk, j, out), q), 1e-5) << order;
    }
  }
}

TEST(RotationChannelsFor, PicksTheSolutionNearestToTheGivenAngles) {
  Skeleton sk;
  sk.joints.push_back(JointWithOrder("ZXY"));
  const Joint& j = sk.joints[0];
  // 350 degrees about Z, given near 355: 350 rather than -10.
  float values[3] = {350, 0, 0};
  float out[3] = {0, 0, 0};
  ASSERT_TRUE(RotationChannelsFor(sk, j, LocalRotation(sk, j, values), values, out));
  EXPECT_NEAR(out[0], 350, 1e-3);
  EXPECT_NEAR(out[1], 0, 1e-3);
  EXPECT_NEAR(out[2], 0, 1e-3);
  // The other Euler solution of (10, 170, 20) is (190, 10, 200): near the
  // latter, the latter comes back.
  float alt[3] = {190, 10, 200};
  float given[3] = {10, 170, 20};
  ASSERT_TRUE(RotationChannelsFor(sk, j, LocalRotation(sk, j, given), alt, out));
  EXPECT_NEAR(out[0], 190, 1e-3);
  EXPECT_NEAR(out[1], 10, 1e-3);
  EXPECT_NEAR(out[2], 200, 1e-3);
}

TEST(RotationChannelsFor, HandlesRadiansAxisFramesAndMixedChannels) {
  Skeleton sk;
  sk.angles_in_radians = true;
  Joint j;
  j.channels = {Channel::kXposition, Channel::kYrotation, Channel::kXrotation, Channel::kZrotation};
  j.axis = {0.3, -0.2, 0.9};
  j.axis_order = "XYZ";
  sk.joints.push_back(j);
  float values[4] = {5.0f, 0.4f, -1.1f, 2.0f};
  float out[4] = {5.0f, 0, 0, 0};
  const Eigen::Quaterniond q = LocalRotation(sk, sk.joints[0], values);
  ASSERT_TRUE(RotationChannelsFor(sk, sk.joints[0], q, values, out));
  EXPECT_EQ(out[0], 5.0f);
  EXPECT_NEAR(out[1], 0.4f, 1e-5);
  EXPECT_NEAR(out[2], -1.1f, 1e-5);
  EXPECT_NEAR(out[3], 2.0f, 1e-5);
}

TEST(RotationChannelsFor, RefusesJointsThatCannotTakeEveryOrientation) {
  Skeleton sk;
  sk.joints.push_back(JointWithOrder("ZX"));
  sk.joints.push_back(JointWithOrder("ZXZ"));
  float near[3] = {0, 0, 0}, out[3] = {1, 2, 3};
  for (const Joint& j : sk.joints) {
    EXPECT_FALSE(RotationChannelsFor(sk, j, Eigen::Quaterniond::Identity(), near, out));
    EXPECT_EQ(out[0], 1);
  }
}

}  // namespace
}  // namespace motiondb
