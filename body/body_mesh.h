// Body mesh: a skinned stand-in body for a skeleton, shaped as a person, so that every glTF
// mogra writes (mogra export, scene.glb of mogra synth and the tactics board) shows players,
// not sticks.
//
// What it builds, when the skeleton's body parts are found (FindBodyJoints; the dialect table
// for elbows, knees and shoulders, else the hierarchy):
//   - per leg a thigh (hip → knee) and a shin (knee → ankle), per arm an upper arm
//     (shoulder → elbow) and a forearm (elbow → wrist): closed tapered tubes with rounded ends,
//     thick at the hip and shoulder, thinner at the knee and elbow, with a calf and a forearm
//     bulge;
//   - a torso from below the hip joints to the shoulder line, elliptical in section, its width
//     from the hip and shoulder joints, its depth a fraction of its width;
//   - a neck tube, a head ellipsoid, a box per hand, and per foot a sole-flat wedge from the heel
//     to the ball of the foot plus a toe box.
// Sizes come from the skeleton's own measures: limb radii scale with the mean leg length
// (thigh + shin; 0.86 m is scale 1), widths with the hip and shoulder joint spacing, so a
// child-sized or a Bandai Namco skeleton gets its own body.
//
// Skinning: a tube's cross-sections are weighted along the chain of joints it covers; a bone
// parent → child moves with its parent joint, and across each joint the weight blends smoothly
// from one side's joint to the other's over a zone as wide as the limb there, the same function
// for both segments that meet, so knees and elbows bend without cracking. Each vertex has at most
// two joints of non-zero weight (four slots, the rest zero), the weights summing to 1. Hands,
// feet and toes are rigid to their joint.
//
// The bind pose: the mesh is built around the joints in one pose and comes with each joint's
// global transform in it (the inverse bind matrices a writer stores). It is the skeleton's rest
// pose when that stands upright (Y up: head above the pelvis, ankles below it, as CMU's T-pose);
// otherwise the first frame of `motion` that does (Bandai Namco's rest pose lays every bone along
// +X; only its frames stand), otherwise frame 0, or the rest pose when there are no frames.
//
// Skeletons whose legs, arms or head are not found get one tapered capsule per bone (radius from
// its length, all "jersey"), blended across joints the same way, in the rest pose.
//
// Units: metres, Y up (mogra's convention). The mesh is a few thousand vertices (about 3,200 for
// a body; per-bone capsules: 170 per bone).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "body/dialects.h"
#include "core/motion.h"
#include "core/skeleton.h"

namespace mogra {

// What a triangle shows, for materials: skin (arms, legs, neck, head, hands), the jersey (upper
// torso), the shorts (lower torso and upper thighs), shoes (feet and toes).
enum class BodySurface : uint8_t { kSkin, kJersey, kShorts, kShoes };
inline constexpr size_t kBodySurfaceCount = 4;
// "skin", "jersey", "shorts", "shoes".
std::string_view BodySurfaceName(BodySurface surface);

struct BodyMesh {
  std::vector<glm::vec3> positions;  // in the bind pose, metres
  std::vector<glm::vec3> normals;    // unit length, pointing out
  std::vector<uint16_t> joints;      // 4 per vertex: skeleton joint indices
  std::vector<float> weights;        // 4 per vertex, in [0, 1], summing to 1 (unused slots 0)
  // Triangles (three vertex indices each, counter-clockwise seen from outside) per BodySurface.
  std::array<std::vector<uint32_t>, kBodySurfaceCount> triangles;
  // Each joint's global transform in the bind pose (the inverse bind matrices undo these).
  std::vector<glm::vec3> bind_positions;
  std::vector<glm::quat> bind_rotations;
  bool from_body_parts = false;  // false: one capsule per bone (the body parts were not found)
  bool bind_is_rest = true;      // false: the bind pose is frame bind_frame of the motion
  uint32_t bind_frame = 0;
};

// The body of `skeleton` (metres; at least one joint, at most 65,536). `motion` (matching the
// skeleton, possibly without frames) only chooses the bind pose.
BodyMesh BuildBodyMesh(const Skeleton& skeleton, const Motion& motion,
                       const JointNaming& naming = JointNaming::Builtin());

}  // namespace mogra
