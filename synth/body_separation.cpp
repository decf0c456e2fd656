#include "synth/body_separation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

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

// Buffers reused across players and passes.
struct SpreadScratch {
  std::vector<float> window;
  std::vector<glm::vec2> dilated, out;
};

// The displacement of one player: `push` spread as the header says (a view of scratch.out).
std::span<const glm::vec2> SpreadPush(std::span<const glm::vec2> push, double frame_time,
                                      const SeparationOptions& options, SpreadScratch& scratch) {
  const int frames = static_cast<int>(push.size());
  std::vector<glm::vec2>& out = scratch.out;
  std::vector<glm::vec2>& dilated = scratch.dilated;
  std::vector<float>& window = scratch.window;
  out.assign(push.size(), glm::vec2(0.0f));
  float largest = 0.0f;
  for (const glm::vec2& v : push) largest = std::max(largest, glm::length(v));
  if (largest == 0.0f) return out;
  const double step = options.max_added_speed_mps * frame_time;  // metres per frame
  const double needed = step > 0.0 ? std::ceil(2.0 * largest / step) - 1.0 : 1e9;
  const int w = static_cast<int>(std::clamp<double>(
      needed, options.min_half_window, std::max(options.min_half_window, options.max_half_window)));
  // Dilation: each frame takes the largest push within ±w.
  dilated.assign(push.size(), glm::vec2(0.0f));
  for (int f = 0; f < frames; ++f) {
    const glm::vec2& v = push[static_cast<size_t>(f)];
    const float length = glm::length(v);
    if (length == 0.0f) continue;
    for (int g = std::max(0, f - w); g <= std::min(frames - 1, f + w); ++g) {
      if (length > glm::length(dilated[static_cast<size_t>(g)]))
        dilated[static_cast<size_t>(g)] = v;
    }
  }
  // Smoothing by a raised cosine of half width w, normalised over the frames that exist.
  // window[w + k] is the weight of the frame k away, k in [-w, w].
  const size_t width = 2 * static_cast<size_t>(w) + 1;
  window.resize(width);
  for (size_t i = 0; i < width; ++i) {
    const float k = static_cast<float>(i) - static_cast<float>(w);
    window[i] = 0.5f * (1.0f + std::cos(std::numbers::pi_v<float> * k / static_cast<float>(w + 1)));
  }
  for (int g = 0; g < frames; ++g) {
    glm::vec2 sum(0.0f);
    float weight = 0.0f;
    for (int k = std::max(-w, -g); k <= std::min(w, frames - 1 - g); ++k) {
      const int at = g + k, tap = k + w;
      const float c = window[static_cast<size_t>(tap)];
      sum += c * dilated[static_cast<size_t>(at)];
      weight += c;
    }
    out[static_cast<size_t>(g)] = sum / weight;
  }
  return out;
}

}  // namespace

double SeparateBodies(const BodyModel& model, const Skeleton& skeleton,
                      std::vector<Motion>& motions, std::vector<PostProcessReport>& reports,
                      const SeparationOptions& options) {
  const uint32_t players = static_cast<uint32_t>(motions.size());
  double deepest = 0.0;
  SpreadScratch scratch;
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
    const double frame_time = motions.front().frame_time();
    for (uint32_t p = 0; p < players; ++p) {
      AddRootDisplacement(skeleton, SpreadPush(push[p], frame_time, options, scratch), motions[p],
                          reports[p]);
    }
  }
  return deepest;
}

}  // namespace mogra
