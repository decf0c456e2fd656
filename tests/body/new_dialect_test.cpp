// A new skeleton dialect is taught in one place: its names, added once to a JointNaming, reach
// the leg finder, contacts, key joints, boundary features and joint maps. The proof: a real CMU
// take renamed joint by joint into the new dialect gives exactly the joints, contacts and
// features of the original; without the dialect the same take falls back to the hierarchy and
// the rest pose. A dialect of the built-in table (Daz Genesis 8) reaches label features too.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "annotate/knn_labels.h"
#include "body/body_joints.h"
#include "body/contacts.h"
#include "body/dialects.h"
#include "body/joint_maps.h"
#include "synth/boundary_features.h"
#include "tests/support/sample_takes.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

// A made-up rig whose names no generic rule reads ("Drumstick" is no thigh, "Mitt" no hand),
// with a prefix before every name.
JointDialect CritterRig() {
  using enum BodyPart;
  return {"critter",
          {"crt_"},
          {{kPelvis, "Haunches"},
           {kSpineLower, "Back1"},
           {kSpineMid, "Back2"},
           {kChest, "Back3"},
           {kNeck, "Nape1"},
           {kNeckUpper, "Nape2"},
           {kHead, "Noggin"},
           {kHipJoint, "{L}_Socket"},
           {kThigh, "{L}_Drumstick"},
           {kShin, "{L}_Hock"},
           {kFoot, "{L}_Paw"},
           {kToe, "{L}_Claw"},
           {kClavicle, "{L}_Yoke"},
           {kUpperArm, "{L}_Wing"},
           {kForearm, "{L}_Flipper"},
           {kHand, "{L}_Mitt"},
           {kFingerBase, "{L}_Knuckle"},
           {kFingers, "{L}_Digit"},
           {kThumb, "{L}_Pollex"}}};
}

// `take` (of a built-in dialect) with every joint of a part renamed to `dialect`'s name of it;
// joints of parts `dialect` does not name keep their names.
Take Renamed(const Take& take, const JointDialect& dialect) {
  const auto match = JointNaming::Builtin().Identify(take.skeleton);
  EXPECT_TRUE(match.has_value());
  RawSkeleton raw = take.skeleton.ToRaw();
  if (match) {
    for (const auto& [part, name] : dialect.joints) {
      for (const Side side : {Side::kLeft, Side::kRight}) {
        if (side == Side::kRight && !IsSided(part)) continue;
        const Side named = IsSided(part) ? side : Side::kNone;
        const int32_t j = match->joint(part, named);
        if (j >= 0)
          raw.joints[static_cast<size_t>(j)].name = ExpandDialectName(dialect, name, named);
      }
    }
  }
  auto skeleton = Skeleton::Build(raw);
  EXPECT_TRUE(skeleton.ok()) << skeleton.error().message;
  Take out;
  out.name = take.name + "-" + dialect.name;
  out.skeleton = skeleton.ok() ? std::move(*skeleton) : Skeleton();
  out.motion = take.motion;
  return out;
}

void ExpectSameJoints(const BodyJoints& a, const BodyJoints& b) {
  EXPECT_EQ(a.feet.pelvis, b.feet.pelvis);
  for (const auto& [la, lb] : {std::pair{a.feet.left, b.feet.left}, {a.feet.right, b.feet.right}}) {
    EXPECT_EQ(la.hip, lb.hip);
    EXPECT_EQ(la.foot, lb.foot);
    EXPECT_EQ(la.toe, lb.toe);
  }
  EXPECT_EQ(a.key.left_hand, b.key.left_hand);
  EXPECT_EQ(a.key.right_hand, b.key.right_hand);
  EXPECT_EQ(a.key.head, b.key.head);
  EXPECT_TRUE(b.feet.from_names && b.key.hands_from_names && b.key.head_from_name);
}

void ExpectSameContacts(const Take& original, const FootJoints& original_feet, const Take& renamed,
                        const FootJoints& renamed_feet) {
  auto a = DetectContacts(original, original_feet);
  auto b = DetectContacts(renamed, renamed_feet);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_FALSE(a->left.intervals.empty());
  EXPECT_EQ(a->left.intervals, b->left.intervals);
  EXPECT_EQ(a->right.intervals, b->right.intervals);
  EXPECT_EQ(a->ground, b->ground);
}

void ExpectSameBoundaryFeatures(const Take& original, const BodyJoints& original_joints,
                                const Take& renamed, const BodyJoints& renamed_joints) {
  const uint32_t frames = original.motion.frame_count();
  const std::vector<ClipRange> ranges = {{0, 40}, {40, 97}, {frames - 30, frames}};
  const size_t n = ranges.size() * kBoundaryDimension;
  std::vector<float> starts(n), ends(n), renamed_starts(n), renamed_ends(n);
  ASSERT_TRUE(ComputeBoundaryFeatures(original, original_joints, ranges, {}, starts, ends).ok());
  ASSERT_TRUE(
      ComputeBoundaryFeatures(renamed, renamed_joints, ranges, {}, renamed_starts, renamed_ends)
          .ok());
  EXPECT_EQ(starts, renamed_starts);  // bit for bit: the same joints of the same motion
  EXPECT_EQ(ends, renamed_ends);
}

TEST(NewDialect, TaughtOnceReachesContactsKeyJointsAndBoundaryFeatures) {
  auto cmu = test::LoadTake(test::SamplePath("cmu/06_03.bvh"));
  if (!cmu.ok()) GTEST_SKIP() << "sample missing: cmu/06_03.bvh";
  const Take critter = Renamed(*cmu, CritterRig());
  ASSERT_EQ(critter.skeleton.name(0), "crt_Haunches");

  // Not taught: the legs come from the hierarchy, the hands from the rest pose.
  auto untaught = FindBodyJoints(critter.skeleton);
  ASSERT_TRUE(untaught.ok()) << untaught.error().message;
  EXPECT_FALSE(untaught->feet.from_names);
  EXPECT_FALSE(untaught->key.hands_from_names);
  EXPECT_FALSE(untaught->key.head_from_name);

  // Taught once.
  JointNaming naming = JointNaming::Builtin();
  ASSERT_TRUE(naming.Add(CritterRig()).ok());

  auto original = FindBodyJoints(cmu->skeleton);
  auto taught = FindBodyJoints(critter.skeleton, naming);
  ASSERT_TRUE(original.ok() && taught.ok());
  ExpectSameJoints(*original, *taught);
  EXPECT_EQ(critter.skeleton.name(static_cast<uint32_t>(taught->feet.left.foot)), "crt_L_Paw");
  EXPECT_EQ(critter.skeleton.name(static_cast<uint32_t>(taught->key.right_hand)), "crt_R_Mitt");
  ExpectSameContacts(*cmu, original->feet, critter, taught->feet);
  ExpectSameBoundaryFeatures(*cmu, *original, critter, *taught);

  // Retargeting between the new dialect and a known one, joint for joint.
  auto map = JointMapBetween(critter.skeleton, cmu->skeleton, naming);
  ASSERT_TRUE(map.has_value());
  EXPECT_EQ(map->source_skeleton, "dialect:critter");
  EXPECT_EQ(map->joints.size(), cmu->skeleton.joint_count());
  for (const auto& [from, to] : map->joints) {
    EXPECT_EQ(critter.skeleton.FindJoint(from), cmu->skeleton.FindJoint(to)) << from << " " << to;
  }
}

// Daz Genesis 8 is in the built-in table (its "lThighBend" is no name the generic rules read):
// with no JointNaming passed anywhere, every consumer of body joints reads it, label features
// (annotate/knn_labels.h) included.
TEST(NewDialect, BuiltinDazGenesisReachesEveryConsumer) {
  auto cmu = test::LoadTake(test::SamplePath("cmu/06_03.bvh"));
  if (!cmu.ok()) GTEST_SKIP() << "sample missing: cmu/06_03.bvh";
  const Take daz = Renamed(*cmu, *JointNaming::Builtin().Find("daz-genesis"));
  ASSERT_GE(daz.skeleton.FindJoint("lThighBend"), 0);
  auto original = FindBodyJoints(cmu->skeleton);
  auto renamed = FindBodyJoints(daz.skeleton);
  ASSERT_TRUE(original.ok() && renamed.ok());
  ExpectSameJoints(*original, *renamed);
  ExpectSameContacts(*cmu, original->feet, daz, renamed->feet);
  ExpectSameBoundaryFeatures(*cmu, *original, daz, *renamed);
  const std::vector<ClipRange> clips = {{0, 60}, {60, 150}};
  auto a = ClipFeatures(*cmu, original->feet, clips);
  auto b = ClipFeatures(daz, renamed->feet, clips);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
}

}  // namespace
}  // namespace mogra
