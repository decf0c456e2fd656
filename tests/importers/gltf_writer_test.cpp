#include "importers/gltf_writer.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include "body/body_mesh.h"
#include "core/fk.h"
#include "core/take.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "tests/importers/tiny_take.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

using test::TinyTake;

Skeleton BuildSkeleton(const RawSkeleton& raw) {
  auto skeleton = Skeleton::Build(raw);
  EXPECT_TRUE(skeleton.ok()) << skeleton.error().message;
  return *skeleton;
}

RawJoint Joint(std::string name, int32_t parent, glm::dvec3 offset,
               std::vector<ChannelType> channels = {
                   ChannelType::kZrotation, ChannelType::kXrotation, ChannelType::kYrotation}) {
  return RawJoint{std::move(name), parent, offset, std::move(channels), {}};
}

tinygltf::Model Load(const std::vector<unsigned char>& glb) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  EXPECT_TRUE(loader.LoadBinaryFromMemory(&model, &error, &warning, glb.data(),
                                          static_cast<unsigned>(glb.size())))
      << error;
  EXPECT_EQ(error, "");
  EXPECT_EQ(warning, "");
  return model;
}

tinygltf::Model WriteAndLoad(const Skeleton& skeleton, const Motion& motion,
                             const GltfOptions& options = {}) {
  auto glb = WriteGlb(skeleton, motion, options);
  EXPECT_TRUE(glb.ok()) << glb.error().message;
  return glb.ok() ? Load(*glb) : tinygltf::Model{};
}

// The writer packs every accessor tightly, so a plain copy reads it.
template <class T>
std::vector<T> Read(const tinygltf::Model& model, int accessor_index) {
  const tinygltf::Accessor& accessor = model.accessors.at(accessor_index);
  const tinygltf::BufferView& view = model.bufferViews.at(accessor.bufferView);
  const size_t components = tinygltf::GetNumComponentsInType(accessor.type);
  EXPECT_EQ(sizeof(T), tinygltf::GetComponentSizeInBytes(accessor.componentType));
  EXPECT_EQ(view.byteStride, 0u);
  std::vector<T> values(accessor.count * components);
  EXPECT_LE(values.size() * sizeof(T), view.byteLength);
  std::memcpy(values.data(),
              model.buffers[view.buffer].data.data() + view.byteOffset + accessor.byteOffset,
              values.size() * sizeof(T));
  return values;
}

const tinygltf::Animation& OnlyAnimation(const tinygltf::Model& model) {
  EXPECT_EQ(model.animations.size(), 1u);
  return model.animations.at(0);
}

// Output accessor of the channel animating `node`'s `path`, or -1.
int ChannelOutput(const tinygltf::Model& model, int node, const std::string& path) {
  const tinygltf::Animation& animation = OnlyAnimation(model);
  for (const auto& channel : animation.channels) {
    if (channel.target_node == node && channel.target_path == path) {
      return animation.samplers.at(channel.sampler).output;
    }
  }
  return -1;
}

// Global joint positions at `frame` from the file's own node TRS and animation.
std::vector<glm::vec3> GlbPositions(const tinygltf::Model& model, uint32_t joints, uint32_t frame) {
  std::vector<int> parent(joints, -1);
  std::vector<glm::vec3> translation(joints, glm::vec3(0.0f));
  std::vector<glm::quat> rotation(joints, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  for (uint32_t j = 0; j < joints; ++j) {
    const tinygltf::Node& node = model.nodes[j];
    for (int child : node.children) parent.at(child) = static_cast<int>(j);
    if (!node.translation.empty()) {
      translation[j] = glm::vec3(node.translation[0], node.translation[1], node.translation[2]);
    }
    if (int out = ChannelOutput(model, j, "translation"); out >= 0) {
      const auto values = Read<float>(model, out);
      translation[j] = glm::vec3(values[3 * frame], values[3 * frame + 1], values[3 * frame + 2]);
    }
    if (int out = ChannelOutput(model, j, "rotation"); out >= 0) {
      const auto v = Read<float>(model, out);
      rotation[j] = glm::quat(v[4 * frame + 3], v[4 * frame], v[4 * frame + 1], v[4 * frame + 2]);
    }
  }
  std::vector<glm::vec3> positions(joints);
  std::vector<glm::quat> global(joints);
  for (uint32_t j = 0; j < joints; ++j) {  // node order = joint order = parents first
    const int p = parent[j];
    positions[j] = p < 0 ? translation[j] : positions[p] + global[p] * translation[j];
    global[j] = p < 0 ? rotation[j] : global[p] * rotation[j];
  }
  return positions;
}

TEST(GltfWriterTest, NodesSkinAndSceneFollowTheSkeleton) {
  const Take take = TinyTake();
  const Skeleton& skeleton = take.skeleton;
  const uint32_t n = skeleton.joint_count();
  const tinygltf::Model model = WriteAndLoad(skeleton, take.motion, {.name = "tiny"});
  EXPECT_EQ(model.asset.generator, "mogra");
  EXPECT_EQ(model.asset.version, "2.0");
  ASSERT_EQ(model.nodes.size(), n + 2);
  for (uint32_t j = 0; j < n; ++j) {
    EXPECT_EQ(model.nodes[j].name, skeleton.name(j));
    EXPECT_TRUE(model.nodes[j].rotation.empty());
    EXPECT_EQ(model.nodes[j].mesh, -1);
  }
  const std::vector<double>& left_up_leg = model.nodes[3].translation;
  ASSERT_EQ(left_up_leg.size(), 3u);
  EXPECT_FLOAT_EQ(static_cast<float>(left_up_leg[0]), 0.1f);
  const tinygltf::Node& mesh_node = model.nodes[n];
  EXPECT_EQ(mesh_node.mesh, 0);
  EXPECT_EQ(mesh_node.skin, 0);
  EXPECT_TRUE(mesh_node.translation.empty() && mesh_node.rotation.empty());
  const tinygltf::Node& root = model.nodes[n + 1];
  EXPECT_EQ(root.name, "tiny");
  EXPECT_EQ(root.children, (std::vector<int>{0}));
  ASSERT_EQ(model.scenes.size(), 1u);
  EXPECT_EQ(model.scenes[0].nodes,
            (std::vector<int>{static_cast<int>(n + 1), static_cast<int>(n)}));

  ASSERT_EQ(model.skins.size(), 1u);
  ASSERT_EQ(model.skins[0].joints.size(), n);
  const auto ibm = Read<float>(model, model.skins[0].inverseBindMatrices);
  ASSERT_EQ(ibm.size(), 16u * n);
  // Head's rest global position is (0, 0.5, 0): 20 cm + 30 cm above the hips.
  EXPECT_FLOAT_EQ(ibm[16 * 2 + 13], -0.5f);
  for (uint32_t j = 0; j < n; ++j) {
    EXPECT_EQ(ibm[16 * j + 15], 1.0f);
    EXPECT_EQ(ibm[16 * j + 3], 0.0f);
  }
}

TEST(GltfWriterTest, AnimationHasSharedTimesAndOneChannelPerAnimatedProperty) {
  const Take take = TinyTake(5);
  const tinygltf::Model model = WriteAndLoad(take.skeleton, take.motion, {.name = "walk"});
  const tinygltf::Animation& animation = OnlyAnimation(model);
  EXPECT_EQ(animation.name, "walk");
  // 9 rotations, one translation (Hips is the only joint with position channels).
  ASSERT_EQ(animation.channels.size(), take.skeleton.joint_count() + 1);
  ASSERT_EQ(animation.samplers.size(), animation.channels.size());
  const int input = animation.samplers[0].input;
  for (const auto& sampler : animation.samplers) {
    EXPECT_EQ(sampler.input, input);
    EXPECT_EQ(sampler.interpolation, "LINEAR");
  }
  const auto times = Read<float>(model, input);
  ASSERT_EQ(times.size(), 5u);
  for (uint32_t f = 0; f < 5; ++f) {
    EXPECT_FLOAT_EQ(times[f], static_cast<float>(f * take.motion.frame_time()));
  }
  const tinygltf::Accessor& accessor = model.accessors[input];
  EXPECT_EQ(accessor.minValues, (std::vector<double>{0.0}));
  EXPECT_EQ(accessor.maxValues, (std::vector<double>{times.back()}));
  EXPECT_GE(ChannelOutput(model, 0, "translation"), 0);
  EXPECT_EQ(ChannelOutput(model, 1, "translation"), -1);
}

TEST(GltfWriterTest, RotationsAreLocalRotationsAsUnitQuaternions) {
  const Take take = TinyTake(4);
  const tinygltf::Model model = WriteAndLoad(take.skeleton, take.motion);
  for (uint32_t j = 0; j < take.skeleton.joint_count(); ++j) {
    const auto v = Read<float>(model, ChannelOutput(model, j, "rotation"));
    for (uint32_t f = 0; f < take.motion.frame_count(); ++f) {
      const glm::quat q(v[4 * f + 3], v[4 * f], v[4 * f + 1], v[4 * f + 2]);
      const glm::quat expected = LocalRotation(take.skeleton, j, take.motion.frame(f));
      EXPECT_NEAR(glm::length(q), 1.0f, 1e-6f);
      EXPECT_NEAR(std::abs(glm::dot(q, expected)), 1.0f, 1e-6f) << "joint " << j << " frame " << f;
    }
  }
}

TEST(GltfWriterTest, AnimatedHierarchyReproducesForwardKinematics) {
  const Take take = TinyTake(6);
  const Skeleton& skeleton = take.skeleton;
  const tinygltf::Model model = WriteAndLoad(skeleton, take.motion);
  std::vector<glm::vec3> positions(skeleton.joint_count());
  std::vector<glm::quat> rotations(skeleton.joint_count());
  for (uint32_t f = 0; f < take.motion.frame_count(); ++f) {
    ComputeGlobalPose(skeleton, take.motion.frame(f), positions, rotations);
    const auto glb = GlbPositions(model, skeleton.joint_count(), f);
    for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_NEAR(glb[j][axis], positions[j][axis], 1e-5f) << skeleton.name(j) << " frame " << f;
      }
    }
  }
}

TEST(GltfWriterTest, QuaternionSignIsContinuousAcrossFrames) {
  RawSkeleton raw;
  raw.joints.push_back(Joint("Spin", -1, {0, 0, 0}, {ChannelType::kYrotation}));
  const Skeleton skeleton = BuildSkeleton(raw);
  std::vector<float> values;
  for (int f = 0; f < 40; ++f) values.push_back(static_cast<float>(f * 20));  // 0..780 degrees
  const Motion motion(40, 1, 0.1, values);
  const tinygltf::Model model = WriteAndLoad(skeleton, motion);
  const auto v = Read<float>(model, ChannelOutput(model, 0, "rotation"));
  for (int f = 1; f < 40; ++f) {
    const float dot = v[4 * f] * v[4 * f - 4] + v[4 * f + 1] * v[4 * f - 3] +
                      v[4 * f + 2] * v[4 * f - 2] + v[4 * f + 3] * v[4 * f - 1];
    EXPECT_GT(dot, 0.0f) << "frame " << f;
  }
}

// The mesh is BuildBodyMesh's (body/body_mesh.h, tested there): one primitive per surface shown,
// all sharing one set of vertex accessors, each with its surface's material.
TEST(GltfWriterTest, MeshIsTheBodyMeshWithOnePrimitivePerSurface) {
  const Take take = TinyTake();
  const Skeleton& skeleton = take.skeleton;
  const BodyMesh body = BuildBodyMesh(skeleton, take.motion);
  const tinygltf::Model model = WriteAndLoad(skeleton, take.motion);
  ASSERT_EQ(model.meshes.size(), 1u);
  EXPECT_EQ(model.meshes[0].name, "body");
  size_t shown = 0, index_count = 0;
  for (const auto& triangles : body.triangles) shown += triangles.empty() ? 0 : 1;
  ASSERT_EQ(model.meshes[0].primitives.size(), shown);
  const tinygltf::Primitive& first = model.meshes[0].primitives[0];
  for (const tinygltf::Primitive& primitive : model.meshes[0].primitives) {
    EXPECT_EQ(primitive.mode, TINYGLTF_MODE_TRIANGLES);
    EXPECT_EQ(primitive.attributes, first.attributes);
    ASSERT_GE(primitive.material, 0);
    const std::string& surface = model.materials.at(primitive.material).name;
    EXPECT_TRUE(surface == "skin" || surface == "jersey" || surface == "shorts" ||
                surface == "shoes")
        << surface;
    index_count += model.accessors[primitive.indices].count;
  }
  EXPECT_EQ(model.materials.size(), shown);  // only the surfaces shown

  const auto positions = Read<float>(model, first.attributes.at("POSITION"));
  const auto normals = Read<float>(model, first.attributes.at("NORMAL"));
  const auto joints = Read<uint16_t>(model, first.attributes.at("JOINTS_0"));
  const auto weights = Read<float>(model, first.attributes.at("WEIGHTS_0"));
  const size_t vertices = positions.size() / 3;
  ASSERT_EQ(vertices, body.positions.size());
  size_t triangle_indices = 0;
  for (const auto& triangles : body.triangles) triangle_indices += triangles.size();
  EXPECT_EQ(index_count, triangle_indices);
  const tinygltf::Accessor& position_accessor = model.accessors[first.attributes.at("POSITION")];
  for (size_t v = 0; v < vertices; ++v) {
    const glm::vec3 normal(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
    EXPECT_NEAR(glm::length(normal), 1.0f, 1e-5f);
    EXPECT_NEAR(weights[4 * v] + weights[4 * v + 1] + weights[4 * v + 2] + weights[4 * v + 3], 1.0f,
                1e-6f);
    for (int k = 0; k < 4; ++k) EXPECT_LT(joints[4 * v + k], skeleton.joint_count());
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(positions[3 * v + axis], body.positions[v][axis]);
      EXPECT_GE(positions[3 * v + axis], position_accessor.minValues[axis]);
      EXPECT_LE(positions[3 * v + axis], position_accessor.maxValues[axis]);
    }
  }
  for (const tinygltf::Primitive& primitive : model.meshes[0].primitives) {
    for (uint16_t index : Read<uint16_t>(model, primitive.indices)) EXPECT_LT(index, vertices);
  }
  // The bounds are attained, not just respected: the feet's end sites reach lowest.
  EXPECT_LT(position_accessor.minValues[1], -0.94);
}

// A Bandai Namco-like rest pose (bones along +X) is not a bind pose: the body is built in a
// standing frame and the inverse bind matrices undo that frame's global transforms.
TEST(GltfWriterTest, InverseBindMatricesUndoTheBodysBindPose) {
  const Take take = TinyTake();
  const BodyMesh body = BuildBodyMesh(take.skeleton, take.motion);
  const tinygltf::Model model = WriteAndLoad(take.skeleton, take.motion);
  const auto ibm = Read<float>(model, model.skins.at(0).inverseBindMatrices);
  ASSERT_EQ(ibm.size(), 16u * take.skeleton.joint_count());
  for (uint32_t j = 0; j < take.skeleton.joint_count(); ++j) {
    glm::mat4 m;
    std::memcpy(&m[0][0], &ibm[16 * j], sizeof(m));
    const glm::vec3 back = glm::vec3(m * glm::vec4(body.bind_positions[j], 1.0f));
    EXPECT_NEAR(glm::length(back), 0.0f, 1e-5f) << take.skeleton.name(j);
  }
}

TEST(GltfWriterTest, BufferViewsAreAlignedAndTargeted) {
  const Take take = TinyTake();
  const tinygltf::Model model = WriteAndLoad(take.skeleton, take.motion);
  const tinygltf::Primitive& primitive = model.meshes.at(0).primitives.at(0);
  for (const auto& [name, accessor] : primitive.attributes) {
    EXPECT_EQ(model.bufferViews[model.accessors[accessor].bufferView].target,
              TINYGLTF_TARGET_ARRAY_BUFFER)
        << name;
  }
  EXPECT_EQ(model.bufferViews[model.accessors[primitive.indices].bufferView].target,
            TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  EXPECT_EQ(
      model.bufferViews[model.accessors[model.skins[0].inverseBindMatrices].bufferView].target, 0);
  for (const auto& sampler : OnlyAnimation(model).samplers) {
    EXPECT_EQ(model.bufferViews[model.accessors[sampler.input].bufferView].target, 0);
    EXPECT_EQ(model.bufferViews[model.accessors[sampler.output].bufferView].target, 0);
  }
  for (const auto& view : model.bufferViews) EXPECT_EQ(view.byteOffset % 4, 0u);
  ASSERT_EQ(model.buffers.size(), 1u);
  EXPECT_EQ(model.buffers[0].data.size() % 4, 0u);
}

TEST(GltfWriterTest, CoincidentJointsGetNoCapsule) {
  RawSkeleton raw;
  raw.joints.push_back(Joint("Root", -1, {0, 1, 0}));
  raw.joints.push_back(Joint("Twin", 0, {0, 0, 0}));  // same place as Root
  raw.joints.push_back(Joint("Tip", 1, {0, 0.5, 0}));
  const Skeleton skeleton = BuildSkeleton(raw);
  const Motion motion(2, skeleton.channel_count(), 0.5, std::vector<float>(2 * 9, 10.0f));
  const tinygltf::Model model = WriteAndLoad(skeleton, motion);
  const auto& primitive = model.meshes.at(0).primitives.at(0);
  EXPECT_EQ(model.accessors[primitive.attributes.at("POSITION")].count,
            BuildBodyMesh(skeleton, motion).positions.size());  // one capsule: Twin → Tip
  EXPECT_EQ(model.accessors[primitive.attributes.at("POSITION")].count, 52u);
}

TEST(GltfWriterTest, SingleJointWithoutBonesStillHasABoxAndAnimation) {
  RawSkeleton raw;
  raw.joints.push_back(Joint("Only", -1, {0, 0, 0}));
  const Skeleton skeleton = BuildSkeleton(raw);
  const Motion motion(1, 3, 1.0 / 30, {5.0f, 10.0f, 15.0f});
  const tinygltf::Model model = WriteAndLoad(skeleton, motion);
  EXPECT_EQ(model.nodes.size(), 3u);
  EXPECT_EQ(model.skins.at(0).joints.size(), 1u);
  EXPECT_EQ(model.accessors[model.meshes.at(0).primitives.at(0).attributes.at("POSITION")].count,
            24u);
  EXPECT_EQ(OnlyAnimation(model).channels.size(), 1u);
}

TEST(GltfWriterTest, MotionWithoutFramesHasNoAnimation) {
  const Take take = TinyTake();
  const Motion empty(0, take.skeleton.channel_count(), 0.1, {});
  const tinygltf::Model model = WriteAndLoad(take.skeleton, empty);
  EXPECT_TRUE(model.animations.empty());
  EXPECT_EQ(model.skins.size(), 1u);
}

TEST(GltfWriterTest, DeepChainIsWrittenWithoutRecursion) {
  constexpr uint32_t kJoints = 10000;
  RawSkeleton raw;
  raw.joints.push_back(Joint("J0", -1, {0, 0, 0}));
  for (uint32_t j = 1; j < kJoints; ++j) {
    raw.joints.push_back(Joint(std::string("J").append(std::to_string(j)),
                               static_cast<int32_t>(j - 1), {0, 0.01, 0}));
  }
  const Skeleton skeleton = BuildSkeleton(raw);
  const Motion motion(2, skeleton.channel_count(), 0.1,
                      std::vector<float>(2 * skeleton.channel_count(), 0.5f));
  const tinygltf::Model model = WriteAndLoad(skeleton, motion);
  ASSERT_EQ(model.nodes.size(), kJoints + 2);
  EXPECT_EQ(model.nodes[kJoints - 2].children, (std::vector<int>{kJoints - 1}));
  EXPECT_EQ(model.skins.at(0).joints.size(), kJoints);
  EXPECT_EQ(OnlyAnimation(model).channels.size(), kJoints);
}

TEST(GltfWriterTest, NamesThatAreNotUtf8AreRepaired) {
  RawSkeleton raw;
  raw.joints.push_back(Joint("H\xE9ros", -1, {0, 0, 0}));  // Latin-1 "Héros"
  const Skeleton skeleton = BuildSkeleton(raw);
  const Motion motion(1, 3, 0.1, {0.0f, 0.0f, 0.0f});
  const tinygltf::Model model = WriteAndLoad(skeleton, motion);
  EXPECT_EQ(model.nodes.at(0).name, "H\xEF\xBF\xBDros");
}

TEST(GltfWriterTest, MismatchedMotionIsRejected) {
  const Take take = TinyTake();
  const Motion wrong(1, 3, 0.1, {0.0f, 0.0f, 0.0f});
  auto glb = WriteGlb(take.skeleton, wrong);
  ASSERT_FALSE(glb.ok());
  EXPECT_EQ(glb.error().code, ErrorCode::kInvalidInput);
}

TEST(GltfWriterTest, FileMatchesBytesAndBadPathFails) {
  const Take take = TinyTake();
  test::TempDir dir;
  const auto path = dir / "tiny.glb";
  ASSERT_TRUE(WriteGltfFile(path.string(), take.skeleton, take.motion).ok());
  auto glb = WriteGlb(take.skeleton, take.motion);
  ASSERT_TRUE(glb.ok());
  EXPECT_EQ(test::ReadTextFile(path), std::string(glb->begin(), glb->end()));
  const Status bad =
      WriteGltfFile((dir / "missing" / "x.glb").string(), take.skeleton, take.motion);
  EXPECT_FALSE(bad.ok());
}

}  // namespace
}  // namespace mogra
