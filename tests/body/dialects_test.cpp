// Skeleton dialects: the built-in table, its checks, identification of the corpus skeletons and
// of a humanoid per dialect, agreement with the generic name rules, and joint maps between
// dialects (the two the clip library used to list by hand come out the same).
#include "body/dialects.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "body/body_joints.h"
#include "body/joint_maps.h"
#include "core/units.h"
#include "tests/body/humanoid.h"
#include "tests/support/sample_takes.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

std::string NameOf(const Skeleton& skeleton, int32_t joint) {
  return joint >= 0 ? skeleton.name(static_cast<uint32_t>(joint)) : std::string("-");
}

std::string DialectOf(const Skeleton& skeleton, const JointNaming& naming) {
  const auto match = naming.Identify(skeleton);
  return match ? naming.dialects()[match->dialect].name : std::string("(none)");
}

TEST(Dialects, BuiltinTable) {
  const JointNaming& naming = JointNaming::Builtin();
  std::vector<std::string> names;
  for (const JointDialect& d : naming.dialects()) names.push_back(d.name);
  EXPECT_EQ(names, (std::vector<std::string>{"cmu", "cmu-3dsmax", "bandai-namco", "biovision",
                                             "mixamo", "unreal", "daz-genesis", "3dsmax-biped"}));
  ASSERT_NE(naming.Find("unreal"), nullptr);
  EXPECT_EQ(naming.Find("nope"), nullptr);
  const JointDialect& biped = *naming.Find("3dsmax-biped");
  EXPECT_EQ(ExpandDialectName(biped, "{L} Thigh", Side::kRight), "Bip01 R Thigh");
  EXPECT_EQ(ExpandDialectName(*naming.Find("unreal"), "thigh_{l}", Side::kLeft), "thigh_l");
  EXPECT_EQ(ExpandDialectName(*naming.Find("cmu"), "Hips", Side::kNone), "Hips");
}

TEST(Dialects, AddChecksTheDialect) {
  using enum BodyPart;
  JointNaming naming;
  const auto fails = [&](const JointDialect& d, const std::string& what) {
    const Status status = naming.Add(d);
    ASSERT_FALSE(status.ok()) << d.name;
    EXPECT_EQ(status.error().code, ErrorCode::kInvalidInput);
    EXPECT_NE(status.error().message.find(what), std::string::npos) << status.error().message;
  };
  fails({"", {}, {{kHead, "Head"}}}, "no name");
  fails({"a", {}, {}}, "names no joint");
  fails({"a", {}, {{kThigh, "Thigh"}}}, "needs one side placeholder");
  fails({"a", {}, {{kThigh, "{L}Thigh{L}"}}}, "needs one side placeholder");
  fails({"a", {}, {{kHead, "{L}Head"}}}, "takes no side placeholder");
  fails({"a", {}, {{kHead, "Head"}, {kHead, "Skull"}}}, "named twice");
  fails({"a", {}, {{kHead, "Head"}, {kNeck, "he_ad"}}}, "names the same joint");
  fails({"a", {}, {{kHead, "::"}}}, "is empty");
  ASSERT_TRUE(naming.Add({"a", {}, {{kHead, "Head"}}}).ok());
  fails({"a", {}, {{kHead, "Skull"}}}, "exists");
  EXPECT_EQ(naming.dialects().size(), 1u);
}

TEST(Dialects, EverySampleSkeletonIsIdentified) {
  const auto files = test::SampleBvhFiles();
  if (files.empty()) GTEST_SKIP() << "no sample corpus at " << test::SamplesDir();
  const std::map<std::string, std::string> expected = {{"cmu", "cmu"},
                                                       {"cmu-3dsmax", "cmu-3dsmax"},
                                                       {"bandai1", "bandai-namco"},
                                                       {"misc", "biovision"}};
  for (const auto& file : files) {
    auto take = test::LoadTake(file);
    ASSERT_TRUE(take.ok()) << take.error().message;
    const auto it = expected.find(file.parent_path().filename().string());
    ASSERT_NE(it, expected.end()) << file;
    EXPECT_EQ(DialectOf(take->skeleton, JointNaming::Builtin()), it->second) << file;
  }
}

// Each built-in dialect's humanoid is identified as that dialect, and the finders take its legs,
// hands and head from the table. Where the generic name rules read the names too they agree;
// the table is what makes Daz Genesis 3/8 and 3ds Max Biped names known.
TEST(Dialects, HumanoidOfEachDialect) {
  const JointNaming& builtin = JointNaming::Builtin();
  const JointNaming generic_only;
  std::set<std::string> generic_unreadable;
  for (const JointDialect& dialect : builtin.dialects()) {
    const Skeleton s = test::Humanoid(dialect);
    EXPECT_EQ(DialectOf(s, builtin), dialect.name);
    auto body = FindBodyJoints(s);
    ASSERT_TRUE(body.ok()) << dialect.name << ": " << body.error().message;
    EXPECT_TRUE(body->feet.from_names && body->key.hands_from_names && body->key.head_from_name)
        << dialect.name;
    const auto expect = [&](int32_t joint, BodyPart part, Side side) {
      std::string name = "-";
      for (const auto& [p, n] : dialect.joints) {
        if (p == part) name = ExpandDialectName(dialect, n, side);
      }
      EXPECT_EQ(NameOf(s, joint), name) << dialect.name << " " << BodyPartName(part);
    };
    for (const auto& [side, leg, hand] :
         {std::tuple{Side::kLeft, body->feet.left, body->key.left_hand},
          std::tuple{Side::kRight, body->feet.right, body->key.right_hand}}) {
      expect(leg.hip, BodyPart::kThigh, side);
      expect(leg.foot, BodyPart::kFoot, side);
      expect(leg.toe, BodyPart::kToe, side);
      expect(hand, BodyPart::kHand, side);
    }
    expect(body->key.head, BodyPart::kHead, Side::kNone);
    expect(body->feet.pelvis, BodyPart::kPelvis, Side::kNone);

    auto generic = FindBodyJoints(s, generic_only);
    ASSERT_TRUE(generic.ok()) << dialect.name;  // the hierarchy fallback at worst
    if (!generic->feet.from_names || !generic->key.hands_from_names) {
      generic_unreadable.insert(dialect.name);
      continue;
    }
    EXPECT_EQ(generic->feet.left.hip, body->feet.left.hip) << dialect.name;
    EXPECT_EQ(generic->feet.left.foot, body->feet.left.foot) << dialect.name;
    EXPECT_EQ(generic->feet.left.toe, body->feet.left.toe) << dialect.name;
    EXPECT_EQ(generic->feet.right.foot, body->feet.right.foot) << dialect.name;
    EXPECT_EQ(generic->feet.pelvis, body->feet.pelvis) << dialect.name;
    EXPECT_EQ(generic->key.left_hand, body->key.left_hand) << dialect.name;
    EXPECT_EQ(generic->key.right_hand, body->key.right_hand) << dialect.name;
    EXPECT_EQ(generic->key.head, body->key.head) << dialect.name;
  }
  EXPECT_EQ(generic_unreadable, (std::set<std::string>{"daz-genesis", "3dsmax-biped"}));
}

// core/units.cpp recognises CMU's length unit by the CMU hip joints (core cannot read this
// table): both CMU dialects' hip_joint names must be the ones it looks for.
TEST(Dialects, CmuUnitFingerprintMatchesTheCmuDialects) {
  for (const char* name : {"cmu", "cmu-3dsmax"}) {
    const JointDialect& dialect = *JointNaming::Builtin().Find(name);
    const Skeleton s = test::Humanoid(dialect);
    std::vector<float> frames(s.channel_count() * 2, 0.0f);
    // A CMU-sized leg (0.42 + 0.42 + hip and toe ≈ 0.98 m) in CMU units (5.64 cm).
    RawSkeleton raw = s.ToRaw(0.0254 / 0.45);
    auto in_cmu_units = Skeleton::Build(raw);
    ASSERT_TRUE(in_cmu_units.ok());
    const Motion motion(2, s.channel_count(), 1.0 / 120, std::move(frames));
    const UnitDetection unit = DetectUnit(*in_cmu_units, motion);
    EXPECT_EQ(unit.unit, "cmu") << name << ": " << unit.method;
    EXPECT_NE(unit.method.find("CMU joint names"), std::string::npos) << unit.method;
  }
}

using Pairs = std::set<std::pair<std::string, std::string>>;

Pairs PairsOf(const JointMap& map) {
  return Pairs(map.joints.begin(), map.joints.end());
}

// The two joint maps synth/clip_library.cpp listed by hand before the table existed: the dialect
// join gives the same pairs (so the curated library retargets exactly as it did).
TEST(JointMaps, BetweenCorpusDialectsAsTheyWereListedByHand) {
  auto cmu = test::LoadTake(test::SamplePath("cmu/06_14.bvh"));
  auto bandai = test::LoadTake(test::SamplePath("bandai1/dataset-1_walk_normal_001.bvh"));
  auto max = test::LoadTake(test::SamplePath("cmu-3dsmax/131_01.bvh"));
  if (!cmu.ok() || !bandai.ok() || !max.ok()) GTEST_SKIP() << "sample corpus missing";
  Pairs bandai_pairs = {{"Hips", "Hips"},
                        {"Spine", "Spine"},
                        {"Chest", "Spine1"},
                        {"Neck", "Neck"},
                        {"Head", "Head"}};
  for (const auto& [b, c] : {std::pair{"L", "Left"}, std::pair{"R", "Right"}}) {
    for (const auto& [from, to] : {std::pair{"Shoulder_", "Shoulder"},
                                   {"UpperArm_", "Arm"},
                                   {"LowerArm_", "ForeArm"},
                                   {"Hand_", "Hand"},
                                   {"UpperLeg_", "UpLeg"},
                                   {"LowerLeg_", "Leg"},
                                   {"Foot_", "Foot"},
                                   {"Toes_", "ToeBase"}}) {
      bandai_pairs.insert({std::string(from) + b, c + std::string(to)});
    }
  }
  const Pairs max_pairs = {{"Hips", "Hips"},
                           {"LHipJoint", "LHipJoint"},
                           {"LeftHip", "LeftUpLeg"},
                           {"LeftKnee", "LeftLeg"},
                           {"LeftAnkle", "LeftFoot"},
                           {"LeftToe", "LeftToeBase"},
                           {"RHipJoint", "RHipJoint"},
                           {"RightHip", "RightUpLeg"},
                           {"RightKnee", "RightLeg"},
                           {"RightAnkle", "RightFoot"},
                           {"RightToe", "RightToeBase"},
                           {"lowerback", "LowerBack"},
                           {"Chest", "Spine"},
                           {"Chest2", "Spine1"},
                           {"lowerneck", "Neck"},
                           {"Neck", "Neck1"},
                           {"Head", "Head"},
                           {"LeftCollar", "LeftShoulder"},
                           {"LeftShoulder", "LeftArm"},
                           {"LeftElbow", "LeftForeArm"},
                           {"LeftWrist", "LeftHand"},
                           {"lhand", "LeftFingerBase"},
                           {"LFingers", "LeftHandIndex1"},
                           {"LThumb", "LThumb"},
                           {"RightCollar", "RightShoulder"},
                           {"RightShoulder", "RightArm"},
                           {"RightElbow", "RightForeArm"},
                           {"RightWrist", "RightHand"},
                           {"rhand", "RightFingerBase"},
                           {"RFingers", "RightHandIndex1"},
                           {"RThumb", "RThumb"}};
  auto from_bandai = JointMapBetween(bandai->skeleton, cmu->skeleton);
  ASSERT_TRUE(from_bandai.has_value());
  EXPECT_EQ(from_bandai->source_skeleton, "dialect:bandai-namco");
  EXPECT_EQ(PairsOf(*from_bandai), bandai_pairs);
  EXPECT_EQ(from_bandai->joints.size(), 21u);
  auto from_max = JointMapBetween(max->skeleton, cmu->skeleton);
  ASSERT_TRUE(from_max.has_value());
  EXPECT_EQ(PairsOf(*from_max), max_pairs);
  EXPECT_EQ(from_max->joints.size(), 31u);
}

TEST(JointMaps, UnknownDialectsHaveNoMap) {
  const Skeleton unreal = test::Humanoid(*JointNaming::Builtin().Find("unreal"));
  const Skeleton mixamo = test::Humanoid(*JointNaming::Builtin().Find("mixamo"));
  EXPECT_FALSE(JointMapBetween(unreal, mixamo, JointNaming()).has_value());
  auto map = JointMapBetween(unreal, mixamo);
  ASSERT_TRUE(map.has_value());
  EXPECT_EQ(map->joints.size(), 22u);  // the 14 parts both name, 8 of them per side
  EXPECT_NE(std::find(map->joints.begin(), map->joints.end(),
                      std::pair<std::string, std::string>{"ball_r", "RightToeBase"}),
            map->joints.end());
}

}  // namespace
}  // namespace mogra
