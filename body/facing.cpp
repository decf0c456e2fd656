#include "body/facing.h"

#include <glm/geometric.hpp>

namespace mogra {

glm::vec2 FacingDirection(std::span<const glm::vec3> positions, const FootJoints& feet) {
  const glm::vec3 hip_line = positions[static_cast<size_t>(feet.left.hip)] -
                             positions[static_cast<size_t>(feet.right.hip)];
  // cross(hip_line, +Y) = (-hip_line.z, 0, hip_line.x), kept as (x, z).
  const glm::vec2 facing(-hip_line.z, hip_line.x);
  const float length = glm::length(facing);
  return length > 1e-9f ? facing / length : glm::vec2(0.0f);
}

}  // namespace mogra
