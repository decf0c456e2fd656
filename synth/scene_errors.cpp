// SceneEvaluator::Errors: the constraint errors in their own units (metres, frames, colliding
// frames), for reports and for the plausibility thresholds, apart from the weighted energy.
#include <algorithm>
#include <cmath>

#include "synth/scene.h"

namespace mogra {

ConstraintErrors SceneEvaluator::Errors(const Scene& scene) {
  ConstraintErrors out;
  Errors(scene, out);
  return out;
}

void SceneEvaluator::Errors(const Scene& scene, ConstraintErrors& out, bool collisions) {
  out.position_m.clear();
  out.synch_frames.clear();
  out.collision_overlap = 0;
  out.collision_frames = 0;
  out.missing_role_symbols = 0;
  for (uint32_t c = 0; c < scene.characters.size(); ++c) {
    const CharacterState& s = scene.characters[c];
    out.missing_role_symbols += static_cast<uint32_t>(problem_.characters[c].role.size() - s.lcs);
    for (const ActionConstraint& k : problem_.characters[c].constraints) {
      if (k.kind != ActionConstraint::Kind::kPosition) continue;
      out.position_m.push_back(
          weights_.position > 0 ? ConstraintError(scene, c, k) / weights_.position : 0.0);
    }
  }
  for (size_t k = 0; k < problem_.synchs.size(); ++k) {
    int32_t a = -1, b = -1;
    const double frames = SynchFrames(scene, k, a, b);
    out.synch_frames.push_back(a < 0 ? 1e9 : frames);
  }
  if (collisions) AddCollisions(scene, out);
}

void SceneEvaluator::AddCollisions(const Scene& scene, ConstraintErrors& out) const {
  out.collision_overlap = 0;
  out.collision_frames = 0;
  uint32_t longest = 0;
  for (const CharacterState& s : scene.characters) longest = std::max(longest, s.total_frames);
  const float reach = 2.0f * weights_.collision_radius;
  for (uint32_t f = 0; f <= longest; ++f) {
    bool colliding = false;
    for (uint32_t i = 0; i < scene.characters.size(); ++i) {
      for (uint32_t j = i + 1; j < scene.characters.size(); ++j) {
        const glm::vec2 pi = PositionAt(scene.characters[i], i, f),
                        pj = PositionAt(scene.characters[j], j, f);
        const double d = std::sqrt((pi.x - pj.x) * (pi.x - pj.x) + (pi.y - pj.y) * (pi.y - pj.y));
        if (d < reach) out.collision_overlap += reach - d, colliding = true;
      }
    }
    out.collision_frames += colliding;
  }
}

}  // namespace mogra
