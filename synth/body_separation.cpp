#include "synth/body_separation.h"

#include <algorithm>
#include <cmath>

#include "synth/scene_bodies.h"

namespace mogra {
namespace {

// The closest points of two segments' parameters, for the push direction.
glm::vec3 ClosestOnSegment(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b) {
  const glm::vec3 ab = b - a;
  const float l2 = glm::dot(ab, ab);
  const float t = l2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / l2, 0.0f, 1.0f) : 0.0f;
  return a + t * ab;
}

}  // namespace

double SeparateBodies(const BodyModel& model, const Skeleton& skeleton,
                      std::vector<Motion>& motions, std::vector<PostProcessReport>& reports,
                      const SeparationOptions& options) {
  const uint32_t players = static_cast<uint32_t>(motions.size());
  double deepest = 0.0;
  for (uint32_t pass = 0; pass <= options.passes; ++pass) {
    const SceneBodies bodies = ComputeSceneBodies(model, skeleton, motions);
    const uint32_t frames = bodies.frames;
    std::vector<std::vector<glm::vec2>> push(players,
                                             std::vector<glm::vec2>(frames, glm::vec2(0.0f)));
    deepest = 0.0;
    bool any = false;
    for (uint32_t f = 0; f < frames; ++f) {
      for (uint32_t i = 0; i < players; ++i) {
        for (uint32_t j = i + 1; j < players; ++j) {
          const Penetration hit = BodyPenetration(model, bodies.at(i, f), bodies.at(j, f));
          deepest = std::max<double>(deepest, hit.depth);
          if (hit.depth <= options.tolerance_m || pass == options.passes) continue;
          // Along the ground, from b's capsule towards a's (the pelvises when they coincide).
          const BodyCapsule& ca = model.capsules[hit.capsule_a];
          const BodyCapsule& cb = model.capsules[hit.capsule_b];
          const std::span<const glm::vec3> a = bodies.at(i, f), b = bodies.at(j, f);
          const glm::vec3 on_a = ClosestOnSegment(0.5f * (b[cb.a] + b[cb.b]), a[ca.a], a[ca.b]);
          const glm::vec3 on_b = ClosestOnSegment(on_a, b[cb.a], b[cb.b]);
          glm::vec2 away(on_a.x - on_b.x, on_a.z - on_b.z);
          if (glm::length(away) < 1e-3f) away = bodies.pelvis(i, f) - bodies.pelvis(j, f);
          if (glm::length(away) < 1e-3f) away = glm::vec2(1.0f, 0.0f);
          away = glm::normalize(away) * (0.5f * (hit.depth + options.margin_m));
          push[i][f] += away;
          push[j][f] -= away;
          any = true;
        }
      }
    }
    if (!any) break;
    // Spread each frame's push over its neighbours (a raised cosine that is 1 at the frame):
    // where pushes overlap, the largest wins, so that a long contact is not pushed twice.
    const int w = static_cast<int>(options.half_window);
    for (uint32_t p = 0; p < players; ++p) {
      std::vector<glm::vec2> d(frames, glm::vec2(0.0f));
      for (uint32_t f = 0; f < frames; ++f) {
        if (push[p][f] == glm::vec2(0.0f)) continue;
        for (int k = -w; k <= w; ++k) {
          const int g = static_cast<int>(f) + k;
          if (g < 0 || g >= static_cast<int>(frames)) continue;
          const float weight = 0.5f * (1.0f + std::cos(3.14159265f * k / (w + 1)));
          const glm::vec2 v = weight * push[p][f];
          if (glm::length(v) > glm::length(d[static_cast<size_t>(g)]))
            d[static_cast<size_t>(g)] = v;
        }
      }
      AddRootDisplacement(skeleton, d, motions[p], reports[p]);
    }
  }
  return deepest;
}

}  // namespace mogra
