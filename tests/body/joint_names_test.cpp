// The joint-name normaliser: name cores and side words.
#include "body/joint_names.h"

#include <gtest/gtest.h>

namespace mogra {
namespace {

TEST(JointNames, CoresDropCaseNamespacesAndSeparators) {
  EXPECT_EQ(JointNameCore("mixamorig:LeftUpLeg"), "leftupleg");
  EXPECT_EQ(JointNameCore("Armature|hand.L"), "handl");
  EXPECT_EQ(JointNameCore("a:b|Toe_End-2"), "toeend2");
  EXPECT_EQ(JointNameCore("Bip01 L Thigh"), "bip01lthigh");
  EXPECT_EQ(JointNameCore("UpperLeg_L"), "upperlegl");
  EXPECT_EQ(JointNameCore(""), "");
  EXPECT_EQ(JointNameCore("rig:"), "");
}

TEST(JointNames, SideWordsBeforeOrAfterThePart) {
  EXPECT_EQ(SideOfPart("leftupleg", "upleg"), Side::kLeft);
  EXPECT_EQ(SideOfPart("uplegright", "upleg"), Side::kRight);
  EXPECT_EQ(SideOfPart("lfoot", "foot"), Side::kLeft);
  EXPECT_EQ(SideOfPart("footr", "foot"), Side::kRight);  // "foot_r" and "foot.R" as cores
  EXPECT_EQ(SideOfPart("handleft", "hand"), Side::kLeft);
  EXPECT_EQ(SideOfPart("rwrist", "wrist"), Side::kRight);
  // Anything but a side word next to the part is another joint.
  EXPECT_EQ(SideOfPart("lefthandindex1", "hand"), Side::kNone);
  EXPECT_EQ(SideOfPart("lhipjoint", "hip"), Side::kNone);
  EXPECT_EQ(SideOfPart("hand", "hand"), Side::kNone);
  EXPECT_EQ(SideOfPart("lefttoes", "toe"), Side::kNone);
  EXPECT_EQ(SideOfPart("lefttoes", "toes"), Side::kLeft);
  EXPECT_EQ(SideOfPart("ikfootl", "foot"), Side::kNone);  // Unreal's IK target, not the foot
  EXPECT_EQ(SideOfPart("", "foot"), Side::kNone);
}

}  // namespace
}  // namespace mogra
