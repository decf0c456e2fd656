// Planar geometry shared by the scene's splicing (scene_instantiate.cpp), sampling
// (scene_sampling.cpp), constraints (scene_constraints.cpp) and measures (scene_measures.cpp).
// Internal to synth/. Metres on the ground plane (x, z), headings in radians (0 = +z, positive
// towards +x).
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/vec2.hpp>

namespace mogra::scene_geometry {

inline constexpr double kPi = 3.14159265358979323846;

// sqrt(x² + y²) without std::hypot's overflow guards, which cost more than the sampler can
// afford in its inner loop (distances here are metres on a court).
inline float Length(float x, float y) {
  return std::sqrt(x * x + y * y);
}

// Radians between a heading and a direction, in [0, π].
inline double AngleBetween(float heading, glm::vec2 direction) {
  if (direction.x == 0.0f && direction.y == 0.0f) return 0.0;
  double d = std::atan2(direction.x, direction.y) - heading;
  d = std::fmod(d + kPi, 2 * kPi);
  if (d < 0) d += 2 * kPi;
  return std::abs(d - kPi);
}

inline double DistanceToSegment(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
  const glm::vec2 ab = b - a;
  const float length2 = ab.x * ab.x + ab.y * ab.y;
  float t = length2 > 0 ? ((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / length2 : 0.0f;
  t = std::clamp(t, 0.0f, 1.0f);
  const glm::vec2 q = a + t * ab;
  return Length(p.x - q.x, p.y - q.y);
}

inline double OutsideBand(double d, double near, double far) {
  if (d < near) return near - d;
  if (d > far) return d - far;
  return 0.0;
}

}  // namespace mogra::scene_geometry
