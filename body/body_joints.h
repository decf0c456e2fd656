// Body joints: which joints of a skeleton are the pelvis, the legs (hip, ankle, toe), the hands
// and the head.
//
// Contacts, segmenters, label rules and features, boundary features and synthesis all start
// here. Three ways, in order:
//
//  1. The skeleton's dialect (body/dialects.h), when it has every joint of a known one: its
//     thighs, feet, toes, hands and head by the table.
//  2. Generic name rules, across the naming schemes of common exporters (case-insensitive,
//     namespace prefixes such as "mixamorig:" ignored, JointNameCore):
//
//       CMU (MotionBuilder)  LeftUpLeg   LeftFoot   LeftToeBase  LeftHand
//       CMU (3dsMax)         LeftHip     LeftAnkle  LeftToe      LeftWrist
//       Bandai Namco         UpperLeg_L  Foot_L     Toes_L       Hand_L
//       MocapBank            LeftHip     LeftAnkle  (none: the ankle's End Site is the toe tip)
//       Mixamo               mixamorig:LeftUpLeg  mixamorig:LeftFoot  mixamorig:LeftToeBase
//       Vicon                LFemur      LFoot      LToe / LToes  LWrist
//       Xsens                LeftUpperLeg LeftFoot  LeftToe
//       Blender / Unreal     thigh.L, thigh_l, foot.L, foot_l, toe.L, ball_l, hand.L, hand_l
//       Kinect               HipLeft     AnkleLeft  FootLeft     HandLeft
//
//     A name is a side word ("Left"/"Right"/"L"/"R", before or after, SideOfPart) and a part:
//     upleg, upperleg, hip, femur, thigh (the hip); ankle; foot; toebase, toe, toes, ball (the
//     toe); hand, wrist (the hand). Kinect names both an ankle and a foot: its "AnkleLeft" is
//     the ankle and its "FootLeft" the toe. The head is the joint named "head".
//  3. The hierarchy and the rest pose, when names say nothing (see FindFootJoints,
//     FindKeyJoints).
#pragma once

#include <cstdint>

#include "body/dialects.h"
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
  // The lowest common ancestor of both hips (or the dialect's pelvis when that is an ancestor of
  // both). Not necessarily the BVH root: Bandai Namco's root `joint_Root` sits still at the
  // origin while its child `Hips` moves.
  int32_t pelvis = -1;
  LegJoints left, right;
  bool from_names = true;  // false when the hierarchy fallback decided
};

// Finds both legs of `skeleton`: by its dialect, by the name rules, else the two leg-like chains
// below one branch (body_joints.cpp). The error (kUnsupported) names what is missing.
Result<FootJoints> FindFootJoints(const Skeleton& skeleton,
                                  const JointNaming& naming = JointNaming::Builtin());

// The joints that place a body: pelvis, feet, hands and head, as skeleton indices.
struct KeyJoints {
  int32_t pelvis = -1;
  int32_t left_foot = -1, right_foot = -1;  // FootJoints' ankles
  int32_t left_hand = -1, right_hand = -1;
  int32_t head = -1;
  bool hands_from_names = true;  // false: the rest pose's lateral extremes were used
  bool head_from_name = true;    // false: the rest pose's highest upper-body joint was used
};

// Hands are the dialect's, else the joints named exactly side + "hand"/"wrist" ("LeftHand",
// "Hand_L", "hand.L", "HandLeft", "LWrist"; "LeftHandIndex1" is a finger, not a hand), the first
// in index order; otherwise the upper-body joints (not below either hip) farthest to each side
// of the pelvis in the rest pose (the arms of a T or A pose). The head is the dialect's, else
// the joint named "head", otherwise the highest upper-body joint in the rest pose. Fails
// (kUnsupported) when the skeleton has no upper body, and (kInvalidInput) when `feet` does not
// belong to it.
Result<KeyJoints> FindKeyJoints(const Skeleton& skeleton, const FootJoints& feet,
                                const JointNaming& naming = JointNaming::Builtin());

// Both, found once per skeleton: what boundary features, label features and synthesis read.
struct BodyJoints {
  FootJoints feet;
  KeyJoints key;
};
// FindFootJoints then FindKeyJoints; their errors (kUnsupported: no legs, no upper body) pass.
Result<BodyJoints> FindBodyJoints(const Skeleton& skeleton,
                                  const JointNaming& naming = JointNaming::Builtin());

// Length of a leg in the skeleton's units (metres for a built take): the sum of the bone offsets
// from the hip down to the ankle, thigh plus shin. Bones are rigid, so it does not depend on the
// pose. 0 when the leg's joints are missing or the ankle is not below the hip in the hierarchy.
float LegLength(const Skeleton& skeleton, const LegJoints& leg);
// The mean of both legs' LegLength: the body size that label rules normalise speeds by.
float MeanLegLength(const Skeleton& skeleton, const FootJoints& feet);

}  // namespace mogra
