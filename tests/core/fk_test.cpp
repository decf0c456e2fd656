// Forward kinematics against an independent double-precision reference.
//
// The reference builds every local transform as a 4x4 matrix T * R1 * R2 * R3 from rotation
// matrices written out by hand, in the joint's channel order, with position channels replacing
// the OFFSET on their axis; global = parent global * local. It shares no code with core/fk.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/fk.h"
#include "core/motion.h"
#include "core/skeleton.h"

namespace mogra {
namespace {

using CT = ChannelType;

constexpr double kPi = 3.14159265358979323846;
constexpr double kPositionTolerance = 1e-4;
constexpr double kRotationTolerance = 1e-5;

// ---- the reference ----------------------------------------------------------------------------

struct Mat4 {
  double m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
};

Mat4 Multiply(const Mat4& a, const Mat4& b) {
  Mat4 out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k) sum += a.m[r][k] * b.m[k][c];
      out.m[r][c] = sum;
    }
  }
  return out;
}

Mat4 Translation(double x, double y, double z) {
  Mat4 t;
  t.m[0][3] = x;
  t.m[1][3] = y;
  t.m[2][3] = z;
  return t;
}

Mat4 RotationX(double degrees) {
  const double a = degrees * kPi / 180.0, c = std::cos(a), s = std::sin(a);
  Mat4 r;
  r.m[1][1] = c;
  r.m[1][2] = -s;
  r.m[2][1] = s;
  r.m[2][2] = c;
  return r;
}

Mat4 RotationY(double degrees) {
  const double a = degrees * kPi / 180.0, c = std::cos(a), s = std::sin(a);
  Mat4 r;
  r.m[0][0] = c;
  r.m[0][2] = s;
  r.m[2][0] = -s;
  r.m[2][2] = c;
  return r;
}

Mat4 RotationZ(double degrees) {
  const double a = degrees * kPi / 180.0, c = std::cos(a), s = std::sin(a);
  Mat4 r;
  r.m[0][0] = c;
  r.m[0][1] = -s;
  r.m[1][0] = s;
  r.m[1][1] = c;
  return r;
}

// Rotation matrix of a unit quaternion (w, x, y, z), written out.
Mat4 QuaternionMatrix(const glm::quat& q) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  Mat4 r;
  r.m[0][0] = 1 - 2 * (y * y + z * z);
  r.m[0][1] = 2 * (x * y - w * z);
  r.m[0][2] = 2 * (x * z + w * y);
  r.m[1][0] = 2 * (x * y + w * z);
  r.m[1][1] = 1 - 2 * (x * x + z * z);
  r.m[1][2] = 2 * (y * z - w * x);
  r.m[2][0] = 2 * (x * z - w * y);
  r.m[2][1] = 2 * (y * z + w * x);
  r.m[2][2] = 1 - 2 * (x * x + y * y);
  return r;
}

// Global matrix of every joint, from the raw skeleton (file order, columns counted here).
std::vector<Mat4> ReferencePose(const RawSkeleton& raw, const std::vector<float>& frame) {
  std::vector<Mat4> global(raw.joints.size());
  size_t column = 0;
  for (size_t j = 0; j < raw.joints.size(); ++j) {
    const RawJoint& joint = raw.joints[j];
    double t[3] = {joint.offset.x, joint.offset.y, joint.offset.z};
    Mat4 rotation;
    for (ChannelType type : joint.channels) {
      const double value = frame[column++];
      switch (type) {
        case CT::kXposition:
          t[0] = value;
          break;
        case CT::kYposition:
          t[1] = value;
          break;
        case CT::kZposition:
          t[2] = value;
          break;
        case CT::kXrotation:
          rotation = Multiply(rotation, RotationX(value));
          break;
        case CT::kYrotation:
          rotation = Multiply(rotation, RotationY(value));
          break;
        case CT::kZrotation:
          rotation = Multiply(rotation, RotationZ(value));
          break;
      }
    }
    const Mat4 local = Multiply(Translation(t[0], t[1], t[2]), rotation);
    global[j] = joint.parent < 0 ? local : Multiply(global[joint.parent], local);
  }
  return global;
}

// Applies `m` to the point p.
glm::dvec3 TransformPoint(const Mat4& m, const glm::dvec3& p) {
  glm::dvec3 out;
  for (int r = 0; r < 3; ++r)
    out[r] = m.m[r][0] * p.x + m.m[r][1] * p.y + m.m[r][2] * p.z + m.m[r][3];
  return out;
}

void ExpectPosition(const glm::vec3& actual, const glm::dvec3& expected, const std::string& what) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(actual[k], expected[k], kPositionTolerance) << what << " axis " << k;
  }
}

void ExpectRotation(const glm::quat& actual, const Mat4& expected, const std::string& what) {
  EXPECT_NEAR(glm::length(actual), 1.0f, 1e-5f) << what;
  const Mat4 got = QuaternionMatrix(actual);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(got.m[r][c], expected.m[r][c], kRotationTolerance)
          << what << " [" << r << "][" << c << "]";
    }
  }
}

// ---- random skeletons -------------------------------------------------------------------------

struct Coverage {
  std::set<std::string> three_axis_orders;  // "ZXY", …
  int zero_channel_joints = 0, one_rotation = 0, two_rotations = 0;
  int non_root_positions = 0, interleaved = 0, gimbal = 0;
};

char AxisLetter(ChannelType t) {
  return "XYZ"[AxisOf(t)];
}

struct RandomCase {
  RawSkeleton raw;
  std::vector<std::vector<float>> frames;
};

RandomCase MakeRandomCase(std::mt19937& rng, Coverage& coverage, uint32_t max_joints, int frames) {
  std::uniform_real_distribution<double> offset(-0.5, 0.5), unit(0.0, 1.0);
  std::uniform_real_distribution<float> angle(-360.0f, 360.0f), position(-1.0f, 1.0f);
  const uint32_t joints = std::uniform_int_distribution<uint32_t>(1, max_joints)(rng);
  // 0 makes a chain; larger values make bushier trees.
  const uint32_t spread = std::uniform_int_distribution<uint32_t>(0, 6)(rng);
  RandomCase out;
  std::vector<int> middle_rotation_column;  // per joint, the column of the middle of 3 axes
  for (uint32_t j = 0; j < joints; ++j) {
    RawJoint joint;
    joint.name = "J" + std::to_string(j);
    if (j > 0) {
      const uint32_t low = j - 1 > spread ? j - 1 - spread : 0;
      joint.parent = static_cast<int32_t>(std::uniform_int_distribution<uint32_t>(low, j - 1)(rng));
    }
    joint.offset = {offset(rng), offset(rng), offset(rng)};
    // Rotation channels: 0 to 3 axes, in a random order.
    std::vector<ChannelType> rotations = {CT::kXrotation, CT::kYrotation, CT::kZrotation};
    std::shuffle(rotations.begin(), rotations.end(), rng);
    const double pick = unit(rng);
    const size_t rotation_count = pick < 0.1 ? 0 : pick < 0.22 ? 1 : pick < 0.34 ? 2 : 3;
    rotations.resize(rotation_count);
    std::vector<ChannelType> positions;
    if (j == 0 || unit(rng) < 0.3) {
      for (ChannelType p : {CT::kXposition, CT::kYposition, CT::kZposition}) {
        if (j == 0 || unit(rng) < 0.6) positions.push_back(p);
      }
    }
    // Interleave: shuffle all slots, then put the rotations back in their chosen order.
    std::vector<ChannelType> channels = rotations;
    channels.insert(channels.end(), positions.begin(), positions.end());
    std::shuffle(channels.begin(), channels.end(), rng);
    size_t next_rotation = 0;
    for (ChannelType& c : channels) {
      if (!IsPosition(c)) c = rotations[next_rotation++];
    }
    joint.channels = channels;

    if (channels.empty()) ++coverage.zero_channel_joints;
    if (rotation_count == 1) ++coverage.one_rotation;
    if (rotation_count == 2) ++coverage.two_rotations;
    if (j > 0 && !positions.empty()) ++coverage.non_root_positions;
    if (!positions.empty() && rotation_count > 0 && !IsPosition(channels.front()))
      ++coverage.interleaved;
    int middle = -1;
    if (rotation_count == 3) {
      std::string order;
      for (ChannelType r : rotations) order += AxisLetter(r);
      coverage.three_axis_orders.insert(order);
      for (size_t k = 0, seen = 0; k < channels.size(); ++k) {
        if (!IsPosition(channels[k]) && seen++ == 1) middle = static_cast<int>(k);
      }
    }
    middle_rotation_column.push_back(middle);
    if (unit(rng) < 0.3) joint.end_sites.push_back({offset(rng), offset(rng), offset(rng)});
    out.raw.joints.push_back(std::move(joint));
  }
  // Leaves get an end site, as in BVH files.
  std::vector<bool> has_child(joints, false);
  for (uint32_t j = 1; j < joints; ++j) has_child[out.raw.joints[j].parent] = true;
  for (uint32_t j = 0; j < joints; ++j) {
    if (!has_child[j] && out.raw.joints[j].end_sites.empty()) {
      out.raw.joints[j].end_sites.push_back({offset(rng), offset(rng), offset(rng)});
    }
  }

  for (int f = 0; f < frames; ++f) {
    std::vector<float> frame;
    for (uint32_t j = 0; j < joints; ++j) {
      const RawJoint& joint = out.raw.joints[j];
      for (size_t k = 0; k < joint.channels.size(); ++k) {
        float value =
            IsPosition(joint.channels[k]) ? position(rng) * (j == 0 ? 3.0f : 1.0f) : angle(rng);
        if (static_cast<int>(k) == middle_rotation_column[j] && unit(rng) < 0.3) {
          // Gimbal lock on the middle axis: exactly ±90 or within a thousandth of a degree.
          const float sign = unit(rng) < 0.5 ? -1.0f : 1.0f;
          const float nudge = unit(rng) < 0.5 ? 0.0f : static_cast<float>(unit(rng) - 0.5) * 2e-3f;
          value = sign * 90.0f + nudge;
          ++coverage.gimbal;
        }
        frame.push_back(value);
      }
    }
    out.frames.push_back(std::move(frame));
  }
  return out;
}

Motion MotionOf(const RandomCase& c, uint32_t channels) {
  std::vector<float> values;
  for (const auto& frame : c.frames) values.insert(values.end(), frame.begin(), frame.end());
  return Motion(static_cast<uint32_t>(c.frames.size()), channels, 1.0 / 30, std::move(values));
}

// ---- tests ------------------------------------------------------------------------------------

TEST(Fk, HandComputedPose) {
  RawSkeleton raw;
  raw.joints.resize(2);
  raw.joints[0].name = "Root";
  raw.joints[0].channels = {CT::kXposition, CT::kYposition, CT::kZposition, CT::kZrotation};
  raw.joints[1].name = "Child";
  raw.joints[1].parent = 0;
  raw.joints[1].offset = {1, 0, 0};
  raw.joints[1].channels = {CT::kXrotation};
  raw.joints[1].end_sites.push_back({0, 1, 0});
  auto skeleton = Skeleton::Build(raw);
  ASSERT_TRUE(skeleton.ok());
  const std::vector<float> frame = {1, 2, 3, 90, 90};
  std::vector<glm::vec3> positions(2), sites(1);
  std::vector<glm::quat> rotations(2);
  ComputeGlobalPose(*skeleton, frame, positions, rotations);
  ComputeEndSitePositions(*skeleton, positions, rotations, sites);
  // Rz(90) turns the child's (1,0,0) into (0,1,0); Rz(90)·Rx(90) turns (0,1,0) into (0,0,1).
  ExpectPosition(positions[0], {1, 2, 3}, "root");
  ExpectPosition(positions[1], {1, 3, 3}, "child");
  ExpectPosition(sites[0], {1, 3, 4}, "end site");
}

TEST(Fk, RotationOrderIsFileOrder) {
  // Z then X: Rz(90)·Rx(90)·(0,1,0) = (0,0,1). X then Z: Rx(90)·Rz(90)·(0,1,0) = (-1,0,0).
  for (const bool z_first : {true, false}) {
    RawSkeleton raw;
    raw.joints.resize(2);
    raw.joints[0].name = "Root";
    raw.joints[0].channels = z_first ? std::vector<ChannelType>{CT::kZrotation, CT::kXrotation}
                                     : std::vector<ChannelType>{CT::kXrotation, CT::kZrotation};
    raw.joints[1].name = "Tip";
    raw.joints[1].parent = 0;
    raw.joints[1].offset = {0, 1, 0};
    auto skeleton = Skeleton::Build(raw);
    ASSERT_TRUE(skeleton.ok());
    std::vector<glm::vec3> positions(2);
    std::vector<glm::quat> rotations(2);
    ComputeGlobalPose(*skeleton, std::vector<float>{90, 90}, positions, rotations);
    ExpectPosition(positions[1], z_first ? glm::dvec3(0, 0, 1) : glm::dvec3(-1, 0, 0),
                   z_first ? "ZX" : "XZ");
  }
}

TEST(Fk, PositionChannelReplacesOffsetAxis) {
  RawSkeleton raw;
  raw.joints.resize(2);
  raw.joints[0].name = "Root";
  raw.joints[0].offset = {100, 100, 100};  // no channels: the offset is the position
  raw.joints[1].name = "Slider";
  raw.joints[1].parent = 0;
  raw.joints[1].offset = {5, 6, 7};
  raw.joints[1].channels = {CT::kYrotation, CT::kYposition};
  auto skeleton = Skeleton::Build(raw);
  ASSERT_TRUE(skeleton.ok());
  const std::vector<float> frame = {0.0f, 0.5f};
  const glm::vec3 local = LocalTranslation(*skeleton, 1, frame);
  EXPECT_EQ(local, glm::vec3(5.0f, 0.5f, 7.0f));
  EXPECT_EQ(LocalTranslation(*skeleton, 0, frame), glm::vec3(100.0f));
  std::vector<glm::vec3> positions(2);
  std::vector<glm::quat> rotations(2);
  ComputeGlobalPose(*skeleton, frame, positions, rotations);
  ExpectPosition(positions[1], {105, 100.5, 107}, "slider");
}

TEST(Fk, RandomSkeletonsMatchReference) {
  std::mt19937 rng(20240611);
  Coverage coverage;
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const RandomCase c = MakeRandomCase(rng, coverage, 30, 4);
    auto skeleton = Skeleton::Build(c.raw);
    ASSERT_TRUE(skeleton.ok()) << skeleton.error().message;
    const uint32_t n = skeleton->joint_count();
    std::vector<glm::vec3> positions(n), sites(skeleton->end_sites().size());
    std::vector<glm::quat> rotations(n);
    for (size_t f = 0; f < c.frames.size(); ++f) {
      ASSERT_EQ(c.frames[f].size(), skeleton->channel_count());
      ComputeGlobalPose(*skeleton, c.frames[f], positions, rotations);
      ComputeEndSitePositions(*skeleton, positions, rotations, sites);
      const std::vector<Mat4> expected = ReferencePose(c.raw, c.frames[f]);
      for (uint32_t j = 0; j < n; ++j) {
        const std::string what = "trial " + std::to_string(trial) + " frame " + std::to_string(f) +
                                 " joint " + std::to_string(j);
        ExpectPosition(positions[j], TransformPoint(expected[j], {0, 0, 0}), what);
        ExpectRotation(rotations[j], expected[j], what);
        ++compared;
      }
      size_t site = 0;
      for (uint32_t j = 0; j < n; ++j) {
        for (const glm::dvec3& offset : c.raw.joints[j].end_sites) {
          ExpectPosition(
              sites[site++], TransformPoint(expected[j], offset),
              "trial " + std::to_string(trial) + " end site of joint " + std::to_string(j));
        }
      }
      EXPECT_EQ(site, sites.size());
    }
    if (HasFailure()) break;  // one broken case is enough to read
  }
  EXPECT_GT(compared, 10000);
  // The random cases exercised what they were meant to.
  EXPECT_EQ(coverage.three_axis_orders,
            (std::set<std::string>{"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}));
  EXPECT_GT(coverage.zero_channel_joints, 50);
  EXPECT_GT(coverage.one_rotation, 50);
  EXPECT_GT(coverage.two_rotations, 50);
  EXPECT_GT(coverage.non_root_positions, 50);
  EXPECT_GT(coverage.interleaved, 50);
  EXPECT_GT(coverage.gimbal, 50);
}

// The double instantiation: the reference to double rounding, also with the root 100 km from the
// origin, where the float form is off by millimetres (why boundary features use double). The
// raw offsets are rounded to float first, as Skeleton stores them, so that both sides start from
// the same numbers.
TEST(Fk, DoublePrecisionMatchesReferenceFarFromTheOrigin) {
  std::mt19937 rng(5);
  Coverage coverage;
  double worst_double = 0.0, worst_float = 0.0;
  int far = 0;
  for (int trial = 0; trial < 100; ++trial) {
    RandomCase c = MakeRandomCase(rng, coverage, 20, 2);
    for (RawJoint& joint : c.raw.joints) joint.offset = glm::dvec3(glm::vec3(joint.offset));
    const RawJoint& root = c.raw.joints[0];
    for (auto& frame : c.frames) {
      for (size_t k = 0; k < root.channels.size(); ++k) {
        if (IsPosition(root.channels[k])) frame[k] += 1e5f;
      }
    }
    far += std::any_of(root.channels.begin(), root.channels.end(), IsPosition);
    auto skeleton = Skeleton::Build(c.raw);
    ASSERT_TRUE(skeleton.ok());
    const uint32_t n = skeleton->joint_count();
    std::vector<glm::dvec3> positions(n);
    std::vector<glm::dquat> rotations(n);
    std::vector<glm::vec3> float_positions(n);
    std::vector<glm::quat> float_rotations(n);
    for (const auto& frame : c.frames) {
      ComputeGlobalPose(*skeleton, frame, positions, rotations);
      ComputeGlobalPose(*skeleton, frame, float_positions, float_rotations);
      const std::vector<Mat4> expected = ReferencePose(c.raw, frame);
      for (uint32_t j = 0; j < n; ++j) {
        const glm::dvec3 want = TransformPoint(expected[j], {0, 0, 0});
        worst_double = std::max(worst_double, glm::length(positions[j] - want));
        worst_float = std::max(worst_float, glm::length(glm::dvec3(float_positions[j]) - want));
        const glm::dquat local = LocalRotation<double>(*skeleton, j, frame);
        EXPECT_NEAR(glm::length(local), 1.0, 1e-12);
        const Mat4 got = QuaternionMatrix(glm::quat(rotations[j]));
        for (int r = 0; r < 3; ++r) {
          for (int k = 0; k < 3; ++k) EXPECT_NEAR(got.m[r][k], expected[j].m[r][k], 1e-5);
        }
      }
    }
  }
  EXPECT_GT(far, 20);
  EXPECT_LT(worst_double, 1e-7);  // metres, at 100 km
  EXPECT_GT(worst_float, 1e-3);
}

TEST(Fk, LocalRotationMatchesReference) {
  std::mt19937 rng(7);
  Coverage coverage;
  for (int trial = 0; trial < 50; ++trial) {
    const RandomCase c = MakeRandomCase(rng, coverage, 8, 1);
    auto skeleton = Skeleton::Build(c.raw);
    ASSERT_TRUE(skeleton.ok());
    size_t column = 0;
    for (uint32_t j = 0; j < skeleton->joint_count(); ++j) {
      Mat4 expected;
      for (ChannelType type : c.raw.joints[j].channels) {
        const double value = c.frames[0][column++];
        if (type == CT::kXrotation) expected = Multiply(expected, RotationX(value));
        if (type == CT::kYrotation) expected = Multiply(expected, RotationY(value));
        if (type == CT::kZrotation) expected = Multiply(expected, RotationZ(value));
      }
      ExpectRotation(LocalRotation(*skeleton, j, c.frames[0]), expected,
                     "trial " + std::to_string(trial) + " joint " + std::to_string(j));
    }
  }
}

TEST(Fk, GlobalPosesOverRangeMatchPerFrame) {
  std::mt19937 rng(99);
  Coverage coverage;
  // A small tree (rotations kept on the stack) and one over 256 joints (kept on the heap).
  for (const uint32_t max_joints : {20u, 400u}) {
    RandomCase c = MakeRandomCase(rng, coverage, max_joints, 10);
    while (max_joints > 256 && c.raw.joints.size() <= 256)
      c = MakeRandomCase(rng, coverage, max_joints, 10);
    auto skeleton = Skeleton::Build(c.raw);
    ASSERT_TRUE(skeleton.ok());
    const Motion motion = MotionOf(c, skeleton->channel_count());
    const uint32_t n = skeleton->joint_count(), first = 3, end = 8;
    std::vector<glm::vec3> positions((end - first) * n), positions_only((end - first) * n);
    std::vector<glm::quat> rotations((end - first) * n);
    ComputeGlobalPoses(*skeleton, motion, first, end, positions, rotations);
    ComputeGlobalPoses(*skeleton, motion, first, end, positions_only, {});
    std::vector<glm::vec3> one_positions(n);
    std::vector<glm::quat> one_rotations(n);
    for (uint32_t f = first; f < end; ++f) {
      ComputeGlobalPose(*skeleton, motion.frame(f), one_positions, one_rotations);
      const std::vector<Mat4> expected = ReferencePose(c.raw, c.frames[f]);
      for (uint32_t j = 0; j < n; ++j) {
        const size_t i = static_cast<size_t>(f - first) * n + j;
        ASSERT_EQ(positions[i], one_positions[j]) << "frame " << f << " joint " << j;
        ASSERT_EQ(positions_only[i], one_positions[j]) << "frame " << f << " joint " << j;
        ASSERT_EQ(rotations[i], one_rotations[j]) << "frame " << f << " joint " << j;
        ExpectPosition(positions[i], TransformPoint(expected[j], {0, 0, 0}), "range");
      }
    }
    // An empty range writes nothing.
    ComputeGlobalPoses(*skeleton, motion, 5, 5, {}, {});
  }
}

TEST(Fk, TenThousandDeepChain) {
  constexpr uint32_t kDepth = 10000;
  RawSkeleton raw;
  raw.joints.resize(kDepth);
  for (uint32_t j = 0; j < kDepth; ++j) {
    RawJoint& joint = raw.joints[j];
    joint.name = "J" + std::to_string(j);
    joint.parent = static_cast<int32_t>(j) - 1;
    joint.offset = j == 0 ? glm::dvec3(0.0) : glm::dvec3(0, 1, 0);
    joint.channels = {CT::kZrotation, CT::kXrotation, CT::kYrotation};
  }
  raw.joints[0].channels.insert(raw.joints[0].channels.begin(),
                                {CT::kXposition, CT::kYposition, CT::kZposition});
  raw.joints.back().end_sites.push_back({0, 1, 0});
  auto skeleton = Skeleton::Build(raw);
  ASSERT_TRUE(skeleton.ok());
  ASSERT_EQ(skeleton->channel_count(), 3 * kDepth + 3);
  std::vector<float> values(skeleton->channel_count(), 0.0f);
  values[0] = 2.0f;
  values[1] = 3.0f;
  values[2] = -4.0f;
  const Motion motion(1, skeleton->channel_count(), 0.01, values);
  std::vector<glm::vec3> positions(kDepth), sites(1);
  std::vector<glm::quat> rotations(kDepth);
  ComputeGlobalPose(*skeleton, motion.frame(0), positions, rotations);
  ComputeEndSitePositions(*skeleton, positions, rotations, sites);
  // Joint k sits k units above the root at (2, 3, -4); the end site one more.
  for (uint32_t j : {0u, 1u, 500u, 9998u, 9999u}) {
    EXPECT_EQ(positions[j], glm::vec3(2.0f, 3.0f + static_cast<float>(j), -4.0f)) << j;
  }
  EXPECT_EQ(sites[0], glm::vec3(2.0f, 3.0f + kDepth, -4.0f));
  std::vector<glm::vec3> range_positions(kDepth);
  ComputeGlobalPoses(*skeleton, motion, 0, 1, range_positions, {});
  EXPECT_EQ(range_positions[kDepth - 1], glm::vec3(2.0f, 3.0f + 9999.0f, -4.0f));
}

}  // namespace
}  // namespace mogra
