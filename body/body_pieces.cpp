#include "body/body_pieces.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace mogra::body_pieces {

glm::vec3 SafeNormalize(const glm::vec3& v, const glm::vec3& fallback) {
  const float length = glm::length(v);
  return length > 1e-8f && std::isfinite(length) ? v / length : fallback;
}

// Any unit vector perpendicular to the unit vector `d`.
glm::vec3 Perpendicular(const glm::vec3& d) {
  const glm::vec3 reference = std::abs(d.y) < 0.9f ? kUp : glm::vec3(1, 0, 0);
  return glm::normalize(glm::cross(reference, d));
}

// `v` without its component along the unit vector `d`, normalised (`fallback` when parallel).
glm::vec3 Orthogonal(const glm::vec3& v, const glm::vec3& d, const glm::vec3& fallback) {
  return SafeNormalize(v - glm::dot(v, d) * d, fallback);
}

// `chain` runs from an ancestor down to a descendant (at least one joint). Bones shorter than
// kMinBone are merged into the next one, so that every blend zone has room.
SkinPath ChainPath(std::span<const glm::vec3> pose, std::span<const int32_t> chain,
                   uint16_t upstream, uint16_t downstream, float blend_first, float blend_interior,
                   float blend_last) {
  SkinPath path;
  path.points.push_back(pose[chain[0]]);
  path.at.push_back(0.0f);
  path.drivers.push_back(upstream);
  for (size_t k = 1; k < chain.size(); ++k) {
    const float length = glm::distance(pose[chain[k]], path.points.back());
    if (!(length >= kMinBone)) continue;
    path.points.push_back(pose[chain[k]]);
    path.at.push_back(path.at.back() + length);
    path.drivers.push_back(static_cast<uint16_t>(chain[k - 1]));
  }
  path.drivers.push_back(downstream);
  const size_t n = path.points.size() - 1;
  path.blend.assign(n + 1, blend_interior);
  path.blend.front() = blend_first;
  path.blend.back() = blend_last;
  for (size_t j = 0; j <= n; ++j) {  // zones never overlap: at most two joints per vertex
    if (j > 0) path.blend[j] = std::min(path.blend[j], 0.45f * (path.at[j] - path.at[j - 1]));
    if (j < n) path.blend[j] = std::min(path.blend[j], 0.45f * (path.at[j + 1] - path.at[j]));
  }
  return path;
}

// Arc-length parameter of `p` on the path, extrapolated before the first and after the last
// point along the end bones.
float Project(const SkinPath& path, const glm::vec3& p) {
  const size_t n = path.points.size() - 1;
  if (n == 0) return 0.0f;
  float best_distance = INFINITY, best_s = 0.0f;
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 bone = path.points[i + 1] - path.points[i];
    const float length = path.at[i + 1] - path.at[i];
    const float along = glm::dot(p - path.points[i], bone) / length;
    float clamped = std::clamp(along, 0.0f, length);
    if (i == 0 && along < 0.0f) clamped = along;
    if (i + 1 == n && along > length) clamped = along;
    const glm::vec3 nearest = path.points[i] + (clamped / length) * bone;
    const float distance = glm::distance(p, nearest);
    if (distance < best_distance) {
      best_distance = distance;
      best_s = path.at[i] + clamped;
    }
  }
  return best_s;
}

Influence Weigh(const SkinPath& path, float s) {
  const size_t n = path.at.size() - 1;
  size_t nearest = 0;
  for (size_t j = 1; j <= n; ++j) {
    if (std::abs(s - path.at[j]) < std::abs(s - path.at[nearest])) nearest = j;
  }
  const float h = path.blend[nearest];
  const float delta = s - path.at[nearest];
  if (h > 0.0f && std::abs(delta) < h) {
    const float x = (delta + h) / (2.0f * h);
    return {path.drivers[nearest], path.drivers[nearest + 1], x * x * (3.0f - 2.0f * x)};
  }
  const uint16_t driver = delta < 0.0f ? path.drivers[nearest] : path.drivers[nearest + 1];
  return {driver, driver, 0.0f};
}

uint32_t MeshBuilder::Vertex(const glm::vec3& p, const Influence& influence) {
  mesh_.positions.push_back(p);
  mesh_.normals.emplace_back(0.0f);
  if (influence.a == influence.b || influence.wb <= 0.0f || influence.wb >= 1.0f) {
    const uint16_t joint = influence.wb >= 1.0f ? influence.b : influence.a;
    mesh_.joints.insert(mesh_.joints.end(), {joint, 0, 0, 0});
    mesh_.weights.insert(mesh_.weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
  } else {
    mesh_.joints.insert(mesh_.joints.end(), {influence.a, influence.b, 0, 0});
    mesh_.weights.insert(mesh_.weights.end(), {1.0f - influence.wb, influence.wb, 0.0f, 0.0f});
  }
  return static_cast<uint32_t>(mesh_.positions.size() - 1);
}

void MeshBuilder::Triangle(BodySurface surface, uint32_t a, uint32_t b, uint32_t c,
                           const glm::vec3& inside) {
  const glm::vec3& pa = mesh_.positions[a];
  glm::vec3 normal = glm::cross(mesh_.positions[b] - pa, mesh_.positions[c] - pa);
  const glm::vec3 centre = (pa + mesh_.positions[b] + mesh_.positions[c]) / 3.0f;
  if (glm::dot(normal, centre - inside) < 0.0f) {
    std::swap(b, c);
    normal = -normal;
  }
  mesh_.triangles[static_cast<size_t>(surface)].insert(
      mesh_.triangles[static_cast<size_t>(surface)].end(), {a, b, c});
  for (uint32_t v : {a, b, c}) mesh_.normals[v] += normal;  // area-weighted
}

void MeshBuilder::FinishNormals() {
  for (size_t v = 0; v < mesh_.normals.size(); ++v) {
    mesh_.normals[v] = SafeNormalize(mesh_.normals[v], kUp);
  }
}

// A closed tube through `rings`, with a pole vertex before the first ring and after the last.
// Every vertex of a ring takes the ring centre's weights on `path`.
void AppendTube(MeshBuilder& builder, std::span<const Ring> rings, int sides,
                const glm::vec3& first_pole, const glm::vec3& last_pole, const SkinPath& path) {
  const uint32_t pole_a = builder.Vertex(first_pole, Weigh(path, Project(path, first_pole)));
  std::vector<uint32_t> start(rings.size());
  for (size_t k = 0; k < rings.size(); ++k) {
    const Ring& r = rings[k];
    const Influence influence = Weigh(path, Project(path, r.centre));
    for (int j = 0; j < sides; ++j) {
      const double theta = 2.0 * std::numbers::pi * j / sides;
      const glm::vec3 p = r.centre + r.ru * static_cast<float>(std::cos(theta)) * r.u +
                          r.rv * static_cast<float>(std::sin(theta)) * r.v;
      const uint32_t index = builder.Vertex(p, influence);
      if (j == 0) start[k] = index;
    }
  }
  const uint32_t pole_b = builder.Vertex(last_pole, Weigh(path, Project(path, last_pole)));
  const auto at = [&](size_t k, int j) { return start[k] + static_cast<uint32_t>(j % sides); };
  for (int j = 0; j < sides; ++j) {
    builder.Triangle(rings.front().surface, pole_a, at(0, j), at(0, j + 1),
                     0.5f * (first_pole + rings.front().centre));
    for (size_t k = 0; k + 1 < rings.size(); ++k) {
      const glm::vec3 axis = 0.5f * (rings[k].centre + rings[k + 1].centre);
      builder.Triangle(rings[k].surface, at(k, j), at(k, j + 1), at(k + 1, j + 1), axis);
      builder.Triangle(rings[k].surface, at(k, j), at(k + 1, j + 1), at(k + 1, j), axis);
    }
    builder.Triangle(rings.back().surface, pole_b, at(rings.size() - 1, j + 1),
                     at(rings.size() - 1, j), 0.5f * (last_pole + rings.back().centre));
  }
}

// A convex hexahedron: corners 0-3 one face, 4-7 the opposite one in the same order; rigid to
// `joint`. Four vertices per face, so that its normals stay flat.
void AppendBox(MeshBuilder& builder, const std::array<glm::vec3, 8>& c, uint16_t joint,
               BodySurface surface) {
  glm::vec3 centre(0.0f);
  for (const glm::vec3& p : c) centre += p / 8.0f;
  const int faces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  for (const auto& face : faces) {
    uint32_t v[4];
    for (int k = 0; k < 4; ++k) v[k] = builder.Vertex(c[face[k]], {joint, joint, 0.0f});
    builder.Triangle(surface, v[0], v[1], v[2], centre);
    builder.Triangle(surface, v[0], v[2], v[3], centre);
  }
}

}  // namespace mogra::body_pieces
