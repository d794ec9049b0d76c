// ReadBvh on small inline files: the quirks real exporters produce.
#include <gtest/gtest.h>

#include "engine/io/import.h"

namespace motiondb::io {
namespace {

constexpr const char* kTiny =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "\tOFFSET 0 0 0\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Leg\n"
    "\t{\n"
    "\t\tOFFSET 1 -2 0.5\n"
    "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"
    "\t\tEnd Site\n"
    "\t\t{\n"
    "\t\t\tOFFSET 0 -3 0\n"
    "\t\t}\n"
    "\t}\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.0333333\n"
    "1 2 3 4 5 6 7 8 9\n"
    "-1 -2 -3 -4 -5 -6 -7 -8 -9\n";

TEST(BvhReader, ReadsTinyFile) {
  Motion m;
  Status s = ReadBvh(kTiny, "tiny.bvh", ImportLimits(), &m);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_EQ(m.skeleton.joints.size(), 2u);
  EXPECT_EQ(m.skeleton.joints[0].name, "Hips");
  EXPECT_EQ(m.skeleton.joints[1].parent, 0);
  EXPECT_EQ(m.skeleton.joints[1].offset, (std::array<double, 3>{1, -2, 0.5}));
  ASSERT_TRUE(m.skeleton.joints[1].end_site.has_value());
  EXPECT_EQ(m.frame_count, 2u);
  EXPECT_EQ(m.frame_time, 0.0333333);
  ASSERT_EQ(m.values.size(), 18u);
  EXPECT_EQ(m.values[17], -9.0f);
}

}  // namespace
}  // namespace motiondb::io
