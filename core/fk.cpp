#include "core/fk.h"

#include <cassert>
#include <cmath>
#include <vector>

namespace mogra {
namespace {

// Quaternion of a rotation about one coordinate axis; cheaper than glm::angleAxis.
template <typename Real>
glm::qua<Real> AxisRotation(uint8_t axis, Real degrees) {
  constexpr Real kHalfDegreeToRadian = Real(0.5) * Real(3.14159265358979323846) / Real(180);
  const Real half = degrees * kHalfDegreeToRadian;
  const Real s = std::sin(half);
  glm::qua<Real> q(std::cos(half), Real(0), Real(0), Real(0));
  q[axis] = s;  // glm::quat indexes x, y, z, w
  return q;
}

template <typename Real>
glm::qua<Real> Rotation(const Skeleton& skeleton, uint32_t joint, std::span<const float> frame) {
  const JointChannels& c = skeleton.channels(joint);
  glm::qua<Real> q(Real(1), Real(0), Real(0), Real(0));
  for (uint8_t k = 0; k < c.rotation_count; ++k) {
    q = q * AxisRotation<Real>(c.rotation_axis[k], frame[c.first + c.rotation_column[k]]);
  }
  return q;
}

template <typename Real>
glm::vec<3, Real> Translation(const Skeleton& skeleton, uint32_t joint,
                              std::span<const float> frame) {
  const JointChannels& c = skeleton.channels(joint);
  glm::vec<3, Real> t(skeleton.offset(joint));
  for (int axis = 0; axis < 3; ++axis) {
    if (c.position[axis] >= 0) t[axis] = frame[c.first + c.position[axis]];
  }
  return t;
}

template <typename Real>
void GlobalPose(const Skeleton& skeleton, std::span<const float> frame,
                std::span<glm::vec<3, Real>> positions, std::span<glm::qua<Real>> rotations) {
  const uint32_t n = skeleton.joint_count();
  assert(positions.size() >= n && rotations.size() >= n);
  assert(frame.size() >= skeleton.channel_count());
  for (uint32_t j = 0; j < n; ++j) {
    const glm::qua<Real> local_rotation = Rotation<Real>(skeleton, j, frame);
    const glm::vec<3, Real> local_translation = Translation<Real>(skeleton, j, frame);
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

}  // namespace

template <typename Real>
glm::qua<Real> LocalRotation(const Skeleton& skeleton, uint32_t joint,
                             std::span<const float> frame) {
  return Rotation<Real>(skeleton, joint, frame);
}

template <typename Real>
glm::vec<3, Real> LocalTranslation(const Skeleton& skeleton, uint32_t joint,
                                   std::span<const float> frame) {
  return Translation<Real>(skeleton, joint, frame);
}

template glm::qua<float> LocalRotation<float>(const Skeleton&, uint32_t, std::span<const float>);
template glm::qua<double> LocalRotation<double>(const Skeleton&, uint32_t, std::span<const float>);
template glm::vec<3, float> LocalTranslation<float>(const Skeleton&, uint32_t,
                                                    std::span<const float>);
template glm::vec<3, double> LocalTranslation<double>(const Skeleton&, uint32_t,
                                                      std::span<const float>);

void ComputeGlobalPose(const Skeleton& skeleton, std::span<const float> frame,
                       std::span<glm::vec3> positions, std::span<glm::quat> rotations) {
  GlobalPose<float>(skeleton, frame, positions, rotations);
}

void ComputeGlobalPose(const Skeleton& skeleton, std::span<const float> frame,
                       std::span<glm::dvec3> positions, std::span<glm::dquat> rotations) {
  GlobalPose<double>(skeleton, frame, positions, rotations);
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
    std::span<glm::quat> frame_rotations = want_rotations ? rotations.subspan(base, n)
                                           : n > kStackJoints
                                               ? std::span<glm::quat>(heap_rotations)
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
