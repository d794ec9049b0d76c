// WriteBvh on motions built in code: shortest round-trip numbers, frame
// ranges, and skeletons whose joints are not in depth-first order.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "engine/io/import.h"

namespace motiondb::io {
namespace {

Joint MakeJoint(std::string name, int parent, std::vector<Channel> channels) {
  Joint j;
  j.name = std::move(name);
  j.parent = parent;
  j.offset = {0.1, 1.0 / 3.0, -1e-300};
  j.channels = std::move(channels);
  return j;
}

TEST(BvhWriter, AwkwardNumbersRoundTripBitExact) {
  Motion m;
  m.frame_time = 1.0 / 119.88;
  m.skeleton.joints.push_back(MakeJoint("r", -1, {Channel::kXposition, Channel::kZrotation}));
  m.skeleton.joints.back().end_site = std::array<double, 3>{1e300, -0.0, 5e-324};
  const float awkward[] = {0.1f, -0.0f, std::numeric_limits<float>::denorm_min(),
                           std::numeric_limits<float>::max(), 1e-38f, 16777216.0f,
                           -123.456789f, 3.0e-5f};
  for (float v : awkward) m.values.push_back(v);
  m.frame_count = 4;
  std::string text = WriteBvh(m, 0, 4);
  Motion back;
  Status s = ReadBvh(text, "w.bvh", ImportLimits(), &back);
  ASSERT_TRUE(s.ok()) << s.ToString() << "\n" << text;
  EXPECT_EQ(back.frame_time, m.frame_time);
  EXPECT_EQ(back.skeleton.joints[0].offset, m.skeleton.joints[0].offset);
  EXPECT_EQ(back.skeleton.joints[0].end_site, m.skeleton.joints[0].end_site);
  ASSERT_EQ(back.values.size(), m.values.size());
  EXPECT_EQ(0, std::memcmp(back.values.data(), m.values.data(), m.values.size() * sizeof(float)));
  EXPECT_NE(text.find("\n0.1 -0\n"), std::string::npos) << text;  // shortest form
}

TEST(BvhWriter, FrameRange) {
  Motion m;
  m.skeleton.joints.push_back(MakeJoint("r", -1, {Channel::kYrotation}));
  m.values = {1, 2, 3, 4, 5};
  m.frame_count = 5;
  Motion back;
  ASSERT_TRUE(ReadBvh(WriteBvh(m, 1, 4), "w.bvh", ImportLimits(), &back).ok());
  EXPECT_EQ(back.values, (std::vector<float>{2, 3, 4}));
  ASSERT_TRUE(ReadBvh(WriteBvh(m, 2, 2), "w.bvh", ImportLimits(), &back).ok());
  EXPECT_EQ(back.frame_count, 0u);
}

// A breadth-first skeleton (r, a, b, a1, b1) is written depth-first
// (r, a, a1, b, b1) with each frame's values moved along with their joints.
TEST(BvhWriter, NonDepthFirstSkeletonIsReordered) {
  Motion m;
  m.skeleton.joints.push_back(MakeJoint("r", -1, {Channel::kXrotation}));
  m.skeleton.joints.push_back(MakeJoint("a", 0, {Channel::kXrotation}));
  m.skeleton.joints.push_back(MakeJoint("b", 0, {Channel::kXrotation, Channel::kYrotation}));
  m.skeleton.joints.push_back(MakeJoint("a1", 1, {Channel::kXrotation}));
  m.skeleton.joints.push_back(MakeJoint("b1", 2, {}));
  m.values = {0, 1, 2, 3, 4};  // r a b.x b.y a1
  m.frame_count = 1;
  Motion back;
  Status s = ReadBvh(WriteBvh(m, 0, 1), "w.bvh", ImportLimits(), &back);
  ASSERT_TRUE(s.ok()) << s.ToString();
  std::vector<std::string> names;
  for (const Joint& j : back.skeleton.joints) names.push_back(j.name);
  EXPECT_EQ(names, (std::vector<std::string>{"r", "a", "a1", "b", "b1"}));
  EXPECT_EQ(back.skeleton.joints[3].parent, 0);
  EXPECT_EQ(back.skeleton.joints[4].parent, 3);
  EXPECT_EQ(back.values, (std::vector<float>{0, 1, 4, 2, 3}));
}

}  // namespace
}  // namespace motiondb::io
