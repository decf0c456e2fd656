// The constraints of a scene (scene.h): each diagram constraint's error (f_pos, f_dir, f_dist,
// f_line) and the grammar's rules at each action's key frame (their opponent and receiver), a
// synch's frames off (f_synch), a marking defender's error (g_defend); and Errors, the same in
// their own units (metres, frames, colliding frames) for reports and the plausibility
// thresholds, apart from the weighted energy.
#include <algorithm>
#include <cmath>

#include "synth/scene.h"
#include "synth/scene_geometry.h"
#include "synth/scene_motion.h"

namespace mogra {

using scene_geometry::AngleBetween;
using scene_geometry::DistanceToSegment;
using scene_geometry::kPi;
using scene_geometry::Length;
using scene_geometry::OutsideBand;

double SceneEvaluator::ConstraintError(const Scene& scene, uint32_t c,
                                       const ActionConstraint& k) const {
  const CharacterState& s = scene.characters[c];
  if (k.role_index >= s.role_match.size() || s.role_match[k.role_index] < 0)
    return 0.0;  // g_user counts it
  const uint32_t a = static_cast<uint32_t>(s.role_match[k.role_index]);
  const uint32_t clip = s.clips[a];
  if (k.kind == ActionConstraint::Kind::kPosition && k.at_start && k.role_index == 0) {
    // The start circle: every character starts its first clip there (Instantiate), which is
    // where the diagram places it; actions before the first role action are the way it moves.
    const glm::vec2 start = problem_.characters[c].start_position;
    return weights_.position * Length(start.x - k.point.x, start.y - k.point.y);
  }
  const uint32_t local = k.kind == ActionConstraint::Kind::kPosition
                             ? (k.at_start ? 0 : library_.clips[clip].frames)
                             : tracks_.key_frame[clip];
  const uint32_t frame = s.start_frame[a] + local;
  const glm::vec2 p = s.placement[a].Apply(tracks_.position[tracks_.offset[clip] + local]);
  const glm::vec2 target =
      k.target != kNoCharacter ? PositionAt(scene.characters[k.target], k.target, frame) : k.point;
  switch (k.kind) {
    case ActionConstraint::Kind::kPosition:
      return weights_.position * Length(p.x - k.point.x, p.y - k.point.y);
    case ActionConstraint::Kind::kDirection: {
      const float heading =
          s.placement[a].ApplyHeading(tracks_.heading[tracks_.offset[clip] + local]);
      return weights_.direction * AngleBetween(heading, target - p);
    }
    case ActionConstraint::Kind::kDistance:
      return weights_.distance *
             OutsideBand(Length(p.x - target.x, p.y - target.y), k.near_m, k.far_m);
    case ActionConstraint::Kind::kLine: {
      const glm::vec2 b = k.target != kNoCharacter ? target : k.line_b;
      return weights_.line * DistanceToSegment(p, k.line_a, b);
    }
  }
  return 0.0;
}

uint32_t SceneEvaluator::OpponentOf(const Scene& scene, uint32_t c, uint32_t frame) const {
  const CharacterProblem& p = problem_.characters[c];
  if (p.marks != kNoCharacter) return p.marks;
  // Otherwise the nearest player of the other team at that frame.
  const glm::vec2 here = PositionAt(scene.characters[c], c, frame);
  uint32_t best = kNoCharacter;
  double best_d = 1e30;
  for (uint32_t o = 0; o < problem_.characters.size(); ++o) {
    if (problem_.characters[o].team == p.team) continue;
    const glm::vec2 there = PositionAt(scene.characters[o], o, frame);
    const double d = Length(here.x - there.x, here.y - there.y);
    if (d < best_d) best_d = d, best = o;
  }
  return best;
}

uint32_t SceneEvaluator::ReceiverOf(uint32_t c, uint32_t action, const Scene& scene) const {
  for (const SynchConstraint& sy : problem_.synchs) {
    if (sy.character_a != c) continue;
    const CharacterState& s = scene.characters[c];
    if (sy.role_index_a < s.role_match.size() &&
        s.role_match[sy.role_index_a] == static_cast<int32_t>(action)) {
      return sy.character_b;
    }
  }
  return kNoCharacter;
}

double SceneEvaluator::RuleErrors(const Scene& scene, uint32_t c, uint32_t a) const {
  const CharacterState& s = scene.characters[c];
  const TerminalInfo& info = grammar_.terminal_info(s.actions[a]);
  if (info.rules.empty()) return 0.0;
  const uint32_t clip = s.clips[a];
  const uint32_t local = tracks_.key_frame[clip];
  const uint32_t frame = s.start_frame[a] + local;
  const glm::vec2 p = s.placement[a].Apply(tracks_.position[tracks_.offset[clip] + local]);
  const float heading = s.placement[a].ApplyHeading(tracks_.heading[tracks_.offset[clip] + local]);
  // The leaf of this action, for marked-occurrence rules.
  static const std::string kNoMark;
  const std::string& mark =
      a < s.leaf_nodes.size() ? s.tree.LeafMark(grammar_, s.leaf_nodes[a]) : kNoMark;
  double error = 0.0;
  for (size_t r = 0; r < info.rules.size(); ++r) {
    if (!info.rule_marks[r].empty() && info.rule_marks[r] != mark) continue;
    const SemanticRule& rule = info.rules[r];
    auto resolve = [&](const std::string& name, glm::vec2& out) {
      if (name == "rim") return out = problem_.rim, true;
      uint32_t other = kNoCharacter;
      if (name == "opponent") other = OpponentOf(scene, c, frame);
      if (name == "receiver") other = ReceiverOf(c, a, scene);
      if (other == kNoCharacter) return false;
      out = PositionAt(scene.characters[other], other, frame);
      return true;
    };
    glm::vec2 target, second;
    switch (rule.function) {
      case RuleFunction::kDir:
        if (resolve(rule.target, target))
          error += weights_.direction * AngleBetween(heading, target - p);
        break;
      case RuleFunction::kDist:
        if (resolve(rule.target, target)) {
          error += weights_.distance * OutsideBand(Length(p.x - target.x, p.y - target.y),
                                                   rule.band.near_m.value_or(0.0),
                                                   rule.band.far_m.value_or(1e9));
        }
        break;
      case RuleFunction::kLine:
        if (resolve(rule.target, target) && resolve(rule.second_target, second)) {
          error += weights_.line * DistanceToSegment(p, target, second);
        }
        break;
      case RuleFunction::kPos:    // diagram points come as ActionConstraints
      case RuleFunction::kSynch:  // diagram synchs name the partner action precisely
        break;
    }
  }
  return error;
}

// |(t_b − t_a) − Δt| in frames for synch k, and the matched actions (a = -1: a role action of
// either side is unmatched, and the synch cannot be measured).
double SceneEvaluator::SynchFrames(const Scene& scene, size_t k, int32_t& a, int32_t& b) const {
  const SynchConstraint& sy = problem_.synchs[k];
  const CharacterState& sa = scene.characters[sy.character_a];
  const CharacterState& sb = scene.characters[sy.character_b];
  a = sy.role_index_a < sa.role_match.size() ? sa.role_match[sy.role_index_a] : -1;
  b = sy.role_index_b < sb.role_match.size() ? sb.role_match[sy.role_index_b] : -1;
  if (a < 0 || b < 0) {
    a = b = -1;
    return 0.0;
  }
  const uint32_t ta = EventFrame(sa, static_cast<uint32_t>(a), sy.event_a, true);
  const uint32_t tb = EventFrame(sb, static_cast<uint32_t>(b), sy.event_b, false);
  double offset = sy.offset_s;
  if (sy.flight_time) {
    const glm::vec2 pa = PositionAt(sa, sy.character_a, ta),
                    pb = PositionAt(sb, sy.character_b, tb);
    offset = Length(pa.x - pb.x, pa.y - pb.y) / weights_.ball_speed;
  }
  return std::abs((static_cast<double>(tb) - ta) * library_.frame_time - offset) /
         library_.frame_time;
}

// Metres of the defender outside its place (off the segment from the mark to the rim, plus
// outside 0.6-1.8 m of the mark) and radians of facing beyond 25° from the mark.
std::pair<double, double> SceneEvaluator::DefendError(const TrackSample& d,
                                                      const TrackSample& m) const {
  constexpr double kNear = 0.6, kFar = 1.8, kFacingTolerance = 25.0 * kPi / 180.0;
  const glm::vec2 to_mark = m.pelvis - d.pelvis;
  const double off = DistanceToSegment(d.pelvis, m.pelvis, problem_.rim) +
                     OutsideBand(Length(to_mark.x, to_mark.y), kNear, kFar);
  const double facing = std::max(0.0, AngleBetween(d.heading, to_mark) - kFacingTolerance);
  return {off, facing};
}

uint32_t SceneEvaluator::DefendUntil(const CharacterState& s, uint32_t c) const {
  (void)c;
  if (s.role_match.size() < 2 || s.role_match[1] < 0) return UINT32_MAX;
  return s.start_frame[static_cast<size_t>(s.role_match[1])];
}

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
