// Every player's body (body_capsules.h) at every frame of the final, post-processed motions:
// what the ball track, the scene's measures and the contact sheet all read, computed once.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/motion.h"
#include "core/skeleton.h"
#include "synth/body_capsules.h"

namespace mogra {

struct SceneBodies {
  BodyModel model;
  uint32_t players = 0, frames = 0, points = 0;
  std::vector<glm::vec3> world;  // (player · frames + frame) · points + point, metres

  std::span<const glm::vec3> at(uint32_t player, uint32_t frame) const {
    return {world.data() + (static_cast<size_t>(player) * frames + frame) * points, points};
  }
  glm::vec2 pelvis(uint32_t player, uint32_t frame) const {
    const glm::vec3& p = at(player, frame)[model.pelvis];
    return {p.x, p.z};
  }
  // The facing on the ground (radians, 0 = +z): perpendicular to the hip line (the pelvis
  // capsule runs from the left hip to the right hip).
  float heading(uint32_t player, uint32_t frame) const;
  // The palm: halfway from the wrist to the fingertips (side -1 left, +1 right).
  glm::vec3 palm(uint32_t player, uint32_t frame, int side) const;
  // The shoulder: the first point of the upper arm (side -1 left, +1 right).
  glm::vec3 shoulder(uint32_t player, uint32_t frame, int side) const;
};

// FK of every frame of every motion (all on `skeleton`); motions shorter than the longest
// repeat their last frame.
SceneBodies ComputeSceneBodies(const BodyModel& model, const Skeleton& skeleton,
                               std::span<const Motion> motions);

}  // namespace mogra
