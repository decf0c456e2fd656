// Foot joints: which joints of a skeleton are the pelvis, the hips, the ankles and the toes.
//
// Contacts, segmenters and label rules all start here. Detection is by name first, across the
// naming schemes of common exporters (case-insensitive, namespace prefixes such as
// "mixamorig:" ignored):
//
//   CMU (MotionBuilder)  LeftUpLeg   LeftFoot   LeftToeBase
//   CMU (3dsMax)         LeftHip     LeftAnkle  LeftToe
//   Bandai Namco         UpperLeg_L  Foot_L     Toes_L
//   MocapBank            LeftHip     LeftAnkle  (none: the ankle's End Site is the toe tip)
//   Mixamo               mixamorig:LeftUpLeg  mixamorig:LeftFoot  mixamorig:LeftToeBase
//   Vicon                LFemur      LFoot      LToe / LToes
//   Xsens                LeftUpperLeg LeftFoot  LeftToe
//   Blender / Unreal     thigh.L, thigh_l, foot.L, foot_l, toe.L, ball_l
//   Kinect               HipLeft     AnkleLeft  FootLeft
//
// Sides come from "Left"/"Right" prefixes or suffixes, "L"/"R" prefixes ("LFoot", "L_Foot")
// and "_L"/".L"/"-L" suffixes. When names do not give both legs, the hierarchy does (see
// FindFootJoints).
#pragma once

#include <cstdint>
#include <span>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/result.h"
#include "core/skeleton.h"

namespace mogra {

// Joints of one leg, as indices into the skeleton; -1 when absent.
struct LegJoints {
  int32_t hip = -1;   // the thigh's root joint (femur head): LeftUpLeg, UpperLeg_L, …
  int32_t foot = -1;  // the ankle: LeftFoot, Foot_L, LeftAnkle, …
  int32_t toe = -1;   // the toe joint below the foot, or -1 (MocapBank has none)
};

struct FootJoints {
  // The lowest common ancestor of both hips. Not necessarily the BVH root: Bandai Namco's root
  // `joint_Root` sits still at the origin while its child `Hips` moves.
  int32_t pelvis = -1;
  LegJoints left, right;
  bool from_names = true;  // false when the hierarchy fallback decided
};

// Finds both legs of `skeleton`. Names first; otherwise the two leg-like chains below one
// branch (see foot_joints.cpp). The error (kUnsupported) names what is missing.
Result<FootJoints> FindFootJoints(const Skeleton& skeleton);

// Facing of the body on the ground plane (x, z), unit length: the perpendicular to the hip line,
// cross(left_hip - right_hip, up). In the BVH rest pose (Y up, left at +X) this is +Z.
// `positions` holds one frame's global joint positions (skeleton.joint_count() elements).
// Returns (0, 0) when the hip line is vertical or the hips coincide.
glm::vec2 FacingDirection(std::span<const glm::vec3> positions, const FootJoints& feet);

}  // namespace mogra
