// Partner pose: B's pelvis and facing in A's root frame at A's event, and the events' Δt.
#include <gtest/gtest.h>

#include <cmath>

#include "annotate/partner_pose.h"
#include "body/body_joints.h"
#include "body/facing.h"
#include "core/fk.h"
#include "tests/support/sample_takes.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

constexpr const char* kWalk = "bandai1/dataset-1_walk_normal_001.bvh";

Take LoadWalk() {
  auto take = test::LoadTake(test::SamplesDir() / kWalk);
  EXPECT_TRUE(take.ok());
  return std::move(*take);
}

// Moves the whole performance by `offset` metres: Bandai's pelvis (Hips) carries position channels.
void Translate(Take& take, glm::vec3 offset) {
  const int32_t hips = take.skeleton.FindJoint("Hips");
  ASSERT_GE(hips, 0);
  const JointChannels& c = take.skeleton.channels(hips);
  for (uint32_t f = 0; f < take.motion.frame_count(); ++f) {
    for (int axis = 0; axis < 3; ++axis)
      take.motion.frame(f)[c.first + c.position[axis]] += offset[axis];
  }
}

glm::vec2 FacingAt(const Take& take, uint32_t frame) {
  auto feet = FindFootJoints(take.skeleton);
  std::vector<glm::vec3> positions(take.skeleton.joint_count());
  std::vector<glm::quat> rotations(take.skeleton.joint_count());
  ComputeGlobalPose(take.skeleton, take.motion.frame(frame), positions, rotations);
  return FacingDirection(positions, *feet);
}

class PartnerPoseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(test::SamplesDir() / kWalk)) GTEST_SKIP() << "no sample corpus";
  }
};

TEST_F(PartnerPoseTest, APerformerRelativeToItselfIsAtTheOrigin) {
  const Take walk = LoadWalk();
  auto pose = ComputePartnerPose(walk, 60, walk, 75);
  ASSERT_TRUE(pose.ok()) << pose.error().message;
  EXPECT_NEAR(pose->x, 0.0, 1e-6);
  EXPECT_NEAR(pose->z, 0.0, 1e-6);
  EXPECT_NEAR(pose->heading, 0.0, 1e-6);
  EXPECT_NEAR(pose->dt, 15 * walk.motion.frame_time(), 1e-9);
}

TEST_F(PartnerPoseTest, APartnerAheadAndToTheLeftIsFoundThere) {
  const Take a = LoadWalk();
  Take b = LoadWalk();
  const glm::vec2 forward = FacingAt(a, 60);
  const glm::vec2 left(forward.y, -forward.x);
  const glm::vec2 shift = 2.0f * forward + 0.5f * left;  // metres
  Translate(b, glm::vec3(shift.x, 0.0f, shift.y));
  auto pose = ComputePartnerPose(a, 60, b, 60);
  ASSERT_TRUE(pose.ok());
  EXPECT_NEAR(pose->z, 2.0, 1e-4);
  EXPECT_NEAR(pose->x, 0.5, 1e-4);
  EXPECT_NEAR(pose->heading, 0.0, 1e-5);
  EXPECT_NEAR(pose->dt, 0.0, 1e-12);
}

TEST_F(PartnerPoseTest, FramesPastTheTakeAreAnError) {
  const Take walk = LoadWalk();
  auto pose = ComputePartnerPose(walk, walk.motion.frame_count(), walk, 0);
  ASSERT_FALSE(pose.ok());
  EXPECT_NE(pose.error().message.find("past the take"), std::string::npos);
}

}  // namespace
}  // namespace mogra
