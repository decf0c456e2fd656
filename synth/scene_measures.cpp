// What a viewer would check in a synthesised scene (scene_measures.h): frozen frames, a
// defender's coverage of its mark, body and ball penetration, hand to ball, foot contacts.
#include "synth/scene_measures.h"

#include <algorithm>
#include <cmath>

#include "synth/scene_geometry.h"

namespace mogra {

double FrozenFraction(const SceneBodies& bodies, uint32_t player) {
  if (bodies.frames < 2) return 0.0;
  uint32_t frozen = 0;
  for (uint32_t f = 1; f < bodies.frames; ++f) {
    const std::span<const glm::vec3> a = bodies.at(player, f - 1), b = bodies.at(player, f);
    float moved = 0.0f;
    for (uint32_t i = 0; i < bodies.points; ++i) moved = std::max(moved, glm::length(b[i] - a[i]));
    frozen += moved < kFrozenMetres;
  }
  return static_cast<double>(frozen) / (bodies.frames - 1);
}

double SourceFootContactSpeed(const ClipLibrary& library) {
  double cm = 0.0;
  uint32_t frames = 0;
  for (const LibraryClip& clip : library.clips) {
    if (clip.trimmed_from >= 0) continue;
    const size_t n = library.character.channel_count();
    std::vector<float> values(
        library.channels.begin() + static_cast<std::ptrdiff_t>(clip.pose_offset),
        library.channels.begin() + static_cast<std::ptrdiff_t>(clip.pose_offset + clip.frames * n));
    const Motion motion(clip.frames, static_cast<uint32_t>(n), library.frame_time,
                        std::move(values));
    uint32_t counted = 0;
    auto sliding = FootSliding(library.character, motion, &counted);
    if (!sliding.ok()) continue;
    cm += sliding.value() * counted;
    frames += counted;
  }
  return frames ? cm / frames / 100.0 / library.frame_time : 0.0;
}

SceneMeasures MeasureScene(const SynthesisProblem& problem, const SceneBodies& bodies,
                           std::span<const Motion> motions, std::span<const PostProcessReport> post,
                           const BallTrack& ball, const Skeleton& skeleton,
                           std::span<const uint32_t> defend_until) {
  SceneMeasures out;
  const uint32_t n = bodies.players;
  out.players.resize(n);
  double contact_cm = 0.0;
  uint32_t contact_frames = 0;
  for (uint32_t p = 0; p < n; ++p) {
    PlayerMeasures& m = out.players[p];
    m.frozen_fraction = FrozenFraction(bodies, p);
    out.max_frozen_fraction = std::max(out.max_frozen_fraction, m.frozen_fraction);
    if (p < post.size()) m.added_root_speed_mps = post[p].max_added_speed_mps;
    out.max_added_root_speed_mps = std::max(out.max_added_root_speed_mps, m.added_root_speed_mps);
    if (p < motions.size() && motions[p].frame_count() > 1) {
      uint32_t counted = 0;
      auto sliding = FootSliding(skeleton, motions[p], &counted);
      if (sliding.ok()) {
        m.foot_contact_speed_mps = sliding.value() / 100.0 / motions[p].frame_time();
        contact_cm += sliding.value() * counted;
        contact_frames += counted;
      }
    }
    const uint32_t mark = problem.characters[p].marks;
    if (mark == kNoCharacter || mark >= n || bodies.frames == 0) continue;
    const uint32_t until =
        p < defend_until.size() ? std::min(defend_until[p], bodies.frames) : bodies.frames;
    uint32_t covered = 0, covered_free = 0;
    for (uint32_t f = 0; f < bodies.frames; ++f) {
      const glm::vec2 here = bodies.pelvis(p, f), there = bodies.pelvis(mark, f);
      const glm::vec2 d = there - here;
      const double angle = scene_geometry::AngleBetween(bodies.heading(p, f), d);
      const bool covers = glm::length(d) <= kCoverageMetres &&
                          angle <= kCoverageDegrees * scene_geometry::kPi / 180.0;
      covered += covers;
      covered_free += covers && f < until;
    }
    m.coverage_all = static_cast<double>(covered) / bodies.frames;
    out.min_coverage_all =
        out.min_coverage_all < 0 ? m.coverage_all : std::min(out.min_coverage_all, m.coverage_all);
    if (until == 0) continue;
    m.coverage = static_cast<double>(covered_free) / until;
    out.min_coverage = out.min_coverage < 0 ? m.coverage : std::min(out.min_coverage, m.coverage);
  }
  if (contact_frames > 0 && !motions.empty())
    out.foot_contact_speed_mps = contact_cm / contact_frames / 100.0 / motions[0].frame_time();
  for (uint32_t f = 0; f < bodies.frames; ++f) {
    for (uint32_t i = 0; i < n; ++i) {
      for (uint32_t j = i + 1; j < n; ++j) {
        const Penetration hit = BodyPenetration(bodies.model, bodies.at(i, f), bodies.at(j, f));
        if (hit.depth <= out.max_penetration_m) continue;
        out.max_penetration_m = hit.depth;
        out.penetration_where =
            problem.characters[i].id + " " + bodies.model.CapsuleName(hit.capsule_a) + " / " +
            problem.characters[j].id + " " + bodies.model.CapsuleName(hit.capsule_b) +
            " at frame " + std::to_string(f);
      }
    }
  }
  out.max_hand_ball_m = ball.max_hand_distance_m;
  out.max_ball_penetration_m = ball.max_body_penetration_m;
  return out;
}

}  // namespace mogra
