// SceneEvaluator::Errors: the constraint errors in their own units (metres, frames, colliding
// frames), for reports and for the plausibility thresholds, apart from the weighted energy.
#include <algorithm>
#include <cmath>

#include "synth/scene.h"
#include "synth/scene_motion.h"

namespace mogra {

ConstraintErrors SceneEvaluator::Errors(const Scene& scene) {
  ConstraintErrors out;
  Errors(scene, out);
  return out;
}

void SceneEvaluator::Errors(const Scene& scene, ConstraintErrors& out, bool collisions) {
  out.position_m.clear();
  out.synch_frames.clear();
  out.max_penetration_m = 0;
  out.collision_frames = 0;
  out.missing_role_symbols = 0;
  out.scene_frames = SceneEnd(scene);
  out.tail_frames.clear();
  out.can_continue.clear();
  for (uint32_t c = 0; c < scene.characters.size(); ++c) {
    const CharacterState& s = scene.characters[c];
    out.tail_frames.push_back(out.scene_frames - std::min(out.scene_frames, s.total_frames));
    out.can_continue.push_back(s.can_continue);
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
  if (collisions) {
    AddCorrectionSpeed(scene, out);
    AddCollisions(scene, out);
  }
}

// The spline of each player's position residuals (what CorrectRootPath will add), its largest
// frame-to-frame speed.
void SceneEvaluator::AddCorrectionSpeed(const Scene& scene, ConstraintErrors& out) const {
  out.max_correction_speed_mps = 0;
  for (uint32_t c = 0; c < scene.characters.size(); ++c) {
    const CharacterState& s = scene.characters[c];
    if (s.total_frames < 2) continue;
    std::vector<std::pair<uint32_t, glm::vec2>> residuals;
    for (const RootTarget& t : RootTargets(problem_, *this, library_, scene, c))
      residuals.emplace_back(t.frame, t.position - PositionAt(s, c, t.frame));
    const std::vector<glm::vec2> d = SplineDisplacement(s.total_frames, residuals);
    for (size_t f = 1; f < d.size(); ++f) {
      out.max_correction_speed_mps = std::max<double>(
          out.max_correction_speed_mps, glm::length(d[f] - d[f - 1]) / library_.frame_time);
    }
  }
}

// Every frame up to the scene's end, every pair: the bodies of the clips' own frames, placed.
void SceneEvaluator::AddCollisions(const Scene& scene, ConstraintErrors& out) const {
  out.max_penetration_m = 0;
  out.collision_frames = 0;
  uint32_t longest = 0;
  for (const CharacterState& s : scene.characters) longest = std::max(longest, s.total_frames);
  const size_t n = scene.characters.size();
  std::vector<TrackSample>& samples = frame_samples_;
  samples.resize(n);
  for (uint32_t f = 0; f <= longest; ++f) {
    for (uint32_t c = 0; c < n; ++c) samples[c] = SampleAt(scene.characters[c], c, f);
    bool colliding = false;
    for (uint32_t i = 0; i < n; ++i) {
      for (uint32_t j = i + 1; j < n; ++j) {
        const double depth = SamplePenetration(samples[i], samples[j]);
        if (depth <= 0.0) continue;
        colliding = true;
        out.max_penetration_m = std::max(out.max_penetration_m, depth);
      }
    }
    out.collision_frames += colliding;
  }
}

}  // namespace mogra
