// Skeleton: validation errors, channel layout, lookups and the RawSkeleton round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/skeleton.h"

namespace mogra {
namespace {

using CT = ChannelType;

RawJoint Joint(std::string name, int32_t parent, glm::dvec3 offset,
               std::vector<ChannelType> channels = {}) {
  RawJoint joint;
  joint.name = std::move(name);
  joint.parent = parent;
  joint.offset = offset;
  joint.channels = std::move(channels);
  return joint;
}

// Hips (6 channels, interleaved) → Spine (ZXY) → Head (end site); Hips → Leg (0 channels) with
// two end sites.
RawSkeleton SmallSkeleton() {
  RawSkeleton raw;
  raw.joints.push_back(Joint("Hips", -1, {1.0, 90.0, -2.0},
                             {CT::kXposition, CT::kZrotation, CT::kYposition, CT::kXrotation,
                              CT::kZposition, CT::kYrotation}));
  raw.joints.push_back(
      Joint("Spine", 0, {0.0, 12.5, 0.25}, {CT::kZrotation, CT::kXrotation, CT::kYrotation}));
  raw.joints.push_back(Joint("Head", 1, {0.0, 20.0, 0.0}, {CT::kYrotation}));
  raw.joints.back().end_sites.push_back({0.0, 8.0, 1.0});
  raw.joints.push_back(Joint("Leg", 0, {-10.0, -3.0, 0.5}));
  raw.joints.back().end_sites.push_back({0.0, -40.0, 0.0});
  raw.joints.back().end_sites.push_back({0.0, -41.0, 12.0});
  return raw;
}

std::string ValidateMessage(const RawSkeleton& raw) {
  const Status status = Validate(raw);
  if (status.ok()) return "ok";
  EXPECT_EQ(status.error().code, ErrorCode::kInvalidInput);
  return status.error().message;
}

TEST(SkeletonValidate, AcceptsSmallSkeleton) {
  EXPECT_EQ(ValidateMessage(SmallSkeleton()), "ok");
}

TEST(SkeletonValidate, RejectsEmptySkeleton) {
  EXPECT_EQ(ValidateMessage(RawSkeleton{}), "skeleton has no joints");
  auto built = Skeleton::Build(RawSkeleton{});
  ASSERT_FALSE(built.ok());
  EXPECT_EQ(built.error().message, "skeleton has no joints");
}

TEST(SkeletonValidate, RejectsDuplicateNames) {
  RawSkeleton raw = SmallSkeleton();
  raw.joints[3].name = "Spine";
  EXPECT_EQ(ValidateMessage(raw), "joint 3 'Spine': duplicate joint name");
}

TEST(SkeletonValidate, RejectsEmptyName) {
  RawSkeleton raw = SmallSkeleton();
  raw.joints[2].name.clear();
  EXPECT_EQ(ValidateMessage(raw), "joint 2 '': empty name");
}

TEST(SkeletonValidate, RejectsRootWithParent) {
  RawSkeleton raw = SmallSkeleton();
  raw.joints[0].parent = 0;
  EXPECT_EQ(ValidateMessage(raw), "joint 0 'Hips': the first joint must be the root");
}

TEST(SkeletonValidate, RejectsParentAfterChild) {
  RawSkeleton raw = SmallSkeleton();
  raw.joints[1].parent = 2;  // Spine's parent would be Head, which comes later
  EXPECT_EQ(ValidateMessage(raw), "joint 1 'Spine': parent must be an earlier joint");
  raw.joints[1].parent = 1;  // itself
  EXPECT_EQ(ValidateMessage(raw), "joint 1 'Spine': parent must be an earlier joint");
  raw.joints[1].parent = -1;  // a second root
  EXPECT_EQ(ValidateMessage(raw), "joint 1 'Spine': parent must be an earlier joint");
  raw.joints[1].parent = 99;
  EXPECT_EQ(ValidateMessage(raw), "joint 1 'Spine': parent must be an earlier joint");
}

TEST(SkeletonValidate, RejectsSevenChannels) {
  RawSkeleton raw = SmallSkeleton();
  raw.joints[1].channels = {CT::kXposition, CT::kYposition, CT::kZposition, CT::kXrotation,
                            CT::kYrotation, CT::kZrotation, CT::kXrotation};
  EXPECT_EQ(ValidateMessage(raw), "joint 1 'Spine': more than 6 channels");
}

TEST(SkeletonValidate, RejectsRepeatedChannel) {
  RawSkeleton raw = SmallSkeleton();
  raw.joints[2].channels = {CT::kZrotation, CT::kXposition, CT::kZrotation};
  EXPECT_EQ(ValidateMessage(raw), "joint 2 'Head': channel Zrotation repeated");
}

TEST(SkeletonValidate, RejectsNonFiniteOffsets) {
  RawSkeleton raw = SmallSkeleton();
  raw.joints[1].offset.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValidateMessage(raw), "joint 1 'Spine': offset is not finite");
  raw = SmallSkeleton();
  raw.joints[0].offset.z = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(ValidateMessage(raw), "joint 0 'Hips': offset is not finite");
  raw = SmallSkeleton();
  raw.joints[3].end_sites[1].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValidateMessage(raw), "joint 3 'Leg': end site offset is not finite");
  auto built = Skeleton::Build(raw);
  ASSERT_FALSE(built.ok());
  EXPECT_EQ(built.error().message, "joint 3 'Leg': end site offset is not finite");
}

TEST(SkeletonBuild, RejectsBadUnitScale) {
  for (double scale : {0.0, -0.01, std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity()}) {
    auto built = Skeleton::Build(SmallSkeleton(), scale);
    ASSERT_FALSE(built.ok()) << scale;
    EXPECT_EQ(built.error().code, ErrorCode::kInvalidInput);
    EXPECT_EQ(built.error().message, "unit scale must be a positive number");
  }
}

// Bug: offsets that are finite as doubles but beyond float range (1e39) pass Validate and
// become infinite float offsets in the built skeleton.
TEST(SkeletonBuild, OffsetsBeyondFloatRange) {
  RawSkeleton raw = SmallSkeleton();
  raw.joints[1].offset.y = 1e39;
  auto built = Skeleton::Build(raw, 1.0);
  if (built.ok()) {
    EXPECT_TRUE(std::isfinite(built->offset(1).y))
        << "Build accepted OFFSET 1e39 as " << built->offset(1).y;
  } else {
    EXPECT_EQ(built.error().message.rfind("joint 1 'Spine': ", 0), 0u) << built.error().message;
  }
  // The same offset scaled down into float range is fine.
  auto scaled = Skeleton::Build(raw, 1e-10);
  ASSERT_TRUE(scaled.ok()) << scaled.error().message;
  EXPECT_FLOAT_EQ(scaled->offset(1).y, 1e29f);
}

TEST(SkeletonBuild, ChannelLayout) {
  auto built = Skeleton::Build(SmallSkeleton(), 0.01);
  ASSERT_TRUE(built.ok()) << built.error().message;
  const Skeleton& s = *built;
  EXPECT_EQ(s.joint_count(), 4u);
  EXPECT_EQ(s.channel_count(), 10u);
  EXPECT_EQ(s.parent(0), -1);
  EXPECT_EQ(s.parent(3), 0);
  EXPECT_EQ(std::vector<int32_t>(s.parents().begin(), s.parents().end()),
            (std::vector<int32_t>{-1, 0, 1, 0}));

  const JointChannels& hips = s.channels(0);
  EXPECT_EQ(hips.first, 0u);
  EXPECT_EQ(hips.count, 6);
  EXPECT_EQ(hips.position[0], 0);
  EXPECT_EQ(hips.position[1], 2);
  EXPECT_EQ(hips.position[2], 4);
  EXPECT_TRUE(hips.has_position());
  ASSERT_EQ(hips.rotation_count, 3);
  EXPECT_EQ(hips.rotation_axis[0], 2);  // Z
  EXPECT_EQ(hips.rotation_axis[1], 0);  // X
  EXPECT_EQ(hips.rotation_axis[2], 1);  // Y
  EXPECT_EQ(hips.rotation_column[0], 1);
  EXPECT_EQ(hips.rotation_column[1], 3);
  EXPECT_EQ(hips.rotation_column[2], 5);

  const JointChannels& spine = s.channels(1);
  EXPECT_EQ(spine.first, 6u);
  EXPECT_EQ(spine.count, 3);
  EXPECT_FALSE(spine.has_position());
  EXPECT_EQ(spine.rotation_count, 3);

  const JointChannels& head = s.channels(2);
  EXPECT_EQ(head.first, 9u);
  EXPECT_EQ(head.count, 1);
  EXPECT_EQ(head.rotation_count, 1);
  EXPECT_EQ(head.rotation_axis[0], 1);

  const JointChannels& leg = s.channels(3);
  EXPECT_EQ(leg.first, 10u);
  EXPECT_EQ(leg.count, 0);
  EXPECT_EQ(leg.rotation_count, 0);
  EXPECT_TRUE(s.channel_types(3).empty());

  ASSERT_EQ(s.channel_types(1).size(), 3u);
  EXPECT_EQ(s.channel_types(1)[0], CT::kZrotation);
  EXPECT_EQ(s.ChannelJoint(9), 2u);
  EXPECT_EQ(s.ChannelTypeAt(9), CT::kYrotation);
  EXPECT_EQ(s.ChannelJoint(4), 0u);
  EXPECT_EQ(s.ChannelTypeAt(4), CT::kZposition);

  // Offsets are scaled to metres.
  EXPECT_FLOAT_EQ(s.offset(0).y, 0.9f);
  EXPECT_FLOAT_EQ(s.offset(1).z, 0.0025f);
  ASSERT_EQ(s.end_sites().size(), 3u);
  EXPECT_EQ(s.end_sites()[0].parent, 2u);
  EXPECT_FLOAT_EQ(s.end_sites()[0].offset.y, 0.08f);
  EXPECT_EQ(s.end_sites()[2].parent, 3u);
  EXPECT_FLOAT_EQ(s.end_sites()[2].offset.z, 0.12f);
}

TEST(SkeletonBuild, ChannelNames) {
  auto built = Skeleton::Build(SmallSkeleton());
  ASSERT_TRUE(built.ok());
  const std::vector<std::string> expected = {
      "Hips.Xposition", "Hips.Zrotation",  "Hips.Yposition",  "Hips.Xrotation",  "Hips.Zposition",
      "Hips.Yrotation", "Spine.Zrotation", "Spine.Xrotation", "Spine.Yrotation", "Head.Yrotation"};
  ASSERT_EQ(built->channel_count(), expected.size());
  for (uint32_t c = 0; c < expected.size(); ++c) EXPECT_EQ(built->ChannelName(c), expected[c]);
}

TEST(SkeletonBuild, FindJoint) {
  auto built = Skeleton::Build(SmallSkeleton());
  ASSERT_TRUE(built.ok());
  EXPECT_EQ(built->FindJoint("Hips"), 0);
  EXPECT_EQ(built->FindJoint("Spine"), 1);
  EXPECT_EQ(built->FindJoint("Head"), 2);
  EXPECT_EQ(built->FindJoint("Leg"), 3);
  EXPECT_EQ(built->FindJoint("hips"), -1);  // exact, case-sensitive
  EXPECT_EQ(built->FindJoint("Hip"), -1);
  EXPECT_EQ(built->FindJoint(""), -1);
  EXPECT_EQ(built->name(2), "Head");
}

TEST(SkeletonBuild, ChannelTypeNames) {
  const char* names[] = {"Xposition", "Yposition", "Zposition",
                         "Xrotation", "Yrotation", "Zrotation"};
  for (uint8_t i = 0; i < 6; ++i) {
    const auto type = static_cast<ChannelType>(i);
    EXPECT_EQ(ChannelTypeName(type), names[i]);
    EXPECT_EQ(ParseChannelType(names[i]), type);
    EXPECT_EQ(IsPosition(type), i < 3);
    EXPECT_EQ(AxisOf(type), i % 3);
  }
  EXPECT_EQ(ParseChannelType("XROTATION"), CT::kXrotation);
  EXPECT_EQ(ParseChannelType("zPosition"), CT::kZposition);
  EXPECT_EQ(ParseChannelType("Wrotation"), std::nullopt);
  EXPECT_EQ(ParseChannelType("Xrot"), std::nullopt);
  EXPECT_EQ(ParseChannelType(""), std::nullopt);
}

TEST(SkeletonBuild, ToRawRoundTripWithScale) {
  const RawSkeleton original = SmallSkeleton();
  const double scale = 0.0254;
  auto built = Skeleton::Build(original, scale);
  ASSERT_TRUE(built.ok());
  const RawSkeleton back = built->ToRaw(scale);
  ASSERT_EQ(back.joints.size(), original.joints.size());
  for (size_t i = 0; i < original.joints.size(); ++i) {
    SCOPED_TRACE(original.joints[i].name);
    const RawJoint& a = original.joints[i];
    const RawJoint& b = back.joints[i];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.parent, a.parent);
    EXPECT_EQ(b.channels, a.channels);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(b.offset[k], a.offset[k], 1e-5 * (1 + std::abs(a.offset[k])));
    ASSERT_EQ(b.end_sites.size(), a.end_sites.size());
    for (size_t e = 0; e < a.end_sites.size(); ++e) {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.end_sites[e][k], a.end_sites[e][k], 1e-4);
    }
  }
  // In metres (the default) the offsets are the scaled ones.
  const RawSkeleton metres = built->ToRaw();
  EXPECT_NEAR(metres.joints[0].offset.y, 90.0 * scale, 1e-6);
  EXPECT_NEAR(metres.joints[3].end_sites[1].z, 12.0 * scale, 1e-6);
  // Building the round-tripped form again gives the same layout.
  auto rebuilt = Skeleton::Build(back, scale);
  ASSERT_TRUE(rebuilt.ok());
  EXPECT_EQ(rebuilt->channel_count(), built->channel_count());
  for (uint32_t c = 0; c < built->channel_count(); ++c) {
    EXPECT_EQ(rebuilt->ChannelName(c), built->ChannelName(c));
  }
}

}  // namespace
}  // namespace mogra
