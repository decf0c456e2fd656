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
#include "tests/support/sample_takes.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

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
  auto joints = FindBodyJoints(take.skeleton);
  ASSERT_TRUE(joints.ok()) << joints.error().message;
  const std::vector<ClipRange> ranges = Ranges(take, 17);
  const size_t n = ranges.size() * kBoundaryDimension;
  std::vector<float> starts(n), ends(n);
  ASSERT_TRUE(ComputeBoundaryFeatures(take, *joints, ranges, {}, starts, ends).ok());
  for (float yaw : {137.0f, -90.0f, 12.5f}) {
    const Take moved = test::MovedAndTurned(take, {31.2f, 0.15f, -57.7f}, yaw);
    auto moved_joints = FindBodyJoints(moved.skeleton);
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
  MOGRA_LOAD_SAMPLE_OR_SKIP(take, "bandai1/dataset-1_walk_normal_001.bvh");
  ExpectInvariant(*take);
}

TEST(BoundaryFeatures, InvariantToPositionAndHeadingCmu) {
  MOGRA_LOAD_SAMPLE_OR_SKIP(take, "cmu/06_03.bvh");
  ExpectInvariant(*take);
}

TEST(BoundaryFeatures, ConsecutiveClipsShareTheSeamState) {
  MOGRA_LOAD_SAMPLE_OR_SKIP(take, "bandai1/dataset-1_walk_normal_001.bvh");
  auto joints = FindBodyJoints(take->skeleton);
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
  auto joints = FindBodyJoints(take.skeleton);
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
