// Every player's body at every frame of the final motions (scene_bodies.h), and where its hips
// face, its palms and shoulders are.
#include "synth/scene_bodies.h"

#include <algorithm>
#include <cmath>

#include "core/fk.h"

namespace mogra {

float SceneBodies::heading(uint32_t player, uint32_t frame) const {
  const BodyCapsule& hips = model.capsules.front();  // BuildBodyModel: the pelvis comes first
  const std::span<const glm::vec3> body = at(player, frame);
  const glm::vec3 across = body[hips.a] - body[hips.b];  // right hip → left hip
  // cross(across, up) on the ground, as FacingDirection: +z in the BVH rest pose.
  const glm::vec2 facing(-across.z, across.x);
  if (facing.x == 0.0f && facing.y == 0.0f) return 0.0f;
  return std::atan2(facing.x, facing.y);
}

glm::vec3 SceneBodies::palm(uint32_t player, uint32_t frame, int side) const {
  const std::span<const glm::vec3> body = at(player, frame);
  return side < 0 ? 0.5f * (body[model.left_hand] + body[model.left_fingers])
                  : 0.5f * (body[model.right_hand] + body[model.right_fingers]);
}

glm::vec3 SceneBodies::shoulder(uint32_t player, uint32_t frame, int side) const {
  const std::span<const glm::vec3> body = at(player, frame);
  for (const BodyCapsule& c : model.capsules) {
    if (c.part == CapsulePart::kUpperArm && c.side == side) return body[c.a];
  }
  return body[model.head];
}

SceneBodies ComputeSceneBodies(const BodyModel& model, const Skeleton& skeleton,
                               std::span<const Motion> motions) {
  SceneBodies out;
  out.model = model;
  out.players = static_cast<uint32_t>(motions.size());
  out.points = static_cast<uint32_t>(model.points.size());
  for (const Motion& m : motions) out.frames = std::max(out.frames, m.frame_count());
  out.world.resize(static_cast<size_t>(out.players) * out.frames * out.points);
  std::vector<glm::vec3> positions(skeleton.joint_count());
  std::vector<glm::quat> rotations(skeleton.joint_count());
  for (uint32_t p = 0; p < out.players; ++p) {
    const Motion& motion = motions[p];
    for (uint32_t f = 0; f < out.frames; ++f) {
      std::span<glm::vec3> target(
          out.world.data() + (static_cast<size_t>(p) * out.frames + f) * out.points, out.points);
      if (motion.frame_count() == 0) {
        std::fill(target.begin(), target.end(), glm::vec3(0.0f));
        continue;
      }
      if (f < motion.frame_count()) {
        ComputeGlobalPose(skeleton, motion.frame(f), positions, rotations);
        ComputeBodyPoints(model, positions, rotations, target);
      } else {
        std::span<const glm::vec3> last = out.at(p, f - 1);
        std::copy(last.begin(), last.end(), target.begin());
      }
    }
  }
  return out;
}

}  // namespace mogra
