// The volume of a character as one capsule per bone (issue 13): players' limbs against each
// other, and the ball against players. Self-contained body knowledge (which bones, what radii)
// that can move to the body module once it exists.
//
// A capsule is a segment between two body points plus a radius. A body point is a joint's
// position plus, optionally, an offset in that joint's frame (a fingertip, the top of the head):
//   point = position[joint] + rotation[joint] · offset.
// Bones come from the skeleton's structure (FindFootJoints, FindKeyJoints): the pelvis across
// the hips, the spine from the pelvis to the head, each arm from the chest branch to the
// fingertips, each leg from the hip to the toe tip. Bones shorter than 2 cm (CMU's zero-length
// LHipJoint, Neck, LeftShoulder) are merged into their neighbours. Radii are adult averages
// (metres, listed in body_capsules.cpp).
//
// Penetration depth between two bodies: the largest (r_a + r_b − distance between the segments)
// over every pair of capsules, 0 when no pair overlaps. Units: metres; positions are global
// (Y up). Functions write into caller-owned spans and never allocate.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "core/result.h"
#include "core/skeleton.h"

namespace mogra {

// What a capsule covers (not body/dialects.h's BodyPart, which names joints).
enum class CapsulePart : uint8_t {
  kPelvis,
  kTorso,
  kNeck,
  kHead,
  kClavicle,
  kUpperArm,
  kForearm,
  kHand,
  kThigh,
  kShin,
  kFoot,
};

const char* CapsulePartName(CapsulePart part);

struct BodyPoint {
  uint32_t joint = 0;
  glm::vec3 offset{0.0f};  // in the joint's frame; 0 = the joint itself
};

struct BodyCapsule {
  uint16_t a = 0, b = 0;  // indices into BodyModel::points
  float radius = 0.0f;
  CapsulePart part = CapsulePart::kTorso;
  int8_t side = 0;    // -1 left, +1 right, 0 centre
  uint8_t group = 0;  // kTrunk, kLeftArm, kRightArm, kLeftLeg, kRightLeg
};

// Capsules in groups, each bounded by one capsule (GroupBounds): two bodies' groups whose
// bounds are apart need no capsule test.
enum BodyGroup : uint8_t { kTrunk, kLeftArm, kRightArm, kLeftLeg, kRightLeg, kBodyGroups };

struct BodyModel {
  std::vector<BodyPoint> points;
  std::vector<BodyCapsule> capsules;
  uint16_t pelvis = 0;                              // the pelvis joint's point
  uint16_t left_hand = 0, right_hand = 0;           // the wrists' points
  uint16_t left_fingers = 0, right_fingers = 0;     // the fingertips' points
  uint16_t head = 0;                                // the head joint's point
  std::string CapsuleName(uint32_t capsule) const;  // "left forearm"
};

// Fails (kUnsupported) when the skeleton has no legs or no upper body (FindFootJoints,
// FindKeyJoints).
Result<BodyModel> BuildBodyModel(const Skeleton& skeleton);

// The same body in fewer capsules, for the sampler's many tests (13 instead of about 22 on the
// CMU skeleton): the torso in one capsule from the pelvis to the top of the chest, the head
// without the neck, each arm as the upper arm and one capsule from the elbow to the fingertips
// (no collarbone: inside the torso), each leg as the thigh, the shin and one capsule from the
// ankle to the toe tip. Same points as `fine`.
BodyModel CoarseBodyModel(const BodyModel& fine);

// The body points of one frame from its FK result (ComputeGlobalPose). `out` holds
// model.points.size() elements.
void ComputeBodyPoints(const BodyModel& model, std::span<const glm::vec3> positions,
                       std::span<const glm::quat> rotations, std::span<glm::vec3> out);

// Distance between segments [p1, q1] and [p2, q2] (closest points; degenerate segments are
// points).
float SegmentDistance(const glm::vec3& p1, const glm::vec3& q1, const glm::vec3& p2,
                      const glm::vec3& q2);
// Distance from point c to segment [p, q].
float PointSegmentDistance(const glm::vec3& c, const glm::vec3& p, const glm::vec3& q);

struct Penetration {
  float depth = 0.0f;  // metres; 0: apart or touching
  uint16_t capsule_a = 0, capsule_b = 0;
};

// The deepest overlap between body a and body b (their points, as ComputeBodyPoints gives).
// Pairs whose bounding boxes are apart are skipped; the result is the same as testing every
// pair (BodyPenetrationAllPairs, the reference for tests).
Penetration BodyPenetration(const BodyModel& model, std::span<const glm::vec3> a,
                            std::span<const glm::vec3> b);
Penetration BodyPenetrationAllPairs(const BodyModel& model, std::span<const glm::vec3> a,
                                    std::span<const glm::vec3> b);

// A capsule holding every capsule of a group: its axis joins the group's two farthest points.
struct GroupBound {
  glm::vec3 a{0.0f}, b{0.0f};
  float radius = -1.0f;  // < 0: an empty group
};
// The bound of each group (kBodyGroups of them).
void GroupBounds(const BodyModel& model, std::span<const glm::vec3> body,
                 std::span<GroupBound> out);
// Bit j of result[i]: group i of body a may touch group j of body b (their bounds overlap).
void MeetingGroups(std::span<const GroupBound> a, std::span<const GroupBound> b,
                   uint8_t (&meets)[kBodyGroups]);
// BodyPenetration testing only the capsules of groups that meet (the same result).
Penetration GroupedPenetration(const BodyModel& model, std::span<const glm::vec3> a,
                               std::span<const glm::vec3> b, const uint8_t (&meets)[kBodyGroups]);

// The deepest overlap of a sphere with a body's capsules, skipping capsules whose bit is set in
// `skip` (bit i = capsule i; a holder's hands and forearms touch the ball they hold). `capsule`
// receives the deepest one.
float SpherePenetration(const BodyModel& model, std::span<const glm::vec3> body,
                        const glm::vec3& centre, float radius, uint64_t skip,
                        uint16_t* capsule = nullptr);

// Bits of the capsules of one side's hand and forearm (side -1 left, +1 right).
uint64_t ArmCapsules(const BodyModel& model, int side);

// How far any capsule reaches from the pelvis on the ground plane (metres): no body part lies
// outside the vertical cylinder of this radius around the pelvis.
float HorizontalReach(const BodyModel& model, std::span<const glm::vec3> body);

}  // namespace mogra
