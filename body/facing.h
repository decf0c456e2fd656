// Facing and the body frame: which way a body looks on the ground, and vectors in its frame.
//
// Conventions (BVH, Y up): in the rest pose a body faces +Z and its left is +X. The body frame
// at a pose is (lateral, up, forward): forward is the facing on the ground plane, up is +Y,
// lateral is positive to the body's left. Label features (annotate/knn_labels.h) and boundary
// features (synth/boundary_features.h) express pelvis-relative positions and velocities in it,
// so that neither changes when a take is moved or turned about the vertical.
#pragma once

#include <span>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "body/body_joints.h"

namespace mogra {

// Facing of the body on the ground plane (x, z), unit length: the perpendicular to the hip line,
// cross(left_hip - right_hip, up). In the BVH rest pose (Y up, left at +X) this is +Z.
// `positions` holds one frame's global joint positions (skeleton.joint_count() elements; only
// the hips are read). Returns (0, 0) when the hip line is vertical or the hips coincide.
glm::vec2 FacingDirection(std::span<const glm::vec3> positions, const FootJoints& feet);

// Lateral (positive to the left), up and forward components of `v` for a body facing `facing`
// ((x, z), unit length). Facing +Z, the left is +X. For float and double vectors.
template <typename Real>
glm::vec<3, Real> InFacingFrame(const glm::vec<3, Real>& v, const glm::vec<2, Real>& facing) {
  return {v.x * facing.y - v.z * facing.x, v.y, v.x * facing.x + v.z * facing.y};
}

}  // namespace mogra
