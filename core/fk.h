// Forward kinematics: channel values → global joint positions and rotations.
//
// Conventions (BVH): a joint's local transform is T · R, where T is its translation and R the
// product of its rotation channels in file order (for "Zrotation Xrotation Yrotation",
// R = Rz · Rx · Ry; intrinsic rotations applied left to right). Any order of the three axes
// works, and a joint may carry fewer than three. T is the joint's OFFSET, except for axes that
// have a position channel, whose value replaces that axis of the OFFSET (the convention of
// MotionBuilder exports and of the Bandai Namco data, where every joint has position channels).
//
// Units: positions come out in the skeleton's units (metres for a built take), rotations as
// unit quaternions. All functions write into caller-owned buffers and never allocate.
//
// Precision: one implementation, instantiated for float (the hot path: import checks, export,
// contacts, label features) and for double (boundary features, whose takes may stand far from
// the origin). Channel values are read as float either way; the double form only keeps the
// accumulation down the hierarchy exact to double rounding.
#pragma once

#include <cstdint>
#include <span>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "core/motion.h"
#include "core/skeleton.h"

namespace mogra {

// Local rotation of `joint` from its rotation channels (degrees) in `frame`
// (LocalRotation<double> for double precision).
template <typename Real = float>
glm::qua<Real> LocalRotation(const Skeleton& skeleton, uint32_t joint,
                             std::span<const float> frame);
// Local translation of `joint`: OFFSET with position channels substituted.
template <typename Real = float>
glm::vec<3, Real> LocalTranslation(const Skeleton& skeleton, uint32_t joint,
                                   std::span<const float> frame);

// One frame. `positions` and `rotations` must hold skeleton.joint_count() elements.
void ComputeGlobalPose(const Skeleton& skeleton, std::span<const float> frame,
                       std::span<glm::vec3> positions, std::span<glm::quat> rotations);
void ComputeGlobalPose(const Skeleton& skeleton, std::span<const float> frame,
                       std::span<glm::dvec3> positions, std::span<glm::dquat> rotations);

// Frames [first, end) of `motion`, frame-major: element (f - first) * joint_count + j.
// Both spans must hold (end - first) * joint_count elements; `rotations` may be empty when only
// positions are wanted.
void ComputeGlobalPoses(const Skeleton& skeleton, const Motion& motion, uint32_t first,
                        uint32_t end, std::span<glm::vec3> positions,
                        std::span<glm::quat> rotations);

// Global position of every end site for one frame, given that frame's global joint pose.
// `out` must hold skeleton.end_sites().size() elements.
void ComputeEndSitePositions(const Skeleton& skeleton, std::span<const glm::vec3> positions,
                             std::span<const glm::quat> rotations, std::span<glm::vec3> out);

extern template glm::qua<float> LocalRotation<float>(const Skeleton&, uint32_t,
                                                     std::span<const float>);
extern template glm::qua<double> LocalRotation<double>(const Skeleton&, uint32_t,
                                                       std::span<const float>);
extern template glm::vec<3, float> LocalTranslation<float>(const Skeleton&, uint32_t,
                                                           std::span<const float>);
extern template glm::vec<3, double> LocalTranslation<double>(const Skeleton&, uint32_t,
                                                             std::span<const float>);

}  // namespace mogra
