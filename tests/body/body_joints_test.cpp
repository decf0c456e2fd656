// Body joints: the legs of every skeleton of the sample corpus by name, the naming schemes of
// other exporters on hand-built skeletons, the hierarchy fallback, the rest-pose fallback of the
// hands and head, and the facing direction.
#include "body/body_joints.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "body/facing.h"
#include "core/fk.h"
#include "tests/support/sample_takes.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

std::string NameOf(const Skeleton& skeleton, int32_t joint) {
  return joint >= 0 ? skeleton.name(static_cast<uint32_t>(joint)) : std::string("-");
}

// Expected pelvis, left hip, left foot, left toe, right hip, right foot, right toe.
struct Expected {
  std::string pelvis, lhip, lfoot, ltoe, rhip, rfoot, rtoe;
};

const std::map<std::string, Expected>& ExpectedByFolder() {
  static const std::map<std::string, Expected> expected = {
      {"cmu",
       {"Hips", "LeftUpLeg", "LeftFoot", "LeftToeBase", "RightUpLeg", "RightFoot", "RightToeBase"}},
      {"cmu-3dsmax",
       {"Hips", "LeftHip", "LeftAnkle", "LeftToe", "RightHip", "RightAnkle", "RightToe"}},
      {"bandai1", {"Hips", "UpperLeg_L", "Foot_L", "Toes_L", "UpperLeg_R", "Foot_R", "Toes_R"}},
      {"misc", {"Hips", "LeftHip", "LeftAnkle", "-", "RightHip", "RightAnkle", "-"}},
  };
  return expected;
}

TEST(FootJoints, EverySampleSkeletonByName) {
  const auto files = test::SampleBvhFiles();
  if (files.empty()) GTEST_SKIP() << "no sample corpus at " << test::SamplesDir();
  int checked = 0;
  for (const auto& file : files) {
    const std::string folder = file.parent_path().filename().string();
    auto take = test::LoadTake(file);
    ASSERT_TRUE(take.ok()) << take.error().message;
    auto feet = FindFootJoints(take->skeleton);
    ASSERT_TRUE(feet.ok()) << file << ": " << feet.error().message;
    EXPECT_TRUE(feet->from_names) << file;
    const auto it = ExpectedByFolder().find(folder);
    ASSERT_NE(it, ExpectedByFolder().end()) << "no expectation for folder " << folder;
    const Expected& e = it->second;
    const Skeleton& s = take->skeleton;
    EXPECT_EQ(NameOf(s, feet->pelvis), e.pelvis) << file;
    EXPECT_EQ(NameOf(s, feet->left.hip), e.lhip) << file;
    EXPECT_EQ(NameOf(s, feet->left.foot), e.lfoot) << file;
    EXPECT_EQ(NameOf(s, feet->left.toe), e.ltoe) << file;
    EXPECT_EQ(NameOf(s, feet->right.hip), e.rhip) << file;
    EXPECT_EQ(NameOf(s, feet->right.foot), e.rfoot) << file;
    EXPECT_EQ(NameOf(s, feet->right.toe), e.rtoe) << file;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(files.size()));
}

// A T-pose skeleton in metres: pelvis, spine, head, and two legs whose joints carry the given
// names (left at +X, facing +Z, as BVH rest poses are). An empty toe name leaves the toe out;
// `hip_parent` names an extra joint between the pelvis and each hip (CMU's LHipJoint).
struct LegNames {
  std::string hip_parent, hip, knee, foot, toe, toe_end;
};

Skeleton BuildBiped(const std::string& pelvis, const LegNames& left, const LegNames& right) {
  RawSkeleton raw;
  const auto add = [&](const std::string& name, int32_t parent, glm::dvec3 offset) {
    RawJoint joint;
    joint.name = name;
    joint.parent = parent;
    joint.offset = offset;
    if (parent < 0) {
      joint.channels = {ChannelType::kXposition, ChannelType::kYposition, ChannelType::kZposition};
    }
    joint.channels.insert(joint.channels.end(), {ChannelType::kZrotation, ChannelType::kXrotation,
                                                 ChannelType::kYrotation});
    raw.joints.push_back(joint);
    return static_cast<int32_t>(raw.joints.size() - 1);
  };
  const int32_t root = add(pelvis, -1, {0, 0.95, 0});
  const int32_t spine = add("Spine", root, {0, 0.2, 0});
  add("Head", spine, {0, 0.5, 0});
  raw.joints.back().end_sites.push_back({0, 0.2, 0});
  for (const auto& [names, side] : {std::pair{left, 1.0}, std::pair{right, -1.0}}) {
    int32_t parent = root;
    if (!names.hip_parent.empty()) parent = add(names.hip_parent, parent, {0, 0, 0});
    parent = add(names.hip, parent, {side * 0.1, -0.05, 0});
    parent = add(names.knee, parent, {0, -0.42, 0});
    parent = add(names.foot, parent, {0, -0.42, 0});
    if (!names.toe.empty()) parent = add(names.toe, parent, {0, -0.05, 0.12});
    if (!names.toe_end.empty()) parent = add(names.toe_end, parent, {0, 0, 0.05});
    raw.joints[static_cast<size_t>(parent)].end_sites.push_back({0, 0, 0.04});
  }
  auto skeleton = Skeleton::Build(raw);
  EXPECT_TRUE(skeleton.ok()) << skeleton.error().message;
  return skeleton.ok() ? std::move(*skeleton) : Skeleton();
}

void ExpectLegs(const Skeleton& s, const LegNames& left, const LegNames& right,
                const std::string& pelvis) {
  auto feet = FindFootJoints(s);
  ASSERT_TRUE(feet.ok()) << feet.error().message;
  EXPECT_TRUE(feet->from_names);
  EXPECT_EQ(NameOf(s, feet->pelvis), pelvis);
  EXPECT_EQ(NameOf(s, feet->left.hip), left.hip);
  EXPECT_EQ(NameOf(s, feet->left.foot), left.foot);
  EXPECT_EQ(NameOf(s, feet->left.toe), left.toe.empty() ? "-" : left.toe);
  EXPECT_EQ(NameOf(s, feet->right.hip), right.hip);
  EXPECT_EQ(NameOf(s, feet->right.foot), right.foot);
  EXPECT_EQ(NameOf(s, feet->right.toe), right.toe.empty() ? "-" : right.toe);
}

TEST(FootJoints, MixamoNames) {
  const LegNames l{"",
                   "mixamorig:LeftUpLeg",
                   "mixamorig:LeftLeg",
                   "mixamorig:LeftFoot",
                   "mixamorig:LeftToeBase",
                   "mixamorig:LeftToe_End"};
  const LegNames r{"",
                   "mixamorig:RightUpLeg",
                   "mixamorig:RightLeg",
                   "mixamorig:RightFoot",
                   "mixamorig:RightToeBase",
                   "mixamorig:RightToe_End"};
  ExpectLegs(BuildBiped("mixamorig:Hips", l, r), l, r, "mixamorig:Hips");
}

TEST(FootJoints, ViconNames) {
  const LegNames l{"LHipJoint", "LFemur", "LTibia", "LFoot", "LToe", ""};
  const LegNames r{"RHipJoint", "RFemur", "RTibia", "RFoot", "RToe", ""};
  ExpectLegs(BuildBiped("Root", l, r), l, r, "Root");
  // Vicon ASF spelling, all lower case.
  const LegNames la{"lhipjoint", "lfemur", "ltibia", "lfoot", "ltoes", ""};
  const LegNames ra{"rhipjoint", "rfemur", "rtibia", "rfoot", "rtoes", ""};
  ExpectLegs(BuildBiped("root", la, ra), la, ra, "root");
}

TEST(FootJoints, XsensNames) {
  const LegNames l{"", "LeftUpperLeg", "LeftLowerLeg", "LeftFoot", "LeftToe", ""};
  const LegNames r{"", "RightUpperLeg", "RightLowerLeg", "RightFoot", "RightToe", ""};
  ExpectLegs(BuildBiped("Pelvis", l, r), l, r, "Pelvis");
}

TEST(FootJoints, AffixSpellings) {
  ExpectLegs(BuildBiped("pelvis", {"", "thigh_l", "calf_l", "foot_l", "ball_l", ""},
                        {"", "thigh_r", "calf_r", "foot_r", "ball_r", ""}),
             {"", "thigh_l", "calf_l", "foot_l", "ball_l", ""},
             {"", "thigh_r", "calf_r", "foot_r", "ball_r", ""}, "pelvis");
  ExpectLegs(BuildBiped("hips", {"", "thigh.L", "shin.L", "foot.L", "toe.L", ""},
                        {"", "thigh.R", "shin.R", "foot.R", "toe.R", ""}),
             {"", "thigh.L", "shin.L", "foot.L", "toe.L", ""},
             {"", "thigh.R", "shin.R", "foot.R", "toe.R", ""}, "hips");
  ExpectLegs(BuildBiped("Hips", {"", "L_UpLeg", "L_Knee", "L_Foot", "", ""},
                        {"", "R_UpLeg", "R_Knee", "R_Foot", "", ""}),
             {"", "L_UpLeg", "L_Knee", "L_Foot", "", ""},
             {"", "R_UpLeg", "R_Knee", "R_Foot", "", ""}, "Hips");
  // Kinect: the ankle is the foot joint and "FootLeft" the toe below it.
  ExpectLegs(BuildBiped("SpineBase", {"", "HipLeft", "KneeLeft", "AnkleLeft", "FootLeft", ""},
                        {"", "HipRight", "KneeRight", "AnkleRight", "FootRight", ""}),
             {"", "HipLeft", "KneeLeft", "AnkleLeft", "FootLeft", ""},
             {"", "HipRight", "KneeRight", "AnkleRight", "FootRight", ""}, "SpineBase");
}

TEST(FootJoints, HierarchyFallbackWhenNamesSayNothing) {
  // CMU-like chains (a zero-length hip joint above the thigh) with meaningless names.
  const Skeleton s =
      BuildBiped("j0", {"a1", "a2", "a3", "a4", "a5", ""}, {"b1", "b2", "b3", "b4", "b5", ""});
  auto feet = FindFootJoints(s);
  ASSERT_TRUE(feet.ok()) << feet.error().message;
  EXPECT_FALSE(feet->from_names);
  EXPECT_EQ(NameOf(s, feet->pelvis), "j0");
  // The thigh (a3) and shin (a4) are the longest bones, so a2 is the hip, a4 the ankle.
  EXPECT_EQ(NameOf(s, feet->left.hip), "a2");
  EXPECT_EQ(NameOf(s, feet->left.foot), "a4");
  EXPECT_EQ(NameOf(s, feet->left.toe), "a5");
  EXPECT_EQ(NameOf(s, feet->right.hip), "b2");
  EXPECT_EQ(NameOf(s, feet->right.foot), "b4");
  EXPECT_EQ(NameOf(s, feet->right.toe), "b5");
  // Left is +X whatever the order of the chains in the file.
  const Skeleton swapped =
      BuildBiped("j0", {"b1", "b2", "b3", "b4", "b5", ""}, {"a1", "a2", "a3", "a4", "a5", ""});
  auto feet2 = FindFootJoints(swapped);
  ASSERT_TRUE(feet2.ok());
  EXPECT_EQ(NameOf(swapped, feet2->left.hip), "b2");
}

TEST(FootJoints, NoLegsIsAnErrorNamingWhatIsMissing) {
  RawSkeleton raw;
  raw.joints.push_back({"Hips", -1, {0, 1, 0}, {ChannelType::kYposition}, {}});
  raw.joints.push_back({"LeftUpLeg", 0, {0.1, 0, 0}, {}, {}});
  raw.joints.push_back({"Spine", 0, {0, 0.2, 0}, {}, {{0, 0.2, 0}}});
  raw.joints[1].end_sites.push_back({0, -0.4, 0});
  auto skeleton = Skeleton::Build(raw);
  ASSERT_TRUE(skeleton.ok());
  auto feet = FindFootJoints(*skeleton);
  ASSERT_FALSE(feet.ok());
  EXPECT_EQ(feet.error().code, ErrorCode::kUnsupported);
  EXPECT_NE(feet.error().message.find("left hip LeftUpLeg"), std::string::npos)
      << feet.error().message;
  EXPECT_NE(feet.error().message.find("right hip (none)"), std::string::npos);
}

TEST(KeyJoints, FallBackToTheRestPose) {
  auto take = test::LoadTake(test::SamplePath("cmu/06_03.bvh"));
  if (!take.ok()) GTEST_SKIP() << "sample missing: cmu/06_03.bvh";
  RawSkeleton raw = take->skeleton.ToRaw();
  for (RawJoint& joint : raw.joints) {
    if (joint.name == "LeftHand") joint.name = "PawL1";
    if (joint.name == "Head") joint.name = "Skull";
  }
  auto skeleton = Skeleton::Build(raw);
  ASSERT_TRUE(skeleton.ok());
  auto feet = FindFootJoints(*skeleton);
  ASSERT_TRUE(feet.ok());
  auto key = FindKeyJoints(*skeleton, *feet);
  ASSERT_TRUE(key.ok());
  EXPECT_FALSE(key->hands_from_names);
  EXPECT_FALSE(key->head_from_name);
  // CMU's rest pose is a T pose: the lateral extremes are in the hands, the top is the head.
  const auto below = [&](int32_t j, const char* name) {
    for (; j >= 0; j = skeleton->parent(static_cast<uint32_t>(j))) {
      if (skeleton->name(static_cast<uint32_t>(j)) == name) return true;
    }
    return false;
  };
  EXPECT_TRUE(below(key->left_hand, "PawL1")) << skeleton->name(key->left_hand);
  EXPECT_TRUE(below(key->right_hand, "RightHand")) << skeleton->name(key->right_hand);
  EXPECT_EQ(skeleton->name(static_cast<uint32_t>(key->head)), "Skull");
}

TEST(FootJoints, FacingIsPlusZInTheRestPoseAndTurnsWithTheHips) {
  const LegNames l{"", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", ""};
  const LegNames r{"", "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase", ""};
  const Skeleton s = BuildBiped("Hips", l, r);
  auto feet = FindFootJoints(s);
  ASSERT_TRUE(feet.ok());
  std::vector<float> frame(s.channel_count(), 0.0f);
  std::vector<glm::vec3> positions(s.joint_count());
  std::vector<glm::quat> rotations(s.joint_count());
  ComputeGlobalPose(s, frame, positions, rotations);
  glm::vec2 facing = FacingDirection(positions, *feet);
  EXPECT_NEAR(facing.x, 0.0f, 1e-6f);
  EXPECT_NEAR(facing.y, 1.0f, 1e-6f);
  // Yaw the root by +90° about Y: +Z turns to +X.
  frame[s.channels(0).first + 5] = 90.0f;  // Hips: X/Y/Z position, then Z, X, Y rotation
  ComputeGlobalPose(s, frame, positions, rotations);
  facing = FacingDirection(positions, *feet);
  EXPECT_NEAR(facing.x, 1.0f, 1e-5f);
  EXPECT_NEAR(facing.y, 0.0f, 1e-5f);
}

}  // namespace
}  // namespace mogra
