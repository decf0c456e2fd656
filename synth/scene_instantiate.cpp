// Instantiating a character's clip sequence Y in the scene (scene.h): its role matched, then
// each clip placed where the previous one ends, turned towards the next path end or the mark
// (orientation warping) and its ground travel scaled to cover the way (stride warping).
#include <algorithm>
#include <cmath>

#include "synth/role_matching.h"
#include "synth/scene.h"
#include "synth/scene_geometry.h"

namespace mogra {

using scene_geometry::Length;

namespace {

// Clips whose root moves less than this are not steered or warped (catch, idle, shots).
constexpr float kMovingClipMetres = 0.2f;

}  // namespace

float StartHeading(const CharacterProblem& p) {
  // A marking defender starts facing its mark (the diagram's default heading), whatever its
  // first path: it defends before it moves.
  if (p.heading_fixed || p.marks != kNoCharacter) return p.start_heading;
  const ActionConstraint* first = nullptr;
  for (const ActionConstraint& k : p.constraints) {
    if (k.kind != ActionConstraint::Kind::kPosition || (k.at_start && k.role_index == 0)) continue;
    if (!first || k.role_index < first->role_index) first = &k;
  }
  if (!first) return p.start_heading;
  const glm::vec2 d = first->point - p.start_position;
  if (Length(d.x, d.y) < 1e-3f) return p.start_heading;
  return std::atan2(d.x, d.y);
}

void SceneEvaluator::Instantiate(Scene& scene, uint32_t c, bool match_role) const {
  Splice(scene, c, match_role);
  for (uint32_t d : dependents_[c]) {
    const CharacterState& s = scene.characters[d];
    // Only a defender already spliced once (InstantiateAll splices marks first).
    if (s.placement.size() == s.clips.size() && s.steer_target.size() == s.clips.size())
      Splice(scene, d, false);
  }
}

void SceneEvaluator::InstantiateAll(Scene& scene, std::span<const uint32_t> skip) const {
  for (uint32_t c : instantiation_order_) {
    if (std::find(skip.begin(), skip.end(), c) == skip.end()) Splice(scene, c, true);
  }
}

bool SceneEvaluator::SteersToMark(uint32_t c, SymbolId terminal) const {
  const uint32_t m = problem_.characters[c].marks;
  return m != kNoCharacter && m != c && steer_to_mark_[terminal];
}

void SceneEvaluator::Splice(Scene& scene, uint32_t c, bool match_role) const {
  CharacterState& s = scene.characters[c];
  const CharacterProblem& p = problem_.characters[c];
  const size_t n = s.clips.size();
  if (match_role) {
    s.can_continue = CanContinue(*parser_, s.actions, grammar_.find_symbol(p.start_symbol));
    s.lcs = MatchRole(s.actions, role_ids_[c], s.role_match, lcs_table_);
    s.leaf_nodes.clear();
    for (uint32_t node = 0; node < s.tree.nodes.size(); ++node) {
      if (s.tree.nodes[node].production < 0) s.leaf_nodes.push_back(node);
    }
    s.matched.assign(n, 0);
    for (int32_t m : s.role_match) {
      if (m >= 0) s.matched[static_cast<size_t>(m)] = 1;
    }
    // The target each action steers towards: the next path end (a positional constraint at
    // the end of a matched action at or after it).
    s.steer_target.assign(n, -1);
    for (size_t k = 0; k < p.constraints.size(); ++k) {
      const ActionConstraint& constraint = p.constraints[k];
      if (constraint.kind != ActionConstraint::Kind::kPosition || constraint.at_start ||
          constraint.role_index >= s.role_match.size() || s.role_match[constraint.role_index] < 0) {
        continue;
      }
      const size_t m = static_cast<size_t>(s.role_match[constraint.role_index]);
      for (size_t a = m + 1; a-- > 0;) {
        if (s.steer_target[a] >= 0 &&
            static_cast<size_t>(
                s.role_match[p.constraints[static_cast<size_t>(s.steer_target[a])].role_index]) <=
                m)
          break;
        if (s.steer_target[a] < 0) s.steer_target[a] = static_cast<int32_t>(k);
      }
    }
  }
  s.placement.resize(n);
  s.start_frame.resize(n);
  MeasureSteerTravel(s);
  glm::vec2 position = p.start_position;
  float heading = StartHeading(p);
  const float max_turn = weights_.steer_degrees * 0.0174532925f;
  const float max_defend_turn = weights_.defend_turn_degrees * 0.0174532925f;
  const float max_warp = weights_.stride_warp;
  const uint32_t mark = p.marks;
  uint32_t frame = 0;
  for (size_t a = 0; a < n; ++a) {
    const uint32_t clip = s.clips[a];
    const uint32_t first = tracks_.offset[clip];
    const uint32_t frames = library_.clips[clip].frames;
    const uint32_t end = first + frames;
    float stride = 1.0f;
    // Steering (orientation warping): turn the clip by at most max_turn so that its own
    // displacement points at the next path end. Stride warping: scale the ground travel of this
    // and the following moving clips alike, by at most max_warp, so that together they cover the
    // straight-line distance left. Clips that barely move (catch, idle) are neither.
    if (a < s.steer_target.size() && s.steer_target[a] >= 0) {
      const glm::vec2 local =
          RotatePlanar(tracks_.position[end] - tracks_.position[first], -tracks_.heading[first]);
      const glm::vec2 to_target =
          p.constraints[static_cast<size_t>(s.steer_target[a])].point - position;
      const float distance = Length(to_target.x, to_target.y);
      if (Length(local.x, local.y) > kMovingClipMetres && distance > 0.1f) {
        if (max_turn > 0.0f) {
          float turn =
              std::atan2(to_target.x, to_target.y) - std::atan2(local.x, local.y) - heading;
          turn = std::remainder(turn, 6.28318531f);
          heading += std::clamp(turn, -max_turn, max_turn);
        }
        if (max_warp > 0.0f && s.steer_travel[a] > 0.0f) {
          stride = std::clamp(distance / s.steer_travel[a], 1.0f - max_warp, 1.0f + max_warp);
        }
      }
    } else if (max_defend_turn > 0.0f && SteersToMark(c, s.actions[a])) {
      // A defender with no path end to reach turns to face its mark at the clip's key frame.
      const uint32_t key = tracks_.key_frame[clip];
      const PlanarTransform g = PlaceClip(tracks_, clip, position, heading, 1.0f);
      const glm::vec2 here = g.Apply(tracks_.position[first + key]);
      const glm::vec2 there = PositionAt(scene.characters[mark], mark, frame + key);
      const glm::vec2 to_mark = there - here;
      if (Length(to_mark.x, to_mark.y) > 0.05f) {
        const float facing = g.ApplyHeading(tracks_.heading[first + key]);
        const float turn = std::remainder(std::atan2(to_mark.x, to_mark.y) - facing, 6.28318531f);
        heading += std::clamp(turn, -max_defend_turn, max_defend_turn);
      }
    }
    s.placement[a] = PlaceClip(tracks_, clip, position, heading, stride);
    s.start_frame[a] = frame;
    position = s.placement[a].Apply(tracks_.position[end]);
    heading = s.placement[a].ApplyHeading(tracks_.heading[end]);
    frame += frames;
  }
  s.total_frames = frame;
}

// steer_travel[a]: the ground travel (straight, unwarped) of the moving clips from action a to
// the last action that steers towards the same path end.
void SceneEvaluator::MeasureSteerTravel(CharacterState& s) const {
  const size_t n = s.clips.size();
  s.steer_travel.resize(n);
  float rest = 0.0f;
  int32_t target = -1;
  for (size_t a = n; a-- > 0;) {
    const int32_t own = a < s.steer_target.size() ? s.steer_target[a] : -1;
    if (own != target) {
      rest = 0.0f;
      target = own;
    }
    const uint32_t first = tracks_.offset[s.clips[a]];
    const glm::vec2 d =
        tracks_.position[first + library_.clips[s.clips[a]].frames] - tracks_.position[first];
    const float travel = Length(d.x, d.y);
    if (travel > kMovingClipMetres) rest += travel;
    s.steer_travel[a] = rest;
  }
}

}  // namespace mogra
