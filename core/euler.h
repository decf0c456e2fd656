// Rotation channels from a quaternion: the inverse of mogra::LocalRotation (core/fk.h), so that
// edited poses (retargeting, synthesis's root placement, seam blending, IK) can be written back
// as BVH channels.
#pragma once

#include <span>

#include <glm/gtc/quaternion.hpp>

#include "core/skeleton.h"

namespace mogra {

// Angles in degrees (a0, a1, a2) with q = R_axes[0](a0) · R_axes[1](a1) · R_axes[2](a2), axes
// 0 = X, 1 = Y, 2 = Z, all distinct. The middle angle lies in [-90°, 90°]; at ±90° (gimbal lock)
// the last angle is 0. Computed in double precision.
void EulerDegreesFromQuat(const glm::dquat& q, const uint8_t (&axes)[3], double (&degrees)[3]);
void EulerDegreesFromQuat(const glm::quat& q, const uint8_t (&axes)[3], float (&degrees)[3]);

// Writes joint `joint`'s rotation channels in `frame` so that LocalRotation returns `q`. A joint
// with fewer than three rotation channels gets the angles of its own axes from the decomposition
// completed with the missing axes (exact only when q has no rotation about those); false when
// it has no rotation channel at all.
bool SetLocalRotation(const Skeleton& skeleton, uint32_t joint, const glm::dquat& q,
                      std::span<float> frame);
bool SetLocalRotation(const Skeleton& skeleton, uint32_t joint, const glm::quat& q,
                      std::span<float> frame);

// Writes joint `joint`'s position channels (those it has) from `t` (metres).
void SetLocalTranslation(const Skeleton& skeleton, uint32_t joint, const glm::vec3& t,
                         std::span<float> frame);

}  // namespace mogra
