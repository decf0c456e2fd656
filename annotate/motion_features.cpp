#include "annotate/motion_features.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "body/facing.h"
#include "core/pose_stream.h"
#include "core/skeleton_tree.h"

namespace mogra {
namespace {

constexpr uint32_t kTracked = 5;  // left foot, right foot, left hand, right hand, head

// What one sampled frame contributes before the body frame is known (world axes).
struct SampledPose {
  glm::vec3 pelvis{0.0f};
  std::array<glm::vec3, kTracked> relative{};  // joint - pelvis (the hands: joint - chest)
  glm::vec2 facing{0.0f, 1.0f};
  float pelvis_height = 0.0f;  // above the lower ankle
};

// Length of the bone chain from `hip` down to `foot` at one pose (0 when foot is not below hip).
float ChainLength(const Skeleton& skeleton, std::span<const glm::vec3> p, int32_t hip,
                  int32_t foot) {
  float length = 0.0f;
  for (int32_t j = foot; j != hip; j = skeleton.parent(static_cast<uint32_t>(j))) {
    const int32_t parent = skeleton.parent(static_cast<uint32_t>(j));
    if (parent < 0) return 0.0f;
    length += glm::distance(p[size_t(j)], p[size_t(parent)]);
  }
  return length;
}

// Centred moving average of the facing vectors over rows r ± half, renormalised.
void SmoothFacing(std::vector<SampledPose>& poses, uint32_t half) {
  std::vector<glm::vec2> prefix(poses.size() + 1, glm::vec2(0.0f));
  for (size_t i = 0; i < poses.size(); ++i) prefix[i + 1] = prefix[i] + poses[i].facing;
  for (size_t i = 0; i < poses.size(); ++i) {
    const size_t a = i >= half ? i - half : 0, b = std::min(poses.size(), i + half + 1);
    const glm::vec2 sum = prefix[b] - prefix[a];
    const float length = glm::length(sum);
    poses[i].facing = length > 1e-6f ? sum / length : glm::vec2(0.0f, 1.0f);
  }
}

float SignedAngle(glm::vec2 from, glm::vec2 to) {  // radians, positive to the left (+X of +Z)
  return std::atan2(from.y * to.x - from.x * to.y, glm::dot(from, to));
}

}  // namespace

uint32_t FeatureTrack::RowOf(uint32_t frame) const {
  if (rows() == 0) return 0;
  const uint32_t r = (frame + stride / 2) / stride;
  return std::min(r, rows() - 1);
}

Result<FeatureTrack> ComputeFeatureTrack(const Take& take, const BodyJoints& body,
                                         const MotionFeatureOptions& options) {
  const uint32_t frames = take.motion.frame_count();
  const double frame_time = take.motion.frame_time();
  if (!(options.rate_hz > 0.0) || !(options.velocity_seconds >= 0.0f) ||
      !(options.facing_smoothing_seconds >= 0.0)) {
    return MakeError(ErrorCode::kInvalidInput,
                     "motion features: need rate_hz > 0 and times >= 0 seconds");
  }
  if (frames == 0 || !(frame_time > 0.0)) {
    return MakeError(ErrorCode::kInvalidInput,
                     "motion features: the take has no frames (or no frame time)");
  }
  const FootJoints& feet = body.feet;
  const KeyJoints& key = body.key;
  const std::array<int32_t, kTracked> tracked = {key.left_foot, key.right_foot, key.left_hand,
                                                 key.right_hand, key.head};
  const uint32_t joints = take.skeleton.joint_count();
  for (int32_t j : tracked) {
    if (j < 0 || static_cast<uint32_t>(j) >= joints || feet.pelvis < 0) {
      return MakeError(ErrorCode::kInvalidInput,
                       "motion features: the body joints do not belong to this skeleton");
    }
  }

  FeatureTrack track;
  track.stride = std::max<uint32_t>(
      1, static_cast<uint32_t>(std::lround(1.0 / (options.rate_hz * frame_time))));
  track.take_frames = frames;
  track.frame_time = frame_time;
  const uint32_t rows = (frames + track.stride - 1) / track.stride;

  // Pass 1: FK of the sampled frames (the stream computes every frame of a chunk; only the
  // sampled ones are kept).
  std::vector<SampledPose> poses(rows);
  double leg_sum = 0.0;
  const auto pelvis = static_cast<size_t>(feet.pelvis);
  // The chest: where the two arms branch (Bandai Namco's Chest, CMU's Spine1).
  const int32_t branch = CommonAncestor(take.skeleton, key.left_hand, key.right_hand);
  const size_t chest = branch >= 0 ? static_cast<size_t>(branch) : pelvis;
  PoseStream stream(take.skeleton, take.motion);
  for (uint32_t first = 0; first < frames; first += stream.count()) {
    stream.Compute(first);
    const uint32_t end = first + stream.count();
    for (uint32_t f = (first + track.stride - 1) / track.stride * track.stride; f < end;
         f += track.stride) {
      const auto p = stream.positions(f);
      SampledPose& pose = poses[f / track.stride];
      pose.pelvis = p[pelvis];
      for (uint32_t k = 0; k < kTracked; ++k) {
        const size_t origin = k == 2 || k == 3 ? chest : pelvis;
        pose.relative[k] = p[size_t(tracked[k])] - p[origin];
      }
      pose.facing = FacingDirection(p, feet);
      pose.pelvis_height =
          p[pelvis].y - std::min(p[size_t(feet.left.foot)].y, p[size_t(feet.right.foot)].y);
      leg_sum += 0.5 * (ChainLength(take.skeleton, p, feet.left.hip, feet.left.foot) +
                        ChainLength(take.skeleton, p, feet.right.hip, feet.right.foot));
    }
  }
  track.leg_length = static_cast<float>(leg_sum / rows);
  if (!(track.leg_length > 1e-3f)) {
    return MakeError(ErrorCode::kUnsupported,
                     "motion features: the legs have no length (hip and ankle coincide)");
  }
  const double row_time = track.stride * frame_time;
  SmoothFacing(
      poses, static_cast<uint32_t>(std::lround(options.facing_smoothing_seconds / 2.0 / row_time)));

  // Pass 2: the features, in the body frame of each row, velocities by central differences.
  const float inverse_size = 1.0f / track.leg_length;
  track.values.resize(size_t{rows} * kMotionFeatureDimension);
  for (uint32_t r = 0; r < rows; ++r) {
    const SampledPose& pose = poses[r];
    const uint32_t a = r > 0 ? r - 1 : r, b = std::min(r + 1, rows - 1);
    const float velocity_scale =
        b > a ? static_cast<float>(options.velocity_seconds / ((b - a) * row_time)) * inverse_size
              : 0.0f;
    float* out = track.values.data() + size_t{r} * kMotionFeatureDimension;
    for (uint32_t k = 0; k < kTracked; ++k) {
      const glm::vec3 local = InFacingFrame(pose.relative[k], pose.facing) * inverse_size;
      for (int c = 0; c < 3; ++c) *out++ = local[c];
    }
    for (uint32_t k = 0; k < kTracked; ++k) {
      const glm::vec3 velocity = poses[b].relative[k] - poses[a].relative[k];
      const glm::vec3 local = InFacingFrame(velocity, pose.facing) * velocity_scale;
      for (int c = 0; c < 3; ++c) *out++ = local[c];
    }
    const glm::vec3 local =
        InFacingFrame(poses[b].pelvis - poses[a].pelvis, pose.facing) * velocity_scale;
    for (int c = 0; c < 3; ++c) *out++ = local[c];
    *out++ = pose.pelvis_height * inverse_size;
    *out++ = SignedAngle(poses[a].facing, poses[b].facing) * velocity_scale * track.leg_length;
  }
  return track;
}

}  // namespace mogra
