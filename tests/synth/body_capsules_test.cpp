// The collision model (synth/body_capsules.h) against brute force: segment distances against a
// dense grid over both segments' parameters, and the pruned penetration tests (bounding boxes,
// group bounds) against every capsule pair, on random poses of a small skeleton with arms and
// legs.
#include "synth/body_capsules.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/euler.h"
#include "core/fk.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "synth/body_separation.h"
#include "synth/scene_bodies.h"

namespace mogra {
namespace {

// A 17-joint body with CMU names, centimetres (arms out in a T, legs down).
constexpr const char* kBody = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftUpLeg
  {
    OFFSET 9 -5 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftLeg
    {
      OFFSET 0 -42 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT LeftFoot
      {
        OFFSET 0 -42 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT LeftToeBase
        {
          OFFSET 0 -6 12
          CHANNELS 3 Zrotation Xrotation Yrotation
          End Site
          {
            OFFSET 0 0 5
          }
        }
      }
    }
  }
  JOINT RightUpLeg
  {
    OFFSET -9 -5 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT RightLeg
    {
      OFFSET 0 -42 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT RightFoot
      {
        OFFSET 0 -42 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT RightToeBase
        {
          OFFSET 0 -6 12
          CHANNELS 3 Zrotation Xrotation Yrotation
          End Site
          {
            OFFSET 0 0 5
          }
        }
      }
    }
  }
  JOINT Spine
  {
    OFFSET 0 20 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Spine1
    {
      OFFSET 0 22 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT Head
      {
        OFFSET 0 18 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 18 0
        }
      }
      JOINT LeftArm
      {
        OFFSET 17 5 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT LeftForeArm
        {
          OFFSET 28 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT LeftHand
          {
            OFFSET 25 0 0
            CHANNELS 3 Zrotation Xrotation Yrotation
            End Site
            {
              OFFSET 15 0 0
            }
          }
        }
      }
      JOINT RightArm
      {
        OFFSET -17 5 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT RightForeArm
        {
          OFFSET -28 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT RightHand
          {
            OFFSET -25 0 0
            CHANNELS 3 Zrotation Xrotation Yrotation
            End Site
            {
              OFFSET -15 0 0
            }
          }
        }
      }
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.0333333
)";

Skeleton BodySkeleton() {
  std::string text = kBody;
  text += "0 95 0";
  for (int i = 3; i < 6 + 17 * 3; ++i) text += " 0";  // 17 joints
  text += "\n";
  auto raw = ParseBvh(text, "body");
  EXPECT_TRUE(raw.ok()) << raw.error().message;
  auto takes = BuildTakes(raw.value(), "body");
  EXPECT_TRUE(takes.ok()) << takes.error().message;
  return takes.value()[0].skeleton;
}

float BruteSegmentDistance(const glm::vec3& p1, const glm::vec3& q1, const glm::vec3& p2,
                           const glm::vec3& q2) {
  constexpr int kSteps = 400;
  float best = 1e30f;
  for (int i = 0; i <= kSteps; ++i) {
    const glm::vec3 a = glm::mix(p1, q1, static_cast<float>(i) / kSteps);
    for (int j = 0; j <= kSteps; ++j) {
      best = std::min(best, glm::length(a - glm::mix(p2, q2, static_cast<float>(j) / kSteps)));
    }
  }
  return best;
}

float BrutePointDistance(const glm::vec3& c, const glm::vec3& p, const glm::vec3& q) {
  constexpr int kSteps = 4000;
  float best = 1e30f;
  for (int i = 0; i <= kSteps; ++i)
    best = std::min(best, glm::length(c - glm::mix(p, q, static_cast<float>(i) / kSteps)));
  return best;
}

TEST(BodyCapsules, SegmentDistanceMatchesADenseGrid) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  auto point = [&] { return glm::vec3(u(rng), u(rng), u(rng)); };
  for (int k = 0; k < 60; ++k) {
    glm::vec3 p1 = point(), q1 = point(), p2 = point(), q2 = point();
    if (k % 10 == 0) q2 = p2;                     // a point
    if (k % 10 == 1) q2 = p2 + (q1 - p1) * 0.5f;  // parallel segments
    const float exact = SegmentDistance(p1, q1, p2, q2);
    const float brute = BruteSegmentDistance(p1, q1, p2, q2);
    // The grid's closest pair is never closer than the true one, and at most half a grid step
    // (segments up to 3.5 m: 0.009 m) farther.
    EXPECT_LE(exact, brute + 1e-5f) << k;
    EXPECT_GE(exact, brute - 0.01f) << k;
    EXPECT_NEAR(SegmentDistance(p2, q2, p1, q1), exact, 1e-5f) << "symmetric, " << k;
    EXPECT_NEAR(PointSegmentDistance(p1, p2, q2), SegmentDistance(p1, p1, p2, q2), 1e-5f);
    EXPECT_NEAR(PointSegmentDistance(p1, p2, q2), BrutePointDistance(p1, p2, q2), 1e-3f);
  }
}

class BodyPoses : public ::testing::Test {
 protected:
  void SetUp() override {
    auto model = BuildBodyModel(skeleton_);
    ASSERT_TRUE(model.ok()) << model.error().message;
    model_ = model.value();
    coarse_ = CoarseBodyModel(model_);
  }
  // The body points of a random pose: every joint turned by up to `spread` degrees per axis,
  // the pelvis at `at`, facing `yaw` degrees.
  std::vector<glm::vec3> Pose(glm::vec3 at, float yaw, float spread) {
    std::uniform_real_distribution<float> u(-spread, spread);
    std::vector<float> frame(skeleton_.channel_count(), 0.0f);
    for (uint32_t j = 0; j < skeleton_.joint_count(); ++j) {
      const JointChannels& c = skeleton_.channels(j);
      for (int a = 0; a < c.rotation_count; ++a) frame[c.first + c.rotation_column[a]] = u(rng_);
    }
    SetLocalTranslation(skeleton_, 0, at, frame);
    frame[skeleton_.channels(0).first + skeleton_.channels(0).rotation_column[2]] = yaw;  // Y last
    std::vector<glm::vec3> positions(skeleton_.joint_count()), points(model_.points.size());
    std::vector<glm::quat> rotations(skeleton_.joint_count());
    ComputeGlobalPose(skeleton_, frame, positions, rotations);
    ComputeBodyPoints(model_, positions, rotations, points);
    return points;
  }
  Skeleton skeleton_ = BodySkeleton();
  BodyModel model_, coarse_;
  std::mt19937_64 rng_{11};
};

TEST_F(BodyPoses, TheModelHasEveryPart) {
  uint32_t parts[11] = {};
  for (const BodyCapsule& c : model_.capsules) ++parts[static_cast<int>(c.part)];
  EXPECT_EQ(parts[static_cast<int>(CapsulePart::kPelvis)], 1u);
  EXPECT_GE(parts[static_cast<int>(CapsulePart::kTorso)], 2u);
  EXPECT_EQ(parts[static_cast<int>(CapsulePart::kHead)], 1u);
  EXPECT_EQ(parts[static_cast<int>(CapsulePart::kUpperArm)], 2u);
  EXPECT_EQ(parts[static_cast<int>(CapsulePart::kForearm)], 2u);
  EXPECT_EQ(parts[static_cast<int>(CapsulePart::kHand)], 2u);
  EXPECT_EQ(parts[static_cast<int>(CapsulePart::kThigh)], 2u);
  EXPECT_EQ(parts[static_cast<int>(CapsulePart::kShin)], 2u);
  EXPECT_GE(parts[static_cast<int>(CapsulePart::kFoot)], 2u);
  // The hands' capsules reach the fingertips: at least 10 cm past the wrist.
  const std::vector<glm::vec3> rest = Pose(glm::vec3(0.0f, 0.95f, 0.0f), 0.0f, 0.0f);
  EXPECT_GE(glm::length(rest[model_.left_fingers] - rest[model_.left_hand]), 0.099f);
  EXPECT_EQ(model_.CapsuleName(0), "pelvis");
  // The coarse model: pelvis, head, torso; per arm the upper arm and elbow to fingertips; per
  // leg thigh, shin, foot.
  EXPECT_EQ(coarse_.capsules.size(), 13u);
  EXPECT_EQ(coarse_.points.size(), model_.points.size());
}

// Two bodies at random distances and poses: the pruned tests find exactly the deepest pair
// that testing every pair finds, and that pair's depth agrees with a dense grid's.
TEST_F(BodyPoses, PenetrationMatchesBruteForce) {
  std::uniform_real_distribution<float> distance(0.2f, 1.6f), angle(-180.0f, 180.0f);
  uint32_t touching = 0;
  for (int k = 0; k < 300; ++k) {
    const float d = distance(rng_), side = angle(rng_) * 3.14159265f / 180.0f;
    const std::vector<glm::vec3> a = Pose({0.0f, 0.95f, 0.0f}, angle(rng_), 60.0f);
    const std::vector<glm::vec3> b =
        Pose({d * std::sin(side), 0.95f, d * std::cos(side)}, angle(rng_), 60.0f);
    const Penetration all = BodyPenetrationAllPairs(model_, a, b);
    const Penetration boxed = BodyPenetration(model_, a, b);
    GroupBound bounds_a[kBodyGroups], bounds_b[kBodyGroups];
    GroupBounds(model_, a, bounds_a);
    GroupBounds(model_, b, bounds_b);
    uint8_t meets[kBodyGroups];
    MeetingGroups(bounds_a, bounds_b, meets);
    const Penetration grouped = GroupedPenetration(model_, a, b, meets);
    EXPECT_FLOAT_EQ(boxed.depth, all.depth) << k;
    EXPECT_FLOAT_EQ(grouped.depth, all.depth) << k;
    // The sampler's coarse model, pruned the same way, against its own every-pair test.
    GroupBounds(coarse_, a, bounds_a);
    GroupBounds(coarse_, b, bounds_b);
    MeetingGroups(bounds_a, bounds_b, meets);
    EXPECT_FLOAT_EQ(GroupedPenetration(coarse_, a, b, meets).depth,
                    BodyPenetrationAllPairs(coarse_, a, b).depth)
        << k;
    if (all.depth <= 0.0f) continue;
    ++touching;
    const BodyCapsule& ca = model_.capsules[all.capsule_a];
    const BodyCapsule& cb = model_.capsules[all.capsule_b];
    const float brute =
        ca.radius + cb.radius - BruteSegmentDistance(a[ca.a], a[ca.b], b[cb.a], b[cb.b]);
    EXPECT_NEAR(all.depth, brute, 0.005f) << k;
  }
  EXPECT_GT(touching, 30u) << "the poses should overlap often enough to test something";
}

// The group bounds hold their capsules: every capsule end lies inside its group's capsule.
TEST_F(BodyPoses, GroupBoundsContainTheirCapsules) {
  for (int k = 0; k < 50; ++k) {
    const std::vector<glm::vec3> body = Pose({0.0f, 0.95f, 0.0f}, 0.0f, 90.0f);
    GroupBound bounds[kBodyGroups];
    GroupBounds(model_, body, bounds);
    for (const BodyCapsule& c : model_.capsules) {
      const GroupBound& g = bounds[c.group];
      for (uint16_t p : {c.a, c.b})
        EXPECT_LE(PointSegmentDistance(body[p], g.a, g.b) + c.radius, g.radius + 1e-5f);
    }
  }
}

TEST_F(BodyPoses, SpherePenetrationMatchesEveryCapsule) {
  std::uniform_real_distribution<float> u(-0.8f, 0.8f);
  for (int k = 0; k < 200; ++k) {
    const std::vector<glm::vec3> body = Pose({0.0f, 0.95f, 0.0f}, 0.0f, 45.0f);
    const glm::vec3 ball(u(rng_), 0.95f + u(rng_), u(rng_));
    const uint64_t skip = k % 2 ? ArmCapsules(model_, 1) : 0;
    float brute = 0.0f;
    for (size_t i = 0; i < model_.capsules.size(); ++i) {
      if (skip >> i & 1u) continue;
      const BodyCapsule& c = model_.capsules[i];
      brute = std::max(brute, c.radius + 0.12f - BrutePointDistance(ball, body[c.a], body[c.b]));
    }
    EXPECT_NEAR(SpherePenetration(model_, body, ball, 0.12f, skip), brute, 0.005f) << k;
  }
}

// Two bodies one behind the other (arms out in a T, so only the trunks and legs can meet), the
// second coming within 0.08 m of the first (pelvis to pelvis) and going back, either smoothly over
// two seconds or for three frames only: SeparateBodies leaves them overlapping by no more than its
// tolerance and, however sudden the overlap, adds no more root speed than its budget at any frame.
TEST_F(BodyPoses, SeparationPushesApartWithinItsSpeedBudget) {
  constexpr uint32_t kFrames = 150;
  constexpr double kFrameTime = 1.0 / 30.0;
  const uint32_t channels = skeleton_.channel_count();
  SeparationOptions options;
  options.max_added_speed_mps = 0.2f;  // tighter than the default, to tell the spreads apart
  for (const bool sudden : {false, true}) {
    std::vector<Motion> motions;
    for (int p = 0; p < 2; ++p) {
      Motion motion(kFrames, channels, kFrameTime, std::vector<float>(kFrames * channels, 0.0f));
      for (uint32_t f = 0; f < kFrames; ++f) {
        float z = 0.0f;
        if (p == 1) {
          const float bump =
              sudden
                  ? (f >= 74 && f <= 76 ? 1.0f : 0.0f)
                  : std::max(0.0f, std::cos((static_cast<float>(f) - 75.0f) / 30.0f * 1.5707963f));
          z = 1.5f - 1.42f * bump;
        }
        SetLocalTranslation(skeleton_, 0, {0.0f, 0.95f, z}, motion.frame(f));
      }
      motions.push_back(std::move(motion));
    }
    std::vector<PostProcessReport> reports(2);
    SeparateBodies(model_, skeleton_, motions, reports, options);
    const SceneBodies bodies = ComputeSceneBodies(model_, skeleton_, motions);
    double deepest = 0.0;
    for (uint32_t f = 0; f < kFrames; ++f) {
      deepest = std::max<double>(deepest,
                                 BodyPenetration(model_, bodies.at(0, f), bodies.at(1, f)).depth);
    }
    EXPECT_LE(deepest, options.tolerance_m + 1e-3) << (sudden ? "sudden" : "smooth");
    for (const PostProcessReport& report : reports) {
      EXPECT_GT(report.max_added_speed_mps, 0.0);
      // Within the budget of one pass (the later passes add little), where spreading by a fixed
      // window added 0.28 m/s (smooth) and 0.49 m/s (sudden) here.
      EXPECT_LE(report.max_added_speed_mps, options.max_added_speed_mps)
          << (sudden ? "sudden" : "smooth");
    }
  }
}

}  // namespace
}  // namespace mogra
