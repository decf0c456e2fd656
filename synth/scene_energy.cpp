// SceneEvaluator's energy −log P(Z) (scene.h): each character's own terms (g_user, g_extra,
// the rules and constraints, g_smooth, g_effort, g_defend), the synchs, the collisions between
// bodies sampled every collision_step frames, the tails, and the incremental update after a
// clip substitution with its rollback. The errors it sums are measured in scene_constraints.cpp.
#include <algorithm>
#include <cmath>

#include "synth/scene.h"

namespace mogra {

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

void SceneEvaluator::OwnTerms(const Scene& scene, uint32_t c) {
  const CharacterState& s = scene.characters[c];
  const CharacterProblem& p = problem_.characters[c];
  CharacterTerms& t = own_[c];
  t = CharacterTerms{};
  std::vector<double>& errors = own_errors_[c];
  errors.assign(s.clips.size(), 0.0);
  t.user = (p.role.size() - s.lcs) / weights_.w_user;
  MarkExtraActions(c, s.actions, s.matched, scratch_extra_);
  for (uint32_t a = 0; a < s.clips.size(); ++a) {
    if (a < scratch_extra_.size() && scratch_extra_[a]) {
      t.extra += ExtraCost(scratch_extra_[a]);
      errors[a] += ExtraCost(scratch_extra_[a]);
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
  t.end = std::max(s.total_frames, ShotArrival(s, c));
  DefendTerms(scene, c, t, errors);
}

// g_defend of a marking defender over the sampled frames (samples_ of them, the scene's
// longest motion), each sample standing for collision_step frames.
void SceneEvaluator::DefendTerms(const Scene& scene, uint32_t c, CharacterTerms& t,
                                 std::vector<double>& errors) {
  const uint32_t m = problem_.characters[c].marks;
  if (m == kNoCharacter || m == c || scene.characters[c].clips.empty()) return;
  if (weights_.defend_position <= 0.0f && weights_.defend_facing <= 0.0f) return;
  const uint32_t step = std::max(1u, weights_.collision_step);
  const double seconds = step * library_.frame_time;
  const TrackSample* d = &track_[size_t{c} * samples_];
  const TrackSample* mark = &track_[size_t{m} * samples_];
  const uint32_t until = DefendUntil(scene.characters[c], c);
  for (uint32_t k = 0; k < samples_ && k * step < until; ++k) {
    const auto [off, facing] = DefendError(d[k], mark[k]);
    const double e = seconds * (weights_.defend_position * off + weights_.defend_facing * facing);
    t.defend += e;
    errors[d[k].action] += e;
  }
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

// Σ over the samples of the two bodies' penetration depth, / w3, the depths of samples from
// `from` on computed again (the others kept in depth_).
double SceneEvaluator::PairCollision(uint32_t i, uint32_t j, uint32_t from) {
  const size_t n = own_.size();
  const TrackSample* a = &track_[size_t{i} * samples_];
  const TrackSample* b = &track_[size_t{j} * samples_];
  float* depth = &depth_[(i * n + j) * samples_];
  for (uint32_t k = from; k < samples_; ++k) depth[k] = SamplePenetration(a[k], b[k]);
  double sum = 0.0;
  for (uint32_t k = 0; k < samples_; ++k) sum += depth[k];
  return sum / weights_.w_collision;
}

// Tracks of all characters (when the longest motion's sample count changed, or `changed` is
// empty) or of the changed ones, with the first sample of each that differs from before
// (first_changed_; track_ holds the previous tracks on entry). Returns whether all were
// sampled.
bool SceneEvaluator::SampleTracks(const Scene& scene, std::span<const uint8_t> changed) {
  const uint32_t step = std::max(1u, weights_.collision_step);
  uint32_t longest = 0;
  for (const CharacterState& s : scene.characters) longest = std::max(longest, s.total_frames);
  const uint32_t samples = longest / step + 1;
  const size_t n = scene.characters.size();
  const bool all = samples != samples_ || track_.size() != n * samples || changed.empty();
  samples_ = samples;
  track_.resize(n * samples);
  first_changed_.assign(n, all ? 0 : samples);
  for (uint32_t c = 0; c < n; ++c) {
    if (!all && !changed[c]) continue;
    TrackSample* out = &track_[size_t{c} * samples];
    if (all) {
      SampleTrack(scene.characters[c], c, step, samples, out);
      continue;
    }
    // The old samples are in backup_track_ (EvaluateChanged copied them).
    SampleTrack(scene.characters[c], c, step, samples, out);
    const TrackSample* old = &backup_track_[size_t{c} * samples];
    uint32_t k = 0;
    while (k < samples && out[k].pelvis == old[k].pelvis && out[k].heading == old[k].heading &&
           out[k].body == old[k].body)
      ++k;
    first_changed_[c] = k;
  }
  return all;
}

EnergyTerms SceneEvaluator::Sum(const Scene& scene,
                                std::vector<std::vector<double>>& errors) const {
  EnergyTerms terms;
  const size_t n = own_.size();
  errors.resize(n);
  uint32_t end = 0;
  for (size_t c = 0; c < n; ++c) end = std::max(end, own_[c].end);
  for (size_t c = 0; c < n; ++c) {
    terms.user += own_[c].user;
    terms.extra += own_[c].extra;
    terms.rules += own_[c].rules;
    terms.smooth += own_[c].smooth;
    terms.effort += own_[c].effort;
    terms.defend += own_[c].defend;
    errors[c].assign(own_errors_[c].begin(), own_errors_[c].end());
    for (size_t j = c + 1; j < n; ++j) terms.collision += pair_[c * n + j];
    // g_tail: the frames this player stands before the scene's end, charged to its last clip.
    const uint32_t frames = scene.characters[c].total_frames;
    if (end > frames + kTailToleranceFrames) {
      const double tail =
          weights_.tail * (end - frames - kTailToleranceFrames) * library_.frame_time;
      terms.tail += tail;
      if (!errors[c].empty()) errors[c].back() += tail;
    }
  }
  for (size_t k = 0; k < synch_value_.size(); ++k) {
    if (synch_action_a_[k] < 0) continue;
    terms.synch += synch_value_[k];
    errors[problem_.synchs[k].character_a][static_cast<size_t>(synch_action_a_[k])] +=
        0.5 * synch_value_[k];
    errors[problem_.synchs[k].character_b][static_cast<size_t>(synch_action_b_[k])] +=
        0.5 * synch_value_[k];
  }
  // Collisions: half of each pair's share to the clip each body is playing at the sample.
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = i + 1; j < n; ++j) {
      if (pair_[i * n + j] <= 0.0) continue;
      const float* depth = &depth_[(i * n + j) * samples_];
      for (uint32_t k = 0; k < samples_; ++k) {
        if (depth[k] <= 0.0f) continue;
        const double e = depth[k] / weights_.w_collision;
        if (!errors[i].empty()) errors[i][track_[i * samples_ + k].action] += 0.5 * e;
        if (!errors[j].empty()) errors[j][track_[j * samples_ + k].action] += 0.5 * e;
      }
    }
  }
  return terms;
}

EnergyTerms SceneEvaluator::Evaluate(const Scene& scene,
                                     std::vector<std::vector<double>>* clip_errors) {
  const size_t n = scene.characters.size();
  own_.resize(n);
  own_errors_.resize(n);
  SampleTracks(scene, {});
  for (uint32_t c = 0; c < n; ++c) OwnTerms(scene, c);
  SynchTerms(scene);
  pair_.assign(n * n, 0.0);
  depth_.assign(n * n * samples_, 0.0f);
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = i + 1; j < n; ++j) pair_[i * n + j] = PairCollision(i, j, 0);
  }
  return Sum(scene, clip_errors ? *clip_errors : scratch_errors_);
}

// Only what character `changed` touches: its own terms and its dependents' (the defenders who
// mark it, spliced again by Instantiate), those of the characters whose terms read their
// positions (readers_), their collision pairs (every pair when the scene's length changed), and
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
  backup_depth_.assign(depth_.begin(), depth_.end());
  backup_samples_ = samples_;
  backup_errors_.resize(n);
  backup_dirty_.assign(n, 0);
  changed_.assign(n, 0);
  changed_[changed] = 1;
  for (uint32_t d : dependents_[changed]) changed_[d] = 1;
  const bool all = SampleTracks(scene, changed_);
  auto recompute = [&](uint32_t c) {
    if (backup_dirty_[c]) return;
    backup_dirty_[c] = 1;
    backup_errors_[c].assign(own_errors_[c].begin(), own_errors_[c].end());
    OwnTerms(scene, c);
  };
  for (uint32_t c = 0; c < n; ++c) {
    if (!changed_[c] && !all) continue;
    recompute(c);
    for (uint32_t reader : readers_[c]) recompute(reader);
  }
  SynchTerms(scene);
  if (all) depth_.assign(n * n * samples_, 0.0f);
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = i + 1; j < n; ++j) {
      const uint32_t from = std::min(first_changed_[i], first_changed_[j]);
      if (from < samples_) pair_[i * n + j] = PairCollision(i, j, from);
    }
  }
  return Sum(scene, clip_errors ? *clip_errors : scratch_errors_);
}

void SceneEvaluator::Rollback() {
  own_.swap(backup_own_);
  pair_.swap(backup_pair_);
  synch_value_.swap(backup_synch_value_);
  synch_action_a_.swap(backup_synch_a_);
  synch_action_b_.swap(backup_synch_b_);
  track_.swap(backup_track_);
  depth_.swap(backup_depth_);
  samples_ = backup_samples_;
  for (size_t c = 0; c < backup_dirty_.size(); ++c) {
    if (backup_dirty_[c]) own_errors_[c].swap(backup_errors_[c]);
  }
}

}  // namespace mogra
