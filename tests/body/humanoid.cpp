#include "tests/body/humanoid.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

namespace mogra::test {
namespace {

struct Bone {
  BodyPart part;
  int parent;         // index into the template, -1 for the root
  glm::dvec3 offset;  // for the left side; mirrored in x for the right
};

// Parents before children; sided bones below an unsided parent are built once per side.
const std::vector<Bone>& Template() {
  using enum BodyPart;
  static const std::vector<Bone> bones = {
      {kPelvis, -1, {0, 0.95, 0}},  {kSpineLower, 0, {0, 0.1, 0}},
      {kSpineMid, 1, {0, 0.1, 0}},  {kChest, 2, {0, 0.1, 0}},
      {kNeck, 3, {0, 0.15, 0}},     {kNeckUpper, 4, {0, 0.05, 0}},
      {kHead, 5, {0, 0.1, 0}},      {kClavicle, 3, {0.05, 0.05, 0}},
      {kUpperArm, 7, {0.12, 0, 0}}, {kForearm, 8, {0.28, 0, 0}},
      {kHand, 9, {0.25, 0, 0}},     {kFingerBase, 10, {0.05, 0, 0}},
      {kFingers, 11, {0.04, 0, 0}}, {kThumb, 10, {0.02, 0, 0.03}},
      {kHipJoint, 0, {0, 0, 0}},    {kThigh, 14, {0.1, -0.05, 0}},
      {kShin, 15, {0, -0.42, 0}},   {kFoot, 16, {0, -0.42, 0}},
      {kToe, 17, {0, -0.05, 0.12}},
  };
  return bones;
}

std::optional<std::string> NameOf(const JointDialect& dialect, BodyPart part) {
  for (const auto& [p, name] : dialect.joints) {
    if (p == part) return name;
  }
  return std::nullopt;
}

}  // namespace

Skeleton Humanoid(const JointDialect& dialect, double scale) {
  const std::vector<Bone>& bones = Template();
  RawSkeleton raw;
  // Per template bone and side: the raw joint it became (or its nearest named ancestor's), and
  // the offset still to add to the next named joint below.
  std::vector<int32_t> joint[2];
  std::vector<glm::dvec3> carried[2];
  for (int s = 0; s < 2; ++s) {
    joint[s].assign(bones.size(), -1);
    carried[s].assign(bones.size(), glm::dvec3(0.0));
  }
  for (size_t b = 0; b < bones.size(); ++b) {
    const Bone& bone = bones[b];
    for (int s = 0; s < (IsSided(bone.part) ? 2 : 1); ++s) {
      const Side side = !IsSided(bone.part) ? Side::kNone : s == 0 ? Side::kLeft : Side::kRight;
      // An unsided parent of a sided bone is the same joint for both sides.
      const int ps = bone.parent >= 0 && IsSided(bones[size_t(bone.parent)].part) ? s : 0;
      const int32_t parent = bone.parent >= 0 ? joint[ps][size_t(bone.parent)] : -1;
      glm::dvec3 offset = bone.offset;
      if (s == 1) offset.x = -offset.x;
      if (bone.parent >= 0) offset += carried[ps][size_t(bone.parent)];
      const auto name = NameOf(dialect, bone.part);
      if (!name) {  // left out: the children hang from `parent`
        joint[s][b] = parent;
        carried[s][b] = offset;
        continue;
      }
      RawJoint j;
      j.name = ExpandDialectName(dialect, *name, side);
      j.parent = parent;
      j.offset = offset;
      if (parent < 0) {
        j.channels = {ChannelType::kXposition, ChannelType::kYposition, ChannelType::kZposition};
      }
      j.channels.insert(j.channels.end(), {ChannelType::kZrotation, ChannelType::kXrotation,
                                           ChannelType::kYrotation});
      raw.joints.push_back(std::move(j));
      joint[s][b] = static_cast<int32_t>(raw.joints.size() - 1);
    }
  }
  // Leaves get an end site.
  std::vector<bool> has_child(raw.joints.size(), false);
  for (const RawJoint& j : raw.joints) {
    if (j.parent >= 0) has_child[size_t(j.parent)] = true;
  }
  for (size_t j = 0; j < raw.joints.size(); ++j) {
    if (!has_child[j]) raw.joints[j].end_sites.push_back({0, -0.03, 0.05});
  }
  auto skeleton = Skeleton::Build(raw, scale);
  EXPECT_TRUE(skeleton.ok()) << dialect.name << ": " << skeleton.error().message;
  return skeleton.ok() ? std::move(*skeleton) : Skeleton();
}

}  // namespace mogra::test
