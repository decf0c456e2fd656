// Boundary features: invariance to where a take is and which way it faces, the shared seam state
// of consecutive clips, and bad input.
#include "synth/boundary_features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

Result<Take> Load(const std::string& relative) {
  const std::filesystem::path path = test::SamplesDir() / relative;
  auto raw = ReadBvhFile(path.string());
  if (!raw) return raw.error();
  auto takes = BuildTakes(std::move(*raw), path.stem().string());
  if (!takes) return takes.error();
  if (takes->empty()) return MakeError(ErrorCode::kInvalidInput, relative + ": no take");
  return std::move(takes->front());
}

#define LOAD_OR_SKIP(var, relative)                                             \
  auto var = Load(relative);                                                    \
  if (!var.ok() && !std::filesystem::exists(test::SamplesDir() / (relative))) { \
    GTEST_SKIP() << "sample missing: " << (relative);                           \
  }                                                                             \
  ASSERT_TRUE(var.ok()) << var.error().message

// The take under a new root "World" that turns it by `yaw_degrees` about +Y and moves it by
// `shift` (works for any skeleton, whatever its root's channel order).
Take MovedAndTurned(const Take& take, glm::vec3 shift, float yaw_degrees) {
  RawSkeleton raw = take.skeleton.ToRaw();
  for (RawJoint& joint : raw.joints) ++joint.parent;
  RawJoint world;
  world.name = "World";
  world.channels = {ChannelType::kXposition, ChannelType::kYposition, ChannelType::kZposition,
                    ChannelType::kYrotation};
  raw.joints.insert(raw.joints.begin(), world);
  Take out;
  auto skeleton = Skeleton::Build(raw);
  EXPECT_TRUE(skeleton.ok());
  if (!skeleton.ok()) return out;
  out.skeleton = std::move(*skeleton);
  const Motion& m = take.motion;
  std::vector<float> values;
  for (uint32_t f = 0; f < m.frame_count(); ++f) {
    values.insert(values.end(), {shift.x, shift.y, shift.z, yaw_degrees});
    const auto frame = m.frame(f);
    values.insert(values.end(), frame.begin(), frame.end());
  }
  out.motion = Motion(m.frame_count(), m.channel_count() + 4, m.frame_time(), std::move(values));
  return out;
}

// Consecutive ranges covering the take in steps of `step` frames, plus one ending the take.
std::vector<ClipRange> Ranges(const Take& take, uint32_t step) {
  std::vector<ClipRange> ranges;
  const uint32_t frames = take.motion.frame_count();
  for (uint32_t f = 0; f + step <= frames; f += step) ranges.push_back({f, f + step});
  ranges.push_back({frames - step, frames});
  ranges.push_back({0, 1});
  return ranges;
}

void ExpectInvariant(const Take& take) {
  auto joints = FindBoundaryJoints(take.skeleton);
  ASSERT_TRUE(joints.ok()) << joints.error().message;
  const std::vector<ClipRange> ranges = Ranges(take, 17);
  const size_t n = ranges.size() * kBoundaryDimension;
  std::vector<float> starts(n), ends(n);
  ASSERT_TRUE(ComputeBoundaryFeatures(take, *joints, ranges, {}, starts, ends).ok());
  for (float yaw : {137.0f, -90.0f, 12.5f}) {
    const Take moved = MovedAndTurned(take, {31.2f, 0.15f, -57.7f}, yaw);
    auto moved_joints = FindBoundaryJoints(moved.skeleton);
    ASSERT_TRUE(moved_joints.ok()) << moved_joints.error().message;
    std::vector<float> moved_starts(n), moved_ends(n);
    ASSERT_TRUE(
        ComputeBoundaryFeatures(moved, *moved_joints, ranges, {}, moved_starts, moved_ends).ok());
    float worst = 0.0f, largest = 0.0f;
    for (size_t i = 0; i < n; ++i) {
      worst = std::max(
          {worst, std::abs(starts[i] - moved_starts[i]), std::abs(ends[i] - moved_ends[i])});
      largest = std::max(largest, std::abs(starts[i]));
    }
    EXPECT_LT(worst, 1e-5f) << take.name << " yaw " << yaw;
    EXPECT_GT(largest, 0.1f);  // not trivially zero
  }
}

TEST(BoundaryFeatures, InvariantToPositionAndHeadingBandai) {
  LOAD_OR_SKIP(take, "bandai1/dataset-1_walk_normal_001.bvh");
  ExpectInvariant(*take);
}

TEST(BoundaryFeatures, InvariantToPositionAndHeadingCmu) {
  LOAD_OR_SKIP(take, "cmu/06_03.bvh");
  ExpectInvariant(*take);
}

TEST(BoundaryFeatures, ConsecutiveClipsShareTheSeamState) {
  LOAD_OR_SKIP(take, "bandai1/dataset-1_walk_normal_001.bvh");
  auto joints = FindBoundaryJoints(take->skeleton);
  ASSERT_TRUE(joints.ok());
  const std::vector<ClipRange> ranges = {{30, 60}, {60, 85}};
  std::vector<float> starts(2 * kBoundaryDimension), ends(2 * kBoundaryDimension);
  const Status computed = ComputeBoundaryFeatures(*take, *joints, ranges, {}, starts, ends);
  ASSERT_TRUE(computed.ok()) << computed.error().message;
  for (uint32_t d = 0; d < kBoundaryDimension; ++d) {
    EXPECT_EQ(ends[d], starts[kBoundaryDimension + d]) << d;  // A's end is B's start
  }
  // A walk moves forward: the root's forward velocity is positive and in m/s.
  const BoundaryBlockInfo root = BoundaryBlockOf(BoundaryBlock::kRootVelocity);
  EXPECT_GT(starts[root.offset + 2], 0.3f);
  EXPECT_LT(starts[root.offset + 2], 3.0f);
}

TEST(BoundaryFeatures, BlocksCoverTheDimension) {
  uint32_t next = 0;
  for (BoundaryBlock b : {BoundaryBlock::kPose, BoundaryBlock::kJointVelocity,
                          BoundaryBlock::kRootVelocity, BoundaryBlock::kTurning}) {
    EXPECT_EQ(BoundaryBlockOf(b).offset, next);
    next += BoundaryBlockOf(b).size;
  }
  EXPECT_EQ(next, kBoundaryDimension);
  EXPECT_EQ(BoundaryWindowFrames(1.0 / 30, {}), 3u);
  EXPECT_EQ(BoundaryWindowFrames(1.0 / 120, {}), 12u);
}

TEST(BoundaryFeatures, BadRangesAreErrors) {
  auto raw = ParseBvh(test::TinyBvh(20), "tiny.bvh");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  auto takes = BuildTakes(std::move(*raw), "tiny");
  ASSERT_TRUE(takes.ok());
  const Take& take = takes->front();
  auto joints = FindBoundaryJoints(take.skeleton);
  ASSERT_TRUE(joints.ok()) << joints.error().message;
  std::vector<float> starts(kBoundaryDimension, 7.0f), ends(kBoundaryDimension, 7.0f);
  for (ClipRange bad : {ClipRange{5, 5}, ClipRange{10, 21}}) {
    const Status s = ComputeBoundaryFeatures(take, *joints, std::span(&bad, 1), {}, starts, ends);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().code, ErrorCode::kInvalidInput);
    EXPECT_NE(s.error().message.find("outside the take's 20 frames"), std::string::npos);
    EXPECT_EQ(starts[0], 7.0f);  // nothing written
  }
  ClipRange good{0, 20};
  std::vector<float> small(3);
  EXPECT_FALSE(ComputeBoundaryFeatures(take, *joints, std::span(&good, 1), {}, small, ends).ok());
}

}  // namespace
}  // namespace mogra
