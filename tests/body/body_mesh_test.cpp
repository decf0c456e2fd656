// BuildBodyMesh: a closed, outward-facing, well-weighted body for a humanoid of every built-in
// dialect, for real CMU and Bandai Namco takes (its box matching the skeleton's at real frames),
// and per-bone capsules for a skeleton without a body.
#include "body/body_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include <glm/geometric.hpp>

#include "body/body_joints.h"
#include "core/fk.h"
#include "core/skeleton_tree.h"
#include "tests/body/humanoid.h"
#include "tests/support/sample_takes.h"

namespace mogra {
namespace {

struct Box {
  glm::vec3 lo{INFINITY}, hi{-INFINITY};
  void Add(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
};

size_t TriangleCount(const BodyMesh& mesh) {
  size_t n = 0;
  for (const auto& t : mesh.triangles) n += t.size() / 3;
  return n;
}

// Finite, unit normals, valid joints, weights in [0, 1] summing to 1 with at most 4 influences,
// valid non-degenerate triangles whose winding agrees with the vertex normals, and, once
// vertices at the same place are welded, a closed surface (every edge used once each way) of
// positive volume.
void ExpectWellFormed(const BodyMesh& mesh, const Skeleton& skeleton) {
  const size_t n = mesh.positions.size();
  ASSERT_GT(n, 0u);
  ASSERT_EQ(mesh.normals.size(), n);
  ASSERT_EQ(mesh.joints.size(), 4 * n);
  ASSERT_EQ(mesh.weights.size(), 4 * n);
  ASSERT_EQ(mesh.bind_positions.size(), skeleton.joint_count());
  ASSERT_EQ(mesh.bind_rotations.size(), skeleton.joint_count());
  size_t bad_normals = 0, bad_weights = 0, bad_joints = 0;
  for (size_t v = 0; v < n; ++v) {
    const glm::vec3& p = mesh.positions[v];
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << "vertex " << v;
    if (std::abs(glm::length(mesh.normals[v]) - 1.0f) > 1e-4f) ++bad_normals;
    float sum = 0.0f;
    for (int k = 0; k < 4; ++k) {
      const float w = mesh.weights[4 * v + k];
      if (!(w >= 0.0f && w <= 1.0f)) ++bad_weights;
      sum += w;
      if (mesh.joints[4 * v + k] >= skeleton.joint_count()) ++bad_joints;
    }
    if (std::abs(sum - 1.0f) > 1e-5f) ++bad_weights;
  }
  EXPECT_EQ(bad_normals, 0u);
  EXPECT_EQ(bad_weights, 0u);
  EXPECT_EQ(bad_joints, 0u);

  std::map<std::tuple<long, long, long>, uint32_t> weld;
  const auto welded = [&](uint32_t v) {
    const glm::vec3& p = mesh.positions[v];
    const auto key =
        std::make_tuple(std::lround(p.x * 1e5), std::lround(p.y * 1e5), std::lround(p.z * 1e5));
    return weld.emplace(key, static_cast<uint32_t>(weld.size())).first->second;
  };
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  size_t degenerate = 0, against_normals = 0;
  double volume = 0.0;
  for (const auto& triangles : mesh.triangles) {
    ASSERT_EQ(triangles.size() % 3, 0u);
    for (size_t t = 0; t < triangles.size(); t += 3) {
      const uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
      ASSERT_LT(std::max({a, b, c}), n);
      const glm::vec3 &pa = mesh.positions[a], &pb = mesh.positions[b], &pc = mesh.positions[c];
      const glm::vec3 normal = glm::cross(pb - pa, pc - pa);
      if (!(glm::length(normal) > 1e-9f)) ++degenerate;
      if (glm::dot(normal, mesh.normals[a] + mesh.normals[b] + mesh.normals[c]) <= 0.0f) {
        ++against_normals;
      }
      volume += glm::dot(glm::dvec3(pa), glm::cross(glm::dvec3(pb), glm::dvec3(pc))) / 6.0;
      const uint32_t wa = welded(a), wb = welded(b), wc = welded(c);
      ++directed[{wa, wb}];
      ++directed[{wb, wc}];
      ++directed[{wc, wa}];
    }
  }
  EXPECT_EQ(degenerate, 0u);
  EXPECT_EQ(against_normals, 0u);
  // Closed pieces (tubes, boxes; two boxes may share a face) use each edge as often one way as
  // the other; an open boundary or a flipped triangle does not.
  size_t open_edges = 0;
  for (const auto& [edge, count] : directed) {
    const auto back = directed.find({edge.second, edge.first});
    if (back == directed.end() || back->second != count) ++open_edges;
  }
  EXPECT_EQ(open_edges, 0u) << "of " << directed.size() << " directed edges";
  EXPECT_GT(volume, 0.0);
}

// The skinned mesh at a frame: linear blend skinning with the frame's global joint transforms.
std::vector<glm::vec3> Skinned(const BodyMesh& mesh, const Skeleton& skeleton,
                               std::span<const glm::vec3> positions,
                               std::span<const glm::quat> rotations) {
  std::vector<glm::vec3> out(mesh.positions.size(), glm::vec3(0.0f));
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    for (int k = 0; k < 4; ++k) {
      const float w = mesh.weights[4 * v + k];
      if (w == 0.0f) continue;
      const uint16_t j = mesh.joints[4 * v + k];
      const glm::vec3 local =
          glm::conjugate(mesh.bind_rotations[j]) * (mesh.positions[v] - mesh.bind_positions[j]);
      out[v] += w * (positions[j] + rotations[j] * local);
    }
  }
  (void)skeleton;
  return out;
}

// The body's extent at a frame: every joint and end site from the pelvis down (Bandai Namco's
// root joint_Root stays on the floor at the origin while the body walks away).
Box SkeletonBox(const Skeleton& skeleton, std::span<const glm::vec3> positions,
                std::span<const glm::quat> rotations) {
  auto body = FindBodyJoints(skeleton);
  EXPECT_TRUE(body.ok());
  const int32_t pelvis = body.ok() ? body->feet.pelvis : 0;
  Box box;
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    if (IsInSubtree(skeleton, static_cast<int32_t>(j), pelvis)) box.Add(positions[j]);
  }
  std::vector<glm::vec3> ends(skeleton.end_sites().size());
  ComputeEndSitePositions(skeleton, positions, rotations, ends);
  for (size_t e = 0; e < ends.size(); ++e) {
    if (IsInSubtree(skeleton, static_cast<int32_t>(skeleton.end_sites()[e].parent), pelvis)) {
      box.Add(ends[e]);
    }
  }
  return box;
}

// At frames across the take, the skinned body's box against the skeleton's, in the body's
// frame (x lateral, y up, z forward are world axes here): the body covers every joint but for a
// few centimetres, and reaches past the skeleton by what flesh adds (limb radii, hands, feet,
// the skull above a head joint) and no more.
void ExpectBoxMatchesSkeleton(const Take& take, const BodyMesh& mesh, const char* what) {
  const Skeleton& skeleton = take.skeleton;
  const uint32_t frames = take.motion.frame_count();
  std::vector<glm::vec3> positions(skeleton.joint_count());
  std::vector<glm::quat> rotations(skeleton.joint_count());
  float worst_below = 0.0f, worst_above_sides = 0.0f, worst_top = 0.0f, worst_uncovered = 0.0f;
  for (uint32_t f : {0u, frames / 3, 2 * frames / 3, frames - 1}) {
    ComputeGlobalPose(skeleton, take.motion.frame(f), positions, rotations);
    const Box joints = SkeletonBox(skeleton, positions, rotations);
    Box body;
    for (const glm::vec3& p : Skinned(mesh, skeleton, positions, rotations)) body.Add(p);
    // How far the body reaches past the skeleton on each side (negative: falls short).
    const glm::vec3 below = joints.lo - body.lo, above = body.hi - joints.hi;
    std::printf(
        "%s frame %u: body past skeleton  -x %.3f +x %.3f  -y %.3f +y %.3f  -z %.3f "
        "+z %.3f m\n",
        what, f, below.x, above.x, below.y, above.y, below.z, above.z);
    worst_uncovered =
        std::max({worst_uncovered, -below.x, -below.y, -below.z, -above.x, -above.y, -above.z});
    worst_below = std::max(worst_below, below.y);
    worst_above_sides = std::max({worst_above_sides, below.x, above.x, below.z, above.z});
    worst_top = std::max(worst_top, above.y);
  }
  EXPECT_LE(worst_uncovered, 0.03f) << what << ": a joint sticks out of the body";
  EXPECT_LE(worst_below, 0.05f) << what << ": the soles sink below the feet";
  EXPECT_LE(worst_above_sides, 0.15f) << what << ": the body is wider than its limbs";
  EXPECT_LE(worst_top, 0.22f) << what << ": the head is too tall";
}

TEST(BodyMeshTest, EveryDialectsHumanoidGetsAWellFormedBody) {
  for (const JointDialect& dialect : JointNaming::Builtin().dialects()) {
    SCOPED_TRACE(dialect.name);
    const Skeleton skeleton = test::Humanoid(dialect);
    const Motion none(0, skeleton.channel_count(), 1.0 / 30, {});
    const BodyMesh mesh = BuildBodyMesh(skeleton, none);
    EXPECT_TRUE(mesh.from_body_parts);
    EXPECT_TRUE(mesh.bind_is_rest);
    ExpectWellFormed(mesh, skeleton);
    EXPECT_GT(mesh.positions.size(), 1500u);
    EXPECT_LT(mesh.positions.size(), 5000u);
    for (size_t k = 0; k < kBodySurfaceCount; ++k) {
      EXPECT_FALSE(mesh.triangles[k].empty()) << BodySurfaceName(static_cast<BodySurface>(k));
    }
  }
}

TEST(BodyMeshTest, KneesAndElbowsBlendTheirTwoJoints) {
  const Skeleton skeleton = test::Humanoid(*JointNaming::Builtin().Find("cmu"));
  const BodyMesh mesh = BuildBodyMesh(skeleton, Motion(0, skeleton.channel_count(), 0.1, {}));
  const auto joint = [&](const char* name) {
    for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
      if (skeleton.name(j) == name) return static_cast<uint16_t>(j);
    }
    ADD_FAILURE() << name;
    return uint16_t{0};
  };
  // Across each knee and elbow, vertices share the two joints with weights strictly between 0
  // and 1, and they sit near that joint.
  for (auto [upper, lower] :
       {std::pair{"LeftUpLeg", "LeftLeg"}, std::pair{"RightArm", "RightForeArm"}}) {
    const uint16_t a = joint(upper), b = joint(lower);
    size_t blended = 0;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const uint16_t j0 = mesh.joints[4 * v], j1 = mesh.joints[4 * v + 1];
      const float w1 = mesh.weights[4 * v + 1];
      if (!((j0 == a && j1 == b) || (j0 == b && j1 == a)) || !(w1 > 0.0f && w1 < 1.0f)) continue;
      ++blended;
      EXPECT_LT(glm::distance(mesh.positions[v], mesh.bind_positions[b]), 0.12f) << upper;
    }
    EXPECT_GE(blended, 3u * 14u) << upper << " → " << lower;  // three rings or more
  }
  size_t three_or_more = 0;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    if (mesh.weights[4 * v + 2] != 0.0f || mesh.weights[4 * v + 3] != 0.0f) ++three_or_more;
  }
  EXPECT_EQ(three_or_more, 0u);
}

TEST(BodyMeshTest, SizesScaleWithTheSkeleton) {
  const JointDialect& cmu = *JointNaming::Builtin().Find("cmu");
  const Skeleton adult = test::Humanoid(cmu);
  const Skeleton small_one = test::Humanoid(cmu, 0.7);
  const Skeleton* child = &small_one;
  const BodyMesh big = BuildBodyMesh(adult, Motion(0, adult.channel_count(), 0.1, {}));
  const BodyMesh small = BuildBodyMesh(*child, Motion(0, child->channel_count(), 0.1, {}));
  ASSERT_EQ(big.positions.size(), small.positions.size());
  for (size_t v = 0; v < big.positions.size(); v += 97) {
    EXPECT_NEAR(glm::length(small.positions[v]), 0.7f * glm::length(big.positions[v]), 1e-4f);
  }
}

TEST(BodyMeshTest, SkeletonWithoutABodyGetsOneCapsulePerBone) {
  RawSkeleton raw;  // a tail: four joints in a row and an end site
  for (int k = 0; k < 4; ++k) {
    RawJoint joint;
    joint.name = "Link" + std::to_string(k);
    joint.parent = k - 1;
    joint.offset = k == 0 ? glm::dvec3(0.0) : glm::dvec3(0.3, 0.1, 0.0);
    joint.channels = {ChannelType::kZrotation, ChannelType::kXrotation, ChannelType::kYrotation};
    if (k == 3) joint.end_sites.push_back(glm::dvec3(0.2, 0.0, 0.0));
    raw.joints.push_back(joint);
  }
  auto skeleton = Skeleton::Build(raw);
  ASSERT_TRUE(skeleton.ok()) << skeleton.error().message;
  const BodyMesh mesh = BuildBodyMesh(*skeleton, Motion(0, skeleton->channel_count(), 0.1, {}));
  EXPECT_FALSE(mesh.from_body_parts);
  ExpectWellFormed(mesh, *skeleton);
  EXPECT_EQ(mesh.positions.size(), 4u * (5u * 10u + 2u));  // 3 bones + the end site

  RawSkeleton lone;
  RawJoint only;
  only.name = "Only";
  lone.joints.push_back(only);
  auto single = Skeleton::Build(lone);
  ASSERT_TRUE(single.ok()) << single.error().message;
  const BodyMesh cube = BuildBodyMesh(*single, Motion(0, single->channel_count(), 0.1, {}));
  ExpectWellFormed(cube, *single);
  EXPECT_EQ(cube.positions.size(), 24u);
}

TEST(BodyMeshTest, CmuTakeBodyMatchesItsSkeleton) {
  MOGRA_LOAD_SAMPLE_OR_SKIP(take, "cmu/06_03.bvh");
  const BodyMesh mesh = BuildBodyMesh(take->skeleton, take->motion);
  EXPECT_TRUE(mesh.from_body_parts);
  EXPECT_TRUE(mesh.bind_is_rest);  // CMU's rest pose stands (a T-pose)
  ExpectWellFormed(mesh, take->skeleton);
  std::printf("CMU body: %zu vertices, %zu triangles\n", mesh.positions.size(),
              TriangleCount(mesh));
  EXPECT_LT(mesh.positions.size(), 5000u);
  ExpectBoxMatchesSkeleton(*take, mesh, "cmu/06_03");
}

TEST(BodyMeshTest, BandaiNamcoTakeBodyIsBuiltInAStandingFrame) {
  MOGRA_LOAD_SAMPLE_OR_SKIP(take, "bandai1/dataset-1_walk_normal_001.bvh");
  const BodyMesh mesh = BuildBodyMesh(take->skeleton, take->motion);
  EXPECT_TRUE(mesh.from_body_parts);
  EXPECT_FALSE(mesh.bind_is_rest);  // its rest pose lays every bone along +X
  ExpectWellFormed(mesh, take->skeleton);
  std::printf("Bandai body: %zu vertices, %zu triangles, bind frame %u\n", mesh.positions.size(),
              TriangleCount(mesh), mesh.bind_frame);
  ExpectBoxMatchesSkeleton(*take, mesh, "bandai1 walk");
}

}  // namespace
}  // namespace mogra
