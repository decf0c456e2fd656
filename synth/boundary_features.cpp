#include "synth/boundary_features.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "body/facing.h"
#include "core/fk.h"

namespace mogra {
namespace {

// One frame's key joints relative to the pelvis, and its facing direction.
struct FrameState {
  glm::dvec3 pelvis{0.0};
  glm::dvec3 relative[kBoundaryJointCount];
  glm::dvec2 facing{0.0, 1.0};  // (x, z), unit length
};

class FrameSampler {
 public:
  FrameSampler(const Take& take, const BodyJoints& joints)
      : take_(take),
        joints_(joints),
        positions_(take.skeleton.joint_count()),
        rotations_(take.skeleton.joint_count()),
        relative_(take.skeleton.joint_count()) {}

  FrameState At(uint32_t frame) {
    ComputeGlobalPose(take_.skeleton, take_.motion.frame(frame), positions_, rotations_);
    FrameState state;
    state.pelvis = positions_[size_t(joints_.key.pelvis)];
    const int32_t ids[kBoundaryJointCount] = {joints_.key.left_foot, joints_.key.right_foot,
                                              joints_.key.left_hand, joints_.key.right_hand,
                                              joints_.key.head};
    for (uint32_t i = 0; i < kBoundaryJointCount; ++i) {
      state.relative[i] = positions_[size_t(ids[i])] - state.pelvis;
    }
    // FacingDirection only looks at the hip line; it gets pelvis-relative positions, so that the
    // float conversion does not lose precision far from the origin.
    const size_t lh = size_t(joints_.feet.left.hip), rh = size_t(joints_.feet.right.hip);
    relative_[lh] = glm::vec3(positions_[lh] - state.pelvis);
    relative_[rh] = glm::vec3(positions_[rh] - state.pelvis);
    const glm::vec2 facing = FacingDirection(relative_, joints_.feet);
    if (facing.x != 0.0f || facing.y != 0.0f) {
      const glm::dvec2 f(facing);
      state.facing = f / std::sqrt(f.x * f.x + f.y * f.y);
    }
    return state;
  }

 private:
  const Take& take_;
  const BodyJoints& joints_;
  std::vector<glm::dvec3> positions_;
  std::vector<glm::dquat> rotations_;
  std::vector<glm::vec3> relative_;  // only the hips are filled
};

// The feature of boundary frame `b` with window [w0, w1] (w0 <= b <= w1).
void WriteFeature(const FrameState& at_b, const FrameState& s0, const FrameState& s1,
                  double seconds, float* out) {
  const glm::dvec2 f = at_b.facing;
  const auto put = [&out](glm::dvec3 v) {
    for (int c = 0; c < 3; ++c) *out++ = static_cast<float>(v[c]);
  };
  for (uint32_t i = 0; i < kBoundaryJointCount; ++i) put(InFacingFrame(at_b.relative[i], f));
  const double inv = seconds > 0.0 ? 1.0 / seconds : 0.0;
  for (uint32_t i = 0; i < kBoundaryJointCount; ++i) {
    put(InFacingFrame((s1.relative[i] - s0.relative[i]) * inv, f));
  }
  put(InFacingFrame((s1.pelvis - s0.pelvis) * inv, f));
  const double cross = s0.facing.y * s1.facing.x - s0.facing.x * s1.facing.y;
  const double dot = s0.facing.x * s1.facing.x + s0.facing.y * s1.facing.y;
  *out++ = static_cast<float>(std::atan2(cross, dot) * inv);
}

}  // namespace

BoundaryBlockInfo BoundaryBlockOf(BoundaryBlock block) {
  constexpr uint32_t kJointDims = 3 * kBoundaryJointCount;
  switch (block) {
    case BoundaryBlock::kPose:
      return {"pose", 0, kJointDims};
    case BoundaryBlock::kJointVelocity:
      return {"joint_velocity", kJointDims, kJointDims};
    case BoundaryBlock::kRootVelocity:
      return {"root_velocity", 2 * kJointDims, 3};
    case BoundaryBlock::kTurning:
      return {"turning", 2 * kJointDims + 3, 1};
  }
  return {};
}

uint32_t BoundaryWindowFrames(double frame_time, const BoundaryFeatureOptions& options) {
  if (!(frame_time > 0.0)) return 1;
  const double frames = std::round(options.window_seconds / frame_time);
  return frames < 1.0 ? 1u : static_cast<uint32_t>(std::min(frames, 1e6));
}

Status ComputeBoundaryFeatures(const Take& take, const BodyJoints& joints,
                               std::span<const ClipRange> ranges,
                               const BoundaryFeatureOptions& options, std::span<float> starts,
                               std::span<float> ends) {
  const uint32_t frames = take.motion.frame_count();
  const size_t need = ranges.size() * kBoundaryDimension;
  if (starts.size() != need || ends.size() != need) {
    return MakeError(ErrorCode::kInvalidInput,
                     "boundary feature buffers hold " + std::to_string(starts.size()) + " and " +
                         std::to_string(ends.size()) + " values, expected " + std::to_string(need));
  }
  const uint32_t joint_count = take.skeleton.joint_count();
  for (int32_t j :
       {joints.key.pelvis, joints.key.left_foot, joints.key.right_foot, joints.key.left_hand,
        joints.key.right_hand, joints.key.head, joints.feet.left.hip, joints.feet.right.hip}) {
    if (j < 0 || uint32_t(j) >= joint_count) {
      return MakeError(ErrorCode::kInvalidInput, "boundary joints do not belong to the skeleton");
    }
  }
  for (const ClipRange& range : ranges) {
    if (range.first >= range.end || range.end > frames) {
      return MakeError(ErrorCode::kInvalidInput, "clip [" + std::to_string(range.first) + ", " +
                                                     std::to_string(range.end) +
                                                     ") is empty or outside the take's " +
                                                     std::to_string(frames) + " frames");
    }
  }
  // Half the window on each side of the boundary frame.
  const uint32_t h =
      std::max(1u, (BoundaryWindowFrames(take.motion.frame_time(), options) + 1) / 2);
  const double dt = take.motion.frame_time();
  FrameSampler sampler(take, joints);
  const auto write = [&](uint32_t b, float* out) {
    const uint32_t w0 = b > h ? b - h : 0;
    const uint32_t w1 = std::min(b + h, frames - 1);
    const FrameState at_b = sampler.At(b);
    const FrameState s0 = w0 < b ? sampler.At(w0) : at_b;
    const FrameState s1 = w1 > b ? sampler.At(w1) : at_b;
    WriteFeature(at_b, s0, s1, (w1 - w0) * dt, out);
  };
  for (size_t r = 0; r < ranges.size(); ++r) {
    write(ranges[r].first, starts.data() + r * kBoundaryDimension);
    write(std::min(ranges[r].end, frames - 1), ends.data() + r * kBoundaryDimension);
  }
  return Status::Ok();
}

}  // namespace mogra
