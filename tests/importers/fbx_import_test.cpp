// FBX import (issue 20): the conversion of what assimp reads, and each refusal, on scenes built
// here (assimp's aiScene is a plain structure); Blender's real files are in the `blender` tests.
#include "importers/fbx_import.h"

#include <assimp/anim.h>
#include <assimp/metadata.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/fk.h"

namespace mogra {
namespace {

aiNode* AddChild(aiNode* parent, const std::string& name, aiVector3D translation,
                 aiVector3D scale = {1, 1, 1}) {
  auto* node = new aiNode(name);
  aiMatrix4x4::Translation(translation, node->mTransformation);
  aiMatrix4x4 s;
  aiMatrix4x4::Scaling(scale, s);
  node->mTransformation = node->mTransformation * s;
  node->mParent = parent;
  auto** children = new aiNode*[parent->mNumChildren + 1];
  for (unsigned i = 0; i < parent->mNumChildren; ++i) children[i] = parent->mChildren[i];
  children[parent->mNumChildren] = node;
  delete[] parent->mChildren;
  parent->mChildren = children;
  ++parent->mNumChildren;
  return node;
}

// RootNode → Armature (scale 100, Blender's) → Hips (1, 90, 0) → Knee (0, -45, 0) → Foot
// (0, -40, 0), in centimetres (UnitScaleFactor 1), Y up; one stack "Walk" moving Hips along x
// over 1 s at 10 keys per second, and turning Knee.
struct Scene {
  std::unique_ptr<aiScene> scene = std::make_unique<aiScene>();
  aiNode* armature = nullptr;
  aiNode* hips = nullptr;
  aiNode* knee = nullptr;
  aiNode* foot = nullptr;

  Scene() {
    scene->mRootNode = new aiNode("RootNode");
    armature = AddChild(scene->mRootNode, "Armature", {0, 0, 0}, {100, 100, 100});
    hips = AddChild(armature, "Hips", {0.01f, 0.9f, 0});
    knee = AddChild(hips, "Knee", {0, -0.45f, 0});
    foot = AddChild(knee, "Foot", {0, -0.4f, 0});  // still: a bone because it is no null
    foot->mMetaData = new aiMetadata();
    foot->mMetaData->Add("IsNull", false);
    armature->mMetaData = new aiMetadata();
    armature->mMetaData->Add("IsNull", true);
    scene->mMetaData = new aiMetadata();
    scene->mMetaData->Add("UnitScaleFactor", 1.0);
    scene->mMetaData->Add("UpAxis", int32_t{1});
    scene->mMetaData->Add("UpAxisSign", int32_t{1});
    scene->mMetaData->Add("FrontAxis", int32_t{2});
    scene->mMetaData->Add("FrontAxisSign", int32_t{1});
    scene->mMetaData->Add("CoordAxis", int32_t{0});
    scene->mMetaData->Add("CoordAxisSign", int32_t{1});
    auto* animation = new aiAnimation;
    animation->mName = aiString("Walk");
    animation->mTicksPerSecond = 10;
    animation->mDuration = 10;
    animation->mNumChannels = 2;
    animation->mChannels = new aiNodeAnim*[2];
    animation->mChannels[0] = Channel("Hips", true);
    animation->mChannels[1] = Channel("Knee", false);
    scene->mNumAnimations = 1;
    scene->mAnimations = new aiAnimation*[1];
    scene->mAnimations[0] = animation;
  }

  static aiNodeAnim* Channel(const char* name, bool moves) {
    auto* channel = new aiNodeAnim;
    channel->mNodeName = aiString(name);
    channel->mNumPositionKeys = moves ? 11 : 0;
    channel->mPositionKeys = moves ? new aiVectorKey[11] : nullptr;
    channel->mNumRotationKeys = 11;
    channel->mRotationKeys = new aiQuatKey[11];
    for (unsigned k = 0; k < 11; ++k) {
      if (moves) {
        channel->mPositionKeys[k] = aiVectorKey(k, aiVector3D(0.01f + 0.1f * k, 0.9f, 0));
      }
      const float angle = moves ? 0.0f : 0.05f * static_cast<float>(k);
      channel->mRotationKeys[k] = aiQuatKey(k, aiQuaternion(aiVector3D(1, 0, 0), angle));
    }
    return channel;
  }
};

glm::vec3 Position(const Take& take, const char* joint, uint32_t frame) {
  std::vector<glm::vec3> p(take.skeleton.joint_count());
  std::vector<glm::quat> r(p.size());
  ComputeGlobalPose(take.skeleton, take.motion.frame(frame), p, r);
  const int32_t j = take.skeleton.FindJoint(joint);
  EXPECT_GE(j, 0) << joint;
  return j >= 0 ? p[static_cast<size_t>(j)] : glm::vec3(NAN);
}

TEST(FbxImport, BonesUnitsAndStack) {
  Scene s;
  auto takes = TakesFromAssimpScene(*s.scene, "walk.fbx");
  ASSERT_TRUE(takes.ok()) << takes.error().message;
  ASSERT_EQ(takes->size(), 1u);
  const Take& take = takes->front();
  EXPECT_EQ(take.name, "walk");
  ASSERT_EQ(take.skeleton.joint_count(), 3u);  // Hips, Knee, Foot: the armature is no bone
  EXPECT_EQ(take.skeleton.name(0), "Hips");
  EXPECT_EQ(take.motion.frame_count(), 11u);
  EXPECT_DOUBLE_EQ(take.motion.frame_time(), 0.1);
  // Hips at (0.01 + 0.1 k, 0.9, 0) × 100 cm = metres × 100 / 100.
  EXPECT_NEAR(Position(take, "Hips", 10).x, 1.01f, 1e-5);
  EXPECT_NEAR(Position(take, "Hips", 10).y, 0.9f, 1e-5);
  // Knee turned 0.5 rad about x at frame 10: the foot 0.4 m below it, swung forward.
  const glm::vec3 knee = Position(take, "Knee", 10), foot = Position(take, "Foot", 10);
  EXPECT_NEAR(foot.y - knee.y, -0.4 * std::cos(0.5), 1e-5);
  EXPECT_NEAR(foot.z - knee.z, -0.4 * std::sin(0.5), 1e-5);
  EXPECT_NE(take.units.method.find("FBX UnitScaleFactor 1"), std::string::npos);
}

TEST(FbxImport, ZUpFilesTurnToYUp) {
  Scene s;
  s.scene->mMetaData->Set("UpAxis", int32_t{2});
  s.scene->mMetaData->Set("FrontAxis", int32_t{1});
  s.scene->mMetaData->Set("FrontAxisSign", int32_t{-1});
  auto takes = TakesFromAssimpScene(*s.scene, "zup.fbx");
  ASSERT_TRUE(takes.ok()) << takes.error().message;
  // File (x, y, z) is mogra (x, z, -y): Hips' file y of 0.9 m is mogra's -z.
  const glm::vec3 hips = Position(takes->front(), "Hips", 0);
  EXPECT_NEAR(hips.z, -0.9f, 1e-5);
  EXPECT_NEAR(hips.y, 0.0f, 1e-5);
}

// assimp keeps an FBX pre-rotation (and pivots, offsets, post-rotations) as helper nodes between
// a bone and its parent; they are folded into the bone, not joints of their own.
TEST(FbxImport, PreRotationHelpersAreFoldedIn) {
  Scene s;
  // Hips → Knee_$AssimpFbx$_PreRotation (90° about z) → Knee.
  auto* helper = new aiNode("Knee_$AssimpFbx$_PreRotation");
  helper->mTransformation =
      aiMatrix4x4(aiMatrix3x3(aiQuaternion(aiVector3D(0, 0, 1), 1.5707963f).GetMatrix()));
  helper->mParent = s.hips;
  helper->mNumChildren = 1;
  helper->mChildren = new aiNode* [1] { s.knee };
  s.knee->mParent = helper;
  s.hips->mChildren[0] = helper;
  auto takes = TakesFromAssimpScene(*s.scene, "pre.fbx");
  ASSERT_TRUE(takes.ok()) << takes.error().message;
  const Take& take = takes->front();
  EXPECT_EQ(take.skeleton.joint_count(), 3u);
  EXPECT_EQ(take.skeleton.FindJoint("Knee_$AssimpFbx$_PreRotation"), -1);
  // The knee's (0, -45 cm, 0) turned 90° about z: 45 cm along +x from the hips.
  const glm::vec3 hips = Position(take, "Hips", 0), knee = Position(take, "Knee", 0);
  EXPECT_NEAR(knee.x - hips.x, 0.45, 1e-5);
  EXPECT_NEAR(knee.y - hips.y, 0.0, 1e-5);
  // The foot follows the knee's pre-rotated frame too.
  const glm::vec3 foot = Position(take, "Foot", 0);
  EXPECT_NEAR(foot.x - knee.x, 0.4, 1e-5);
}

void ExpectRefused(const Scene& s, const std::string& expected) {
  auto takes = TakesFromAssimpScene(*s.scene, "bad.fbx");
  ASSERT_FALSE(takes.ok()) << "expected: " << expected;
  EXPECT_NE(takes.error().message.find(expected), std::string::npos) << takes.error().message;
  EXPECT_EQ(takes.error().message.rfind("bad.fbx: ", 0), 0u) << takes.error().message;
}

TEST(FbxImport, NonUniformScaleInTheBoneChainIsRefused) {
  Scene s;
  aiMatrix4x4 scale;
  aiMatrix4x4::Scaling(aiVector3D(1, 2, 1), scale);
  s.knee->mTransformation = s.knee->mTransformation * scale;
  ExpectRefused(s, "node 'Knee': non-uniform scale (1, 2, 1) in the bone chain: refused");
}

TEST(FbxImport, AnimatedNonUniformScaleIsRefused) {
  Scene s;
  aiNodeAnim* knee = s.scene->mAnimations[0]->mChannels[1];
  knee->mNumScalingKeys = 2;
  knee->mScalingKeys =
      new aiVectorKey[2]{aiVectorKey(0, aiVector3D(1, 1, 1)), aiVectorKey(10, aiVector3D(1, 3, 1))};
  ExpectRefused(s, "animation stack 'Walk', node 'Knee': non-uniform scale");
}

TEST(FbxImport, ShearIsRefused) {
  Scene s;
  s.knee->mTransformation.a2 = 0.5f;  // x picks up y: a shear
  ExpectRefused(s, "node 'Knee': its transform shears");
}

TEST(FbxImport, MissingBonesAreRefused) {
  Scene s;
  s.scene->mAnimations[0]->mChannels[1]->mNodeName = aiString("LeftKnee");
  ExpectRefused(s, "animation stack 'Walk': moves bone 'LeftKnee', which is not in the file");
}

TEST(FbxImport, SharedNamesAreRefused) {
  Scene s;
  AddChild(s.foot, "Knee", {0, -0.1f, 0});
  ExpectRefused(s, "moves 'Knee', a name several nodes share");
}

TEST(FbxImport, InheritTypeUnderAScaledParentIsRefused) {
  Scene s;
  s.hips->mMetaData = new aiMetadata();
  s.hips->mMetaData->Add("InheritType", int32_t{2});
  ExpectRefused(s, "node 'Hips': inherit type Rrs (2) under the scaled node 'Armature'");
}

TEST(FbxImport, GeometricTransformAboveABoneIsRefused) {
  Scene s;
  // assimp's helper chain for a bone with a geometric translation that has a bone below it.
  aiNode* helper = AddChild(s.knee, "Knee_$AssimpFbx$_GeometricTranslation", {0, 0, 0.1f});
  AddChild(helper, "Toe", {0, -0.1f, 0});
  auto* channel = Scene::Channel("Toe", false);
  aiAnimation* animation = s.scene->mAnimations[0];
  auto** channels =
      new aiNodeAnim* [3] { animation->mChannels[0], animation->mChannels[1], channel };
  delete[] animation->mChannels;
  animation->mChannels = channels;
  animation->mNumChannels = 3;
  ExpectRefused(s, "node 'Knee': a geometric transform (GeometricTranslation) above a bone");
}

TEST(FbxImport, LeftHandedAxesAreRefused) {
  Scene s;
  s.scene->mMetaData->Set("CoordAxisSign", int32_t{-1});
  ExpectRefused(s, "GlobalSettings: a left-handed axis system");
}

// Damaged binary records are refused by the preflight (importers/fbx_preflight.h), with the byte;
// what passes it and still is not FBX gets assimp's own reason.
TEST(FbxImport, GarbageIsRefusedWithAReason) {
  constexpr char kGarbage[] = "Kaydara FBX Binary  \x00\x1a\x00 this is not really an FBX file";
  const std::string binary(kGarbage, sizeof kGarbage - 1);
  auto takes = ImportFbx({reinterpret_cast<const unsigned char*>(binary.data()), binary.size()},
                         "garbage.fbx");
  ASSERT_FALSE(takes.ok());
  EXPECT_EQ(takes.error().message.rfind("garbage.fbx: byte 27: the record ends at byte", 0), 0u)
      << takes.error().message;
  const std::string text = "this is not an FBX file either";
  takes =
      ImportFbx({reinterpret_cast<const unsigned char*>(text.data()), text.size()}, "garbage.fbx");
  ASSERT_FALSE(takes.ok());
  EXPECT_EQ(takes.error().message.rfind("garbage.fbx: not an FBX file assimp can read", 0), 0u)
      << takes.error().message;
  auto empty = ImportFbx({}, "empty.fbx");
  ASSERT_FALSE(empty.ok());
}

}  // namespace
}  // namespace mogra
