#include "synth/scene.h"

#include <algorithm>
#include <cmath>

namespace mogra {
namespace {

constexpr double kPi = 3.14159265358979323846;

// sqrt(x² + y²) without std::hypot's overflow guards, which cost more than the sampler can
// afford in its inner loop (distances here are metres on a court).
inline float Length(float x, float y) {
  return std::sqrt(x * x + y * y);
}

// Clips whose root moves less than this are not steered or warped (catch, idle, shots).
constexpr float kMovingClipMetres = 0.2f;

double AngleBetween(float heading, glm::vec2 direction) {
  if (direction.x == 0.0f && direction.y == 0.0f) return 0.0;
  double d = std::atan2(direction.x, direction.y) - heading;
  d = std::fmod(d + kPi, 2 * kPi);
  if (d < 0) d += 2 * kPi;
  return std::abs(d - kPi);
}

double DistanceToSegment(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
  const glm::vec2 ab = b - a;
  const float length2 = ab.x * ab.x + ab.y * ab.y;
  float t = length2 > 0 ? ((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / length2 : 0.0f;
  t = std::clamp(t, 0.0f, 1.0f);
  const glm::vec2 q = a + t * ab;
  return Length(p.x - q.x, p.y - q.y);
}

double OutsideBand(double d, double near, double far) {
  if (d < near) return near - d;
  if (d > far) return d - far;
  return 0.0;
}

}  // namespace

std::vector<SymbolId> RoleIds(const Grammar& grammar, std::span<const std::string> role) {
  std::vector<SymbolId> ids;
  for (const std::string& name : role) ids.push_back(grammar.find_symbol(name));
  return ids;
}

void SceneEvaluator::MarkExtraActions(std::span<const SymbolId> actions,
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
    extra[a] = 1;
  }
}

float StartHeading(const CharacterProblem& p) {
  if (p.heading_fixed) return p.start_heading;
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
  CharacterState& s = scene.characters[c];
  const CharacterProblem& p = problem_.characters[c];
  const size_t n = s.clips.size();
  if (match_role) {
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
  const float max_warp = weights_.stride_warp;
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

void SceneEvaluator::SampleTrack(const CharacterState& s, uint32_t c, uint32_t step, uint32_t count,
                                 glm::vec2* out) const {
  if (s.clips.empty()) {
    std::fill(out, out + count, problem_.characters[c].start_position);
    return;
  }
  size_t a = 0;
  for (uint32_t k = 0; k < count; ++k) {
    const uint32_t frame = k * step;
    while (a + 1 < s.clips.size() && s.start_frame[a + 1] <= frame) ++a;
    const uint32_t clip = s.clips[a];
    const uint32_t f = std::min(frame - s.start_frame[a], library_.clips[clip].frames);
    out[k] = s.placement[a].Apply(tracks_.position[tracks_.offset[clip] + f]);
  }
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

void SceneEvaluator::OwnTerms(const Scene& scene, uint32_t c) {
  const CharacterState& s = scene.characters[c];
  const CharacterProblem& p = problem_.characters[c];
  CharacterTerms& t = own_[c];
  t = CharacterTerms{};
  std::vector<double>& errors = own_errors_[c];
  errors.assign(s.clips.size(), 0.0);
  t.user = (p.role.size() - s.lcs) / weights_.w_user;
  MarkExtraActions(s.actions, s.matched, scratch_extra_);
  for (uint32_t a = 0; a < s.clips.size(); ++a) {
    if (a < scratch_extra_.size() && scratch_extra_[a]) {
      t.extra += weights_.extra_action;
      errors[a] += weights_.extra_action;
    }
    const double rules = RuleErrors(scene, c, a);
    t.rules += rules;
    errors[a] += rules;
    if (a + 1 < s.clips.size()) {
      const double seam = SeamCost(s.clips[a], s.clips[a + 1]) / weights_.w_smooth;
      t.smooth += seam;
      errors[a] += 0.5 * seam;
      errors[a + 1] += 0.5 * seam;
    }
  }
  for (const ActionConstraint& k : p.constraints) {
    const double e = k.weight * ConstraintError(scene, c, k);
    t.rules += e;
    if (k.role_index < s.role_match.size() && s.role_match[k.role_index] >= 0) {
      errors[static_cast<size_t>(s.role_match[k.role_index])] += e;
    }
  }
  t.effort = s.total_frames * library_.frame_time / weights_.w_effort;
}

void SceneEvaluator::SynchTerms(const Scene& scene) {
  const size_t n = problem_.synchs.size();
  synch_value_.assign(n, 0.0);
  synch_action_a_.assign(n, -1);
  synch_action_b_.assign(n, -1);
  for (size_t k = 0; k < n; ++k) {
    int32_t a = -1, b = -1;
    const double frames = SynchFrames(scene, k, a, b);
    if (a < 0) continue;
    synch_value_[k] = problem_.synchs[k].weight * weights_.synch * frames;
    synch_action_a_[k] = a;
    synch_action_b_[k] = b;
  }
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

double SceneEvaluator::PairCollision(uint32_t i, uint32_t j) const {
  const float reach = 2.0f * weights_.collision_radius, reach2 = reach * reach;
  const glm::vec2* a = &track_[i * samples_];
  const glm::vec2* b = &track_[j * samples_];
  double sum = 0.0;
  for (uint32_t k = 0; k < samples_; ++k) {
    const float dx = a[k].x - b[k].x, dy = a[k].y - b[k].y, d2 = dx * dx + dy * dy;
    if (d2 < reach2) sum += (reach - std::sqrt(d2)) / weights_.w_collision;
  }
  return sum;
}

// Tracks of all characters (when the longest motion's sample count changed) or of one.
bool SceneEvaluator::SampleTracks(const Scene& scene, uint32_t only) {
  const uint32_t step = std::max(1u, weights_.collision_step);
  uint32_t longest = 0;
  for (const CharacterState& s : scene.characters) longest = std::max(longest, s.total_frames);
  const uint32_t samples = longest / step + 1;
  const size_t n = scene.characters.size();
  const bool all = samples != samples_ || track_.size() != n * samples || only == kNoCharacter;
  samples_ = samples;
  track_.resize(n * samples);
  for (uint32_t c = 0; c < n; ++c) {
    if (all || c == only) SampleTrack(scene.characters[c], c, step, samples, &track_[c * samples]);
  }
  return all;
}

EnergyTerms SceneEvaluator::Sum(std::vector<std::vector<double>>& errors) const {
  EnergyTerms terms;
  const size_t n = own_.size();
  errors.resize(n);
  for (size_t c = 0; c < n; ++c) {
    terms.user += own_[c].user;
    terms.extra += own_[c].extra;
    terms.rules += own_[c].rules;
    terms.smooth += own_[c].smooth;
    terms.effort += own_[c].effort;
    errors[c].assign(own_errors_[c].begin(), own_errors_[c].end());
    for (size_t j = c + 1; j < n; ++j) terms.collision += pair_[c * n + j];
  }
  for (size_t k = 0; k < synch_value_.size(); ++k) {
    if (synch_action_a_[k] < 0) continue;
    terms.synch += synch_value_[k];
    errors[problem_.synchs[k].character_a][static_cast<size_t>(synch_action_a_[k])] +=
        0.5 * synch_value_[k];
    errors[problem_.synchs[k].character_b][static_cast<size_t>(synch_action_b_[k])] +=
        0.5 * synch_value_[k];
  }
  return terms;
}

EnergyTerms SceneEvaluator::Evaluate(const Scene& scene,
                                     std::vector<std::vector<double>>* clip_errors) {
  const size_t n = scene.characters.size();
  own_.resize(n);
  own_errors_.resize(n);
  for (uint32_t c = 0; c < n; ++c) OwnTerms(scene, c);
  SynchTerms(scene);
  SampleTracks(scene, kNoCharacter);
  pair_.assign(n * n, 0.0);
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = i + 1; j < n; ++j) pair_[i * n + j] = PairCollision(i, j);
  }
  return Sum(clip_errors ? *clip_errors : scratch_errors_);
}

// Only what character `changed` touches: its own terms, those of the characters whose rules read
// its position (readers_), its collision pairs (every pair when the scene's length changed), and
// the synchs (a handful). The previous values are kept for Rollback.
EnergyTerms SceneEvaluator::EvaluateChanged(const Scene& scene, uint32_t changed,
                                            std::vector<std::vector<double>>* clip_errors) {
  const size_t n = scene.characters.size();
  backup_own_.assign(own_.begin(), own_.end());
  backup_pair_.assign(pair_.begin(), pair_.end());
  backup_synch_value_.assign(synch_value_.begin(), synch_value_.end());
  backup_synch_a_.assign(synch_action_a_.begin(), synch_action_a_.end());
  backup_synch_b_.assign(synch_action_b_.begin(), synch_action_b_.end());
  backup_track_.assign(track_.begin(), track_.end());
  backup_samples_ = samples_;
  backup_errors_.resize(n);
  backup_dirty_.assign(n, 0);
  auto recompute = [&](uint32_t c) {
    if (backup_dirty_[c]) return;
    backup_dirty_[c] = 1;
    backup_errors_[c].assign(own_errors_[c].begin(), own_errors_[c].end());
    OwnTerms(scene, c);
  };
  recompute(changed);
  for (uint32_t reader : readers_[changed]) recompute(reader);
  SynchTerms(scene);
  const bool all = SampleTracks(scene, changed);
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = i + 1; j < n; ++j) {
      if (all || i == changed || j == changed) pair_[i * n + j] = PairCollision(i, j);
    }
  }
  return Sum(clip_errors ? *clip_errors : scratch_errors_);
}

void SceneEvaluator::Rollback() {
  own_.swap(backup_own_);
  pair_.swap(backup_pair_);
  synch_value_.swap(backup_synch_value_);
  synch_action_a_.swap(backup_synch_a_);
  synch_action_b_.swap(backup_synch_b_);
  track_.swap(backup_track_);
  samples_ = backup_samples_;
  for (size_t c = 0; c < backup_dirty_.size(); ++c) {
    if (backup_dirty_[c]) own_errors_[c].swap(backup_errors_[c]);
  }
}

}  // namespace mogra
