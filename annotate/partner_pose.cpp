#include "annotate/partner_pose.h"

#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "body/body_joints.h"
#include "body/facing.h"
#include "core/fk.h"

namespace mogra {
namespace {

struct GroundPose {
  glm::vec2 position;  // (x, z)
  glm::vec2 facing;    // unit
};

Result<GroundPose> PoseAt(const Take& take, uint32_t frame) {
  auto feet = FindFootJoints(take.skeleton);
  if (!feet) return feet.error();
  if (frame >= take.motion.frame_count()) {
    return MakeError(ErrorCode::kInvalidInput,
                     "frame " + std::to_string(frame) + " is past the take's " +
                         std::to_string(take.motion.frame_count()) + " frames");
  }
  std::vector<glm::vec3> positions(take.skeleton.joint_count());
  std::vector<glm::quat> rotations(take.skeleton.joint_count());
  ComputeGlobalPose(take.skeleton, take.motion.frame(frame), positions, rotations);
  const glm::vec2 facing = FacingDirection(positions, *feet);
  if (facing == glm::vec2(0.0f))
    return MakeError(ErrorCode::kInvalidInput, "the facing is undefined at that frame");
  const glm::vec3& pelvis = positions[feet->pelvis];
  return GroundPose{{pelvis.x, pelvis.z}, facing};
}

}  // namespace

Result<PartnerPose> ComputePartnerPose(const Take& a, uint32_t frame_a, const Take& b,
                                       uint32_t frame_b) {
  const double time_a = frame_a * a.motion.frame_time();
  const double time_b = frame_b * b.motion.frame_time();
  // B's frame at A's event time, on the shared clock.
  const double b_frames = std::round(time_a / b.motion.frame_time());
  const uint32_t b_at_a =
      static_cast<uint32_t>(std::min<double>(std::max(0.0, b_frames), b.motion.frame_count() - 1));
  auto pose_a = PoseAt(a, frame_a);
  if (!pose_a) return pose_a.error();
  auto pose_b = PoseAt(b, b_at_a);
  if (!pose_b) return pose_b.error();
  const glm::vec2 forward = pose_a->facing;
  const glm::vec2 left(forward.y, -forward.x);  // with facing +z and left +x in the BVH rest pose
  const glm::vec2 offset = pose_b->position - pose_a->position;
  PartnerPose out;
  out.dt = time_b - time_a;
  out.x = glm::dot(offset, left);
  out.z = glm::dot(offset, forward);
  out.heading = std::atan2(glm::dot(pose_b->facing, left), glm::dot(pose_b->facing, forward));
  return out;
}

}  // namespace mogra
