// Name cues: words, side markers, and which joints are left out.
#include "engine/body/joint_names.h"

#include <gtest/gtest.h>

namespace motiondb::body {
namespace {

TEST(JointNames, SplitsCamelCaseSeparatorsAndDigits) {
  EXPECT_EQ(SplitWords("LeftUpLeg"), (std::vector<std::string>{"left", "up", "leg"}));
  EXPECT_EQ(SplitWords("LHipJoint"), (std::vector<std::string>{"l", "hip", "joint"}));
  EXPECT_EQ(SplitWords("upperleg01.L"), (std::vector<std::string>{"upperleg", "01", "l"}));
  EXPECT_EQ(SplitWords("Bip01 R UpperArm"), (std::vector<std::string>{"bip", "01", "r", "upper", "arm"}));
  EXPECT_EQ(StripNamespace("mixamorig7:LeftHand"), "LeftHand");
  EXPECT_EQ(NameKey("Rig|mixamorig:LeftHand"), "lefthand");
}

struct Case {
  const char* name;
  Side side;
  const char* base;
};

TEST(JointNames, FindsSideMarkersInEveryConvention) {
  const Case cases[] = {
      {"LeftUpLeg", Side::kLeft, "upleg"},     {"RightForeArm", Side::kRight, "forearm"},
      {"UpperLeg_L", Side::kLeft, "upperleg"}, {"Hand_R", Side::kRight, "hand"},
      {"thigh.L", Side::kLeft, "thigh"},       {"upper_arm.R", Side::kRight, "upperarm"},
      {"lfemur", Side::kLeft, "femur"},        {"rhumerus", Side::kRight, "humerus"},
      {"lShldr", Side::kLeft, "shldr"},        {"rCollar", Side::kRight, "collar"},
      {"ShoulderLeft", Side::kLeft, "shoulder"}, {"KneeRight", Side::kRight, "knee"},
      {"LHipJoint", Side::kLeft, "hipjoint"},  {"Bip01 L Thigh", Side::kLeft, "thigh"},
      {"CC_Base_R_Calf", Side::kRight, "calf"}, {"leftarm", Side::kLeft, "arm"},
      {"L5", Side::kNone, "spine"},            {"T12", Side::kNone, "spine"},
      {"lowerback", Side::kNone, "lowerback"}, {"radius", Side::kNone, "radius"},
      {"Hips", Side::kNone, "hips"},           {"SpineBase", Side::kNone, "spine"},
  };
  for (const Case& c : cases) {
    JointName n = AnalyzeJointName(c.name);
    EXPECT_EQ(n.side, c.side) << c.name;
    EXPECT_EQ(n.base, c.base) << c.name;
  }
}

TEST(JointNames, ClassifiesJointsThatAreNotBody) {
  auto cls = [](const char* n) { return AnalyzeJointName(n).cls; };
  for (const char* n : {"LeftHandIndex1", "LThumb", "lfingers", "finger1-2.L", "ThumbLeft", "RightHandPinky3",
                        "LeftEye", "jaw", "CC_Base_FacialBone", "Tongue01", "HeadTop_End", "HandTipLeft",
                        "Prop1", "weapon_r", "Hair01", "IK_Foot_L", "breast.L", "Tail3", "CC_Base_L_Mid1",
                        "CC_Base_R_Mid3"})
    EXPECT_EQ(cls(n), NameClass::kIgnoredSubtree) << n;
  for (const char* n : {"LeftArmTwist", "UpperArmRoll_L", "CC_Base_L_ForearmTwist01", "Helper_Knee"})
    EXPECT_EQ(cls(n), NameClass::kPassThrough) << n;
  for (const char* n : {"LeftForeArm", "Hips", "SpineMid", "lowerneck", "LeftToeBase",
                        "Head", "RightUpLeg", "spine.004"})
    EXPECT_EQ(cls(n), NameClass::kBody) << n;
}

}  // namespace
}  // namespace motiondb::body
