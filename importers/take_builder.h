// A skeleton of nodes and their per-frame local transforms → a stored Take.
//
// glTF and FBX describe a pose as each joint's local translation and rotation (a node's TRS);
// mogra stores BVH channels (core/skeleton.h, core/motion.h). BuildTake is the one conversion,
// shared by the glTF and FBX importers:
//   - the joints keep their order when it is parents-first, their names and their parents;
//   - every joint gets three rotation channels, Zrotation Yrotation Xrotation (R = Rz·Ry·Rx,
//     the order of the CMU conversions), from its local rotation each frame: the rest rotation of
//     a node is part of that rotation, since a mogra skeleton has none of its own. Angles are
//     unwrapped frame to frame (no 360° jumps), so they read as curves;
//   - a joint's OFFSET is its rest translation; the root, and any joint whose translation
//     moves from it by more than kTranslationTolerance in some frame, also gets Xposition
//     Yposition Zposition (the translation, which replaces the OFFSET: core/fk.h);
//   - positions are metres already (the importers convert), so the take's unit is "m" unless
//     the caller says how it was decided.
// FK of the built take reproduces the input transforms to float precision (tested).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "core/result.h"
#include "core/take.h"

namespace mogra {

// A translation that moves less than this (metres) from the rest translation is not animated.
inline constexpr double kTranslationTolerance = 1e-7;

struct NodeJoint {
  std::string name;
  int32_t parent = -1;                   // index of an earlier joint, -1 for the root
  glm::dvec3 rest_translation{0.0};      // metres, from the parent
  glm::dquat rest_rotation{1, 0, 0, 0};  // used only by a take without frames
};

struct NodePoses {
  uint32_t frames = 0;
  double frame_time = 0.0;  // seconds, > 0
  // frames × joints, frame-major: element f * joint_count + j.
  std::vector<glm::dvec3> translations;
  std::vector<glm::dquat> rotations;
};

struct TakeSource {
  std::string name;          // the take's name
  uint32_t source_root = 0;  // which take of the source file (its index)
  UnitDetection units;       // how lengths became metres
  std::vector<std::string> warnings;
};

// Fails with kInvalidInput naming the joint when the skeleton is not parents-first, has an empty
// or repeated name, or a transform is not finite or out of a float's range.
Result<Take> BuildTake(const std::vector<NodeJoint>& joints, const NodePoses& poses,
                       TakeSource source);

// Names made valid for a take (and for a BVH export of it), otherwise kept as they are: braces
// and control characters become '_', blanks at either end go, an empty name becomes
// "joint<i>" and a repeated one gets "~2", "~3"…; each change is a warning ("joint 12: ''
// renamed 'joint12' (no name)").
std::vector<std::string> MakeJointNames(const std::vector<std::string>& names,
                                        std::vector<std::string>& warnings);

}  // namespace mogra
