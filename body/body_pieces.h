// Internal to mogra_body: the pieces BuildBodyMesh (body_mesh.cpp) assembles a body from: closed
// tubes of elliptical rings and boxes, written into a BodyMesh, their vertices weighted along a
// chain of joints (a bone parent → child moves with the parent; across each joint the weight
// blends from one side's joint to the other's). Not for callers outside body/. Metres.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "body/body_mesh.h"

namespace mogra::body_pieces {

inline constexpr float kMinBone = 1e-4f;  // metres; shorter bones are merged into the next
inline const glm::vec3 kUp(0.0f, 1.0f, 0.0f);

glm::vec3 SafeNormalize(const glm::vec3& v, const glm::vec3& fallback);
// Any unit vector perpendicular to the unit vector `d`.
glm::vec3 Perpendicular(const glm::vec3& d);
// `v` without its component along the unit vector `d`, normalised (`fallback` when parallel).
glm::vec3 Orthogonal(const glm::vec3& v, const glm::vec3& d, const glm::vec3& fallback);

// A polyline through joint positions; bone i (points i → i+1) moves with drivers[i + 1],
// the part before the first point with drivers[0], the part after the last with drivers.back().
// Across point j the weight goes from drivers[j] to drivers[j + 1] over [at[j] ± blend[j]].
struct SkinPath {
  std::vector<glm::vec3> points;
  std::vector<float> at;  // arc length of each point
  std::vector<uint16_t> drivers;
  std::vector<float> blend;
};

struct Influence {
  uint16_t a = 0, b = 0;
  float wb = 0.0f;  // weight of b; a gets 1 - wb
};

// `chain` runs from an ancestor down to a descendant (at least one joint), `pose` holds every
// joint's position. Bones shorter than kMinBone are merged into the next one; blend zones are
// narrowed so that they never overlap (at most two joints per vertex).
SkinPath ChainPath(std::span<const glm::vec3> pose, std::span<const int32_t> chain,
                   uint16_t upstream, uint16_t downstream, float blend_first, float blend_interior,
                   float blend_last);
// Arc-length parameter of `p` on the path, extrapolated before the first and after the last
// point along the end bones.
float Project(const SkinPath& path, const glm::vec3& p);
// The weights at arc length `s`: smoothstep across the nearest joint's zone, else one joint.
Influence Weigh(const SkinPath& path, float s);

// Appends vertices and triangles to a BodyMesh; normals accumulate per triangle and are
// normalised by FinishNormals.
class MeshBuilder {
 public:
  explicit MeshBuilder(BodyMesh& mesh) : mesh_(mesh) {}
  uint32_t Vertex(const glm::vec3& p, const Influence& influence);
  // A triangle wound counter-clockwise seen from outside: `inside` is a point inside the piece
  // near the triangle (a tube's axis, a box's centre).
  void Triangle(BodySurface surface, uint32_t a, uint32_t b, uint32_t c, const glm::vec3& inside);
  void FinishNormals();

 private:
  BodyMesh& mesh_;
};

// One cross-section of a tube: an ellipse with half-axes ru along u and rv along v.
struct Ring {
  glm::vec3 centre, u, v;
  float ru = 0.0f, rv = 0.0f;
  BodySurface surface = BodySurface::kSkin;  // of the band from this ring to the next
};

// A closed tube through `rings` (`sides` vertices each), with a pole vertex before the first
// ring and after the last. Every vertex of a ring takes the ring centre's weights on `path`.
void AppendTube(MeshBuilder& builder, std::span<const Ring> rings, int sides,
                const glm::vec3& first_pole, const glm::vec3& last_pole, const SkinPath& path);

// A convex hexahedron: corners 0-3 one face, 4-7 the opposite one in the same order; rigid to
// `joint`. Four vertices per face, so that its normals stay flat.
void AppendBox(MeshBuilder& builder, const std::array<glm::vec3, 8>& c, uint16_t joint,
               BodySurface surface);

}  // namespace mogra::body_pieces
