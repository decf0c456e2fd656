#include "core/fk.h"

#include <cassert>
#include <cmath>
#include <vector>

namespace mogra {
namespace {

constexpr float kHalfDegreeToRadian = 0.5f * 3.14159265358979323846f / 180.0f;

// Quaternion of a rotation about one coordinate axis; cheaper than glm::angleAxis.
glm::quat AxisRotation(uint8_t axis, float degrees) {
  const float half = degrees * kHalfDegreeToRadian;
  const float s = std::sin(half);
  glm::quat q(std::cos(half), 0.0f, 0.0f, 0.0f);
  q[axis] = s;  // glm::quat indexes x, y, z, w
  return q;
}

}  // namespace

glm::quat LocalRotation(const Skeleton& skeleton, uint32_t joint, std::span<const float> frame) {
  const JointChannels& c = skeleton.channels(joint);
  glm::quat q(1.0f, 0.0f, 0.0f, 0.0f);
  for (uint8_t k = 0; k < c.rotation_count; ++k) {
    q = q * AxisRotation(c.rotation_axis[k], frame[c.first + c.rotation_column[k]]);
  }
  return q;
}

glm::vec3 LocalTranslation(const Skeleton& skeleton, uint32_t joint, std::span<const float> frame) {
  const JointChannels& c = skeleton.channels(joint);
  glm::vec3 t = skeleton.offset(joint);
  for (int axis = 0; axis < 3; ++axis) {
    if (c.position[axis] >= 0) t[axis] = frame[c.first + c.position[axis]];
  }
  return t;
}

void ComputeGlobalPose(const Skeleton& skeleton, std::span<const float> frame,
                       std::span<glm::vec3> positions, std::span<glm::quat> rotations) {
  const uint32_t n = skeleton.joint_count();
  assert(positions.size() >= n && rotations.size() >= n);
  assert(frame.size() >= skeleton.channel_count());
  for (uint32_t j = 0; j < n; ++j) {
    const glm::quat local_rotation = LocalRotation(skeleton, j, frame);
    const glm::vec3 local_translation = LocalTranslation(skeleton, j, frame);
    const int32_t p = skeleton.parent(j);
    if (p < 0) {
      positions[j] = local_translation;
      rotations[j] = local_rotation;
    } else {
      positions[j] = positions[p] + rotations[p] * local_translation;
      rotations[j] = rotations[p] * local_rotation;
    }
  }
}

void ComputeGlobalPoses(const Skeleton& skeleton, const Motion& motion, uint32_t first,
                        uint32_t end, std::span<glm::vec3> positions,
                        std::span<glm::quat> rotations) {
  const uint32_t n = skeleton.joint_count();
  assert(end >= first && end <= motion.frame_count());
  assert(positions.size() >= static_cast<size_t>(end - first) * n);
  // Positions alone still need every rotation; keep one frame of them on the stack when small.
  constexpr uint32_t kStackJoints = 256;
  glm::quat stack_rotations[kStackJoints];
  std::vector<glm::quat> heap_rotations;
  const bool want_rotations = !rotations.empty();
  if (!want_rotations && n > kStackJoints) heap_rotations.resize(n);
  for (uint32_t f = first; f < end; ++f) {
    const size_t base = static_cast<size_t>(f - first) * n;
    std::span<glm::quat> frame_rotations =
        want_rotations ? rotations.subspan(base, n)
        : n > kStackJoints ? std::span<glm::quat>(heap_rotations)
                           : std::span<glm::quat>(stack_rotations, n);
    ComputeGlobalPose(skeleton, motion.frame(f), positions.subspan(base, n), frame_rotations);
  }
}

void ComputeEndSitePositions(const Skeleton& skeleton, std::span<const glm::vec3> positions,
                             std::span<const glm::quat> rotations, std::span<glm::vec3> out) {
  const auto sites = skeleton.end_sites();
  assert(out.size() >= sites.size());
  for (size_t i = 0; i < sites.size(); ++i) {
    out[i] = positions[sites[i].parent] + rotations[sites[i].parent] * sites[i].offset;
  }
}

}  // namespace mogra
