#include "synth/scene.h"

#include <algorithm>
#include <cmath>

#include "synth/ball_track.h"
#include "synth/scene_geometry.h"

namespace mogra {

using scene_geometry::AngleBetween;
using scene_geometry::DistanceToSegment;
using scene_geometry::kPi;
using scene_geometry::Length;
using scene_geometry::OutsideBand;

namespace {

// Clips whose root moves less than this are not steered or warped (catch, idle, shots).
constexpr float kMovingClipMetres = 0.2f;

}  // namespace

std::vector<SymbolId> RoleIds(const Grammar& grammar, std::span<const std::string> role) {
  std::vector<SymbolId> ids;
  for (const std::string& name : role) ids.push_back(grammar.find_symbol(name));
  return ids;
}

bool IsShotSymbol(const std::string& name) {
  return name == "shoot" || name == "layup";
}

bool CanContinue(EarleyParser& parser, std::span<const SymbolId> actions, SymbolId start) {
  const uint32_t consumed = parser.BuildChart(actions, start, true);
  if (consumed != actions.size()) return false;
  const Grammar& grammar = parser.grammar();
  for (const EarleyParser::Item& item : parser.set(consumed)) {
    const SymbolId next = parser.dotted_next(item.dotted);
    if (next != kNoSymbol && grammar.is_terminal(next)) return true;
  }
  return false;
}

void SceneEvaluator::MarkExtraActions(uint32_t c, std::span<const SymbolId> actions,
                                      std::span<const uint8_t> matched,
                                      std::vector<uint8_t>& extra) const {
  // Right to left: an unmatched action that repeats the matched action after it ("dribble
  // dribble dribble" for the role's dribble: the star the role string drops) is not extra.
  extra.assign(actions.size(), 0);
  SymbolId repeating = kNoSymbol;
  for (size_t a = actions.size(); a-- > 0;) {
    if (a < matched.size() && matched[a]) {
      repeating = actions[a];
      continue;
    }
    if (actions[a] == repeating || free_symbol_[actions[a]]) continue;
    repeating = kNoSymbol;
    extra[a] = ball_symbol_[actions[a]] ? 2 : 1;
  }
  // The player who starts with the ball holds it until its first role action (hold): moving
  // before it would carry the ball (travelling); only standing (a free move that stays put,
  // idle) is free there.
  if (c < problem_.characters.size() && problem_.characters[c].has_ball) {
    for (size_t a = 0; a < actions.size() && !(a < matched.size() && matched[a]); ++a) {
      if (!standing_symbol_[actions[a]]) extra[a] = std::max<uint8_t>(extra[a], 1);
    }
  }
}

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

uint32_t MatchRole(const Grammar& grammar, std::span<const SymbolId> actions,
                   std::span<const std::string> role, std::vector<int32_t>& match) {
  std::vector<uint16_t> table;
  return MatchRole(actions, RoleIds(grammar, role), match, table);
}

// LCS with the rightmost alignment: each role element is matched to the latest action that
// still lets the elements before it match. A diagram's path end then lands on the last move
// before the next role action ("run run run catch": the third run ends at the path's end), so
// that adding moves lets a player cover a long path.
uint32_t MatchRole(std::span<const SymbolId> actions, std::span<const SymbolId> role,
                   std::vector<int32_t>& match, std::vector<uint16_t>& table) {
  const size_t n = actions.size(), m = role.size();
  table.assign((n + 1) * (m + 1), 0);
  auto at = [&](size_t i, size_t j) -> uint16_t& { return table[i * (m + 1) + j]; };
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      at(i, j) = actions[i - 1] == role[j - 1] ? at(i - 1, j - 1) + 1
                                               : std::max(at(i - 1, j), at(i, j - 1));
    }
  }
  match.assign(m, -1);
  for (size_t i = n, j = m; i > 0 && j > 0;) {
    if (actions[i - 1] == role[j - 1]) {
      match[--j] = static_cast<int32_t>(--i);
    } else if (at(i - 1, j) >= at(i, j - 1)) {
      --i;
    } else {
      --j;
    }
  }
  return at(n, m);
}

SceneEvaluator::SceneEvaluator(const SynthesisProblem& problem, const Grammar& grammar,
                               const ClipLibrary& library, const ClipTracks& tracks,
                               const TransitionIndex* index, const SynthesisWeights& weights)
    : problem_(problem),
      grammar_(grammar),
      library_(library),
      tracks_(tracks),
      index_(index),
      weights_(weights) {
  free_symbol_.assign(grammar.terminal_count(), 0);
  for (const std::string& name : weights.free_symbols) {
    const SymbolId t = grammar.find_symbol(name);
    if (t != kNoSymbol && grammar.is_terminal(t)) free_symbol_[t] = 1;
  }
  for (const CharacterProblem& character : problem.characters)
    role_ids_.push_back(RoleIds(grammar, character.role));
  // readers_[c]: the characters whose own terms read c's position (their rules' targets).
  const size_t n = problem.characters.size();
  readers_.assign(n, {});
  for (uint32_t k = 0; k < n; ++k) {
    const CharacterProblem& pk = problem.characters[k];
    for (uint32_t c = 0; c < n; ++c) {
      if (c == k) continue;
      bool reads =
          pk.marks == c || (pk.marks == kNoCharacter && pk.team != problem.characters[c].team);
      for (const ActionConstraint& constraint : pk.constraints) reads |= constraint.target == c;
      for (const SynchConstraint& sy : problem.synchs)
        reads |= sy.character_a == k && sy.character_b == c;
      if (reads) readers_[c].push_back(k);
    }
  }
  // dependents_[m]: the marking defenders, whose splicing turns them towards m. Marks are
  // spliced first.
  dependents_.assign(n, {});
  for (uint32_t c = 0; c < n; ++c) {
    const uint32_t m = problem.characters[c].marks;
    if (m != kNoCharacter && m < n && m != c) dependents_[m].push_back(c);
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (uint32_t c = 0; c < n; ++c) {
      const bool marks = problem.characters[c].marks != kNoCharacter;
      if (marks == (pass == 1)) instantiation_order_.push_back(c);
    }
  }
  shot_symbol_.assign(grammar.terminal_count(), 0);
  steer_to_mark_.assign(grammar.terminal_count(), 0);
  for (SymbolId t = 0; t < grammar.terminal_count(); ++t) {
    shot_symbol_[t] = IsShotSymbol(grammar.symbol_name(t));
    // Clips that turn to face the mark: waiting and moving about (the free symbols) and those
    // with a dir(opponent) rule (run†, walk†, block); a push faces the screener instead.
    bool faces = free_symbol_[t] != 0;
    for (const SemanticRule& rule : grammar.terminal_info(t).rules)
      faces |= rule.function == RuleFunction::kDir && rule.target == "opponent";
    steer_to_mark_[t] = faces;
  }
  ball_symbol_.assign(grammar.terminal_count(), 0);
  for (const std::string& name : weights.ball_symbols) {
    const SymbolId t = grammar.find_symbol(name);
    if (t != kNoSymbol && grammar.is_terminal(t)) ball_symbol_[t] = 1;
  }
  standing_symbol_.assign(grammar.terminal_count(), 0);
  if (const SymbolId idle = grammar.find_symbol("idle"); idle != kNoSymbol && grammar.is_terminal(idle))
    standing_symbol_[idle] = 1;
  changed_.assign(n, 0);
  body_a_.resize(tracks.body_points);
  body_b_.resize(tracks.body_points);
  parser_ = std::make_unique<EarleyParser>(grammar);
  rows_.assign(library.clips.size(), -1);
  for (size_t i = 0; i < library.clips.size(); ++i) {
    if (library.clips[i].index_row >= 0) {
      rows_[i] = library.clips[i].index_row;
    } else if (index) {
      if (auto row = index->RowOf(library.clips[i].clip_id)) rows_[i] = static_cast<int32_t>(*row);
    }
  }
}

double SceneEvaluator::SeamCost(uint32_t clip_a, uint32_t clip_b) const {
  if (!index_ || rows_[clip_a] < 0 || rows_[clip_b] < 0) return 0.0;
  return index_->Cost(static_cast<uint32_t>(rows_[clip_a]), static_cast<uint32_t>(rows_[clip_b]));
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
        const float turn =
            std::remainder(std::atan2(to_mark.x, to_mark.y) - facing, 6.28318531f);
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

// The action playing at scene frame `frame` and the frame inside its clip (clamped to the
// clip's extrapolated end after the last action).
std::pair<size_t, uint32_t> SceneEvaluator::Locate(const CharacterState& s, uint32_t frame) const {
  auto it = std::upper_bound(s.start_frame.begin(), s.start_frame.end(), frame);
  const size_t a =
      it == s.start_frame.begin() ? 0 : static_cast<size_t>(it - s.start_frame.begin()) - 1;
  return {a, std::min(frame - s.start_frame[a], library_.clips[s.clips[a]].frames)};
}

glm::vec2 SceneEvaluator::PositionAt(const CharacterState& s, uint32_t c, uint32_t frame) const {
  if (s.clips.empty()) return problem_.characters[c].start_position;
  const auto [a, f] = Locate(s, frame);
  return s.placement[a].Apply(tracks_.position[tracks_.offset[s.clips[a]] + f]);
}

namespace {

SceneEvaluator::TrackSample MakeSample(const ClipTracks& tracks, const PlanarTransform& g,
                                       uint32_t entry, uint32_t action) {
  SceneEvaluator::TrackSample out;
  out.pelvis = g.Apply(tracks.position[entry]);
  out.heading = g.ApplyHeading(tracks.heading[entry]);
  out.cos_yaw = g.cos_yaw;
  out.sin_yaw = g.sin_yaw;
  out.reach = tracks.reach[entry];
  out.body = entry * tracks.body_points;
  out.action = action;
  return out;
}

}  // namespace

SceneEvaluator::TrackSample SceneEvaluator::SampleAt(const CharacterState& s, uint32_t c,
                                                     uint32_t frame) const {
  if (s.clips.empty()) {
    TrackSample out;
    out.pelvis = problem_.characters[c].start_position;
    out.heading = problem_.characters[c].start_heading;
    out.reach = -1.0f;  // no body
    return out;
  }
  const auto [a, f] = Locate(s, frame);
  return MakeSample(tracks_, s.placement[a], tracks_.offset[s.clips[a]] + f,
                    static_cast<uint32_t>(a));
}

void SceneEvaluator::SampleTrack(const CharacterState& s, uint32_t c, uint32_t step, uint32_t count,
                                 TrackSample* out) const {
  if (s.clips.empty()) {
    std::fill(out, out + count, SampleAt(s, c, 0));
    return;
  }
  size_t a = 0;
  for (uint32_t k = 0; k < count; ++k) {
    const uint32_t frame = k * step;
    while (a + 1 < s.clips.size() && s.start_frame[a + 1] <= frame) ++a;
    const uint32_t clip = s.clips[a];
    const uint32_t f = std::min(frame - s.start_frame[a], library_.clips[clip].frames);
    out[k] = MakeSample(tracks_, s.placement[a], tracks_.offset[clip] + f, static_cast<uint32_t>(a));
  }
}

void SceneEvaluator::PlaceBody(const TrackSample& sample, std::span<glm::vec3> out) const {
  const glm::vec3* relative = tracks_.body_relative.data() + sample.body;
  for (uint32_t i = 0; i < tracks_.body_points; ++i) {
    const glm::vec3& r = relative[i];
    out[i] = {sample.pelvis.x + r.x * sample.cos_yaw + r.z * sample.sin_yaw, r.y,
              sample.pelvis.y - r.x * sample.sin_yaw + r.z * sample.cos_yaw};
  }
}

// Three tests, each exact: the bodies' reach around their pelvises, then the bounds of their
// capsule groups, then the capsules of the groups that meet.
float SceneEvaluator::SamplePenetration(const TrackSample& a, const TrackSample& b) const {
  if (a.reach < 0.0f || b.reach < 0.0f) return 0.0f;
  const float dx = a.pelvis.x - b.pelvis.x, dy = a.pelvis.y - b.pelvis.y;
  const float reach = a.reach + b.reach;
  if (dx * dx + dy * dy >= reach * reach) return 0.0f;
  GroupBound bounds_a[kBodyGroups], bounds_b[kBodyGroups];
  auto place = [&](const TrackSample& s, GroupBound* out) {
    const GroupBound* relative =
        tracks_.group_bounds.data() + (s.body / tracks_.body_points) * kBodyGroups;
    auto at = [&](const glm::vec3& r) {
      return glm::vec3(s.pelvis.x + r.x * s.cos_yaw + r.z * s.sin_yaw, r.y,
                       s.pelvis.y - r.x * s.sin_yaw + r.z * s.cos_yaw);
    };
    for (int g = 0; g < kBodyGroups; ++g)
      out[g] = {at(relative[g].a), at(relative[g].b), relative[g].radius};
  };
  place(a, bounds_a);
  place(b, bounds_b);
  uint8_t meets[kBodyGroups];
  MeetingGroups(bounds_a, bounds_b, meets);
  bool any = false;
  for (uint8_t m : meets) any |= m != 0;
  if (!any) return 0.0f;
  PlaceBody(a, body_a_);
  PlaceBody(b, body_b_);
  return GroupedPenetration(tracks_.collision_body, body_a_, body_b_, meets).depth;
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

float SceneEvaluator::HeadingAt(const CharacterState& s, uint32_t c, uint32_t frame) const {
  if (s.clips.empty()) return problem_.characters[c].start_heading;
  const auto [a, f] = Locate(s, frame);
  return s.placement[a].ApplyHeading(tracks_.heading[tracks_.offset[s.clips[a]] + f]);
}

uint32_t SceneEvaluator::EventFrame(const CharacterState& s, uint32_t a, const std::string& event,
                                    bool at_end) const {
  const LibraryClip& clip = library_.clips[s.clips[a]];
  if (!event.empty()) {
    for (const LibraryEvent& e : clip.events) {
      if (e.kind == event) return s.start_frame[a] + e.frame;
    }
  }
  return s.start_frame[a] + (at_end ? clip.frames : 0);
}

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

}  // namespace mogra
