// Scene state and plausibility (paper §2, §4) for the multi-level sampler (sampler.h).
//
// Per character: the parse tree T, the action string X (T's leaves) and the instantiated clip
// sequence Y (one library clip per action). Instantiate() splices Y: each clip's frame 0 is
// placed, by a planar rigid transform, where the previous clip's extrapolated end lies, facing
// the same way (the first clip at the character's start circle and heading); clips follow each
// other in time without overlap, so the scene frame of an action is the sum of the frames before
// it. Pose seams are blended afterwards (scene_motion.h); the root path is what the rules see.
//
// −log P(Z) = g_user/w1 + g_extra + Σ_k c_k f_k + g_smooth/w2 + g_collision/w3 + g_effort/w4,
// g_parse always 1 because every proposal is a derivation of the grammar. The terms:
//   g_user       |X̂| − LCS(X, X̂)
//   f_pos        metres between the root and the point (diagram circles and path ends)
//   f_dir        radians between the facing and the direction to the target (key frame)
//   f_dist       metres outside the band (continuous instead of the paper's 0/1, so that the
//                chain feels the way in; a 0/1 step gives no gradient to random proposals)
//   f_line       metres from the root to the segment
//   f_synch      frames of |(t_b − t_a) − Δt|, Δt the ball's flight time at `ball_speed`
//   g_smooth     Σ transition cost (synth/transition_cost.h) over consecutive clips
//   g_collision  Σ over sampled frames and character pairs of the penetration depth of their
//                bodies (one capsule per bone, body_capsules.h), metres
//   g_effort     total seconds of motion
//   g_tail       seconds each player stands before the scene's end (its last motion, or a shot's
//                ball reaching the rim), beyond a 2-frame tolerance: every player acts until
//                the end (an extension, issue 13)
//   g_defend     per sampled second of a defender who marks an attacker: metres off the segment
//                from the mark to the rim and outside 0.6-1.8 m of the mark, and radians of
//                facing beyond 25° from the mark (the paper's line(opponent, rim) and
//                dir(opponent) of run† and walk†, applied to every frame, waiting included)
//   g_extra      actions that match no role symbol, are not free moves and do not repeat the
//                role action after them (an extension: the
//                paper's g_user only counts missing symbols, so nothing stopped an extra shot)
// Grammar rules come from the terminals' annotations (rules on a marked occurrence only where
// the tree used that occurrence); the grammar's synch rules are not evaluated here because the
// diagram's synchs (SynthesisProblem::synchs) name the partner and the action precisely.
//
// Where the evaluator's parts live: role matching (g_user's LCS, CanContinue) in
// role_matching.h; construction in scene.cpp; Instantiate (splicing Y) in scene_instantiate.cpp;
// the scene at a frame (position, facing, events, bodies, penetration) in scene_sampling.cpp;
// the constraint errors (f_*, the grammar's rules, f_synch, g_defend, Errors) in
// scene_constraints.cpp; −log P and its incremental update in scene_energy.cpp.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "grammars/earley.h"
#include "grammars/grammar.h"
#include "grammars/parse_tree.h"
#include "synth/clip_library.h"
#include "synth/clip_tracks.h"
#include "synth/problem.h"
#include "synth/transition_index.h"

namespace mogra {

// Every weight of −log P in one place (docs/synthesis.md explains how to tune them).
struct SynthesisWeights {
  float w_user = 0.001f;      // w1: g_user / w1: 1000 per missing role symbol (X keeps X̂)
  float w_smooth = 10.0f;     // w2: transition cost units
  float w_collision = 0.02f;  // w3: metres of overlap summed over sampled frames
  float w_effort = 1.0f;      // w4: seconds
  // c_k of f_pos, per metre. 20 rather than 10: at 10 a missed path end could cost less than
  // the shorter, smoother clips it allowed (Backdoor's zigzag end 0.6 m off at −log P 33, below
  // every plausible scene's 43–93); the benchmark went from 68–69 to 70 of 70 plausible runs.
  float position = 20.0f;
  float direction = 1.0f;   // c_k of f_dir, per radian
  float distance = 2.0f;    // c_k of f_dist, per metre outside the band
  float line = 2.0f;        // c_k of f_line, per metre
  float synch = 1.0f;       // c_k of f_synch, per frame
  float ball_speed = 7.0f;  // m/s along the ground, for pass flight times
  // Splicing may turn each clip by up to this many degrees towards the character's next path end
  // (a curved run from straight clips; 0 disables). Post-processing removes what remains.
  float steer_degrees = 25.0f;
  // ... and scale each moving clip's ground travel by up to ±this fraction so that the clips
  // towards a path end cover its distance (stride warping, as in Unreal's Animation Warping; the
  // feet are re-planted by post-processing's foot locking). 0 disables.
  float stride_warp = 0.15f;
  uint32_t collision_step = 4;  // frames between samples of collisions and of g_defend
  // g_tail, per second a player stops before the scene's end (beyond kTailToleranceFrames).
  // Above the 1 per second of g_effort that waiting costs, so that waiting pays for itself, and
  // below a missed path end (20 per metre).
  float tail = 10.0f;
  // g_defend: per metre·second off the line or band, per radian·second beyond the tolerance.
  float defend_position = 2.0f;
  float defend_facing = 1.0f;
  // Splicing turns each clip of a marking defender (that no path end steers) by up to this many
  // degrees so that it faces its mark at the clip's key frame (orientation warping).
  float defend_turn_degrees = 45.0f;
  // g_extra: each action of X that matches no role symbol costs `extra_action`, except these
  // (moving about, guarding): an unplanned catch, pass or shot would need a second ball.
  float extra_action = 5.0f;
  std::vector<std::string> free_symbols = {"run", "walk", "idle", "guard"};
  // ... and an unmatched action that takes, holds, passes or shoots the ball costs this much:
  // the one ball follows the diagram's passes, so such an action would mime a pass without it
  // (a holder "passing" twice to wait for its receiver).
  float extra_ball_action = 100.0f;
  std::vector<std::string> ball_symbols = {"hold", "catch", "pass", "shoot", "layup"};
};

// Frames a player may stop before the scene's end and still count as acting to the end.
inline constexpr uint32_t kTailToleranceFrames = 2;

struct CharacterState {
  ParseTree tree;
  std::vector<SymbolId> actions;  // X
  std::vector<uint32_t> clips;    // Y: library clip per action
  // Filled by Instantiate:
  std::vector<PlanarTransform> placement;  // per action
  std::vector<uint32_t> start_frame;       // per action, scene frame of its frame 0
  uint32_t total_frames = 0;
  std::vector<int32_t> role_match;    // per X̂ element: the matched action, or -1
  std::vector<uint8_t> matched;       // per action: matched by an X̂ element
  std::vector<uint32_t> leaf_nodes;   // per action: its leaf in the tree
  std::vector<int32_t> steer_target;  // per action: the constraint it steers towards, or -1
  std::vector<float> steer_travel;    // per action: see SceneEvaluator::MeasureSteerTravel
  uint32_t lcs = 0;
  bool can_continue = true;  // the grammar allows another action after X (CanContinue)
};

struct Scene {
  std::vector<CharacterState> characters;
};

struct EnergyTerms {
  double user = 0, extra = 0, rules = 0, synch = 0, smooth = 0, collision = 0, effort = 0;
  double tail = 0, defend = 0;
  double total() const {
    return user + extra + rules + synch + smooth + collision + effort + tail + defend;
  }
};

// Raw constraint errors, for reports and the "plausible" test (issue 6's benchmark).
struct ConstraintErrors {
  std::vector<double> position_m;  // every positional constraint
  std::vector<double> synch_frames;
  double max_penetration_m = 0;   // the deepest body overlap of two players at any frame
  uint32_t collision_frames = 0;  // frames where two players' bodies overlap at all
  uint32_t missing_role_symbols = 0;
  uint32_t scene_frames = 0;          // the scene's end (SceneEvaluator::SceneEnd)
  std::vector<uint32_t> tail_frames;  // per character: frames it stops before the end
  std::vector<uint8_t> can_continue;  // per character: whether the grammar lets X go on
  // The largest root speed that post-processing's path correction (the spline through the
  // position residuals, scene_motion.h) would add to any player, m/s.
  double max_correction_speed_mps = 0;
};

class SceneEvaluator {
 public:
  // All references must outlive the evaluator. `index` may be null (g_smooth is then 0).
  SceneEvaluator(const SynthesisProblem& problem, const Grammar& grammar,
                 const ClipLibrary& library, const ClipTracks& tracks, const TransitionIndex* index,
                 const SynthesisWeights& weights);

  // Splices character `c`'s clips and, when `match_role`, matches its role string (LCS; needed
  // after X changed — clip substitutions keep X and skip it, and then allocate nothing). The
  // defenders marking `c` (Dependents) are spliced again too: their clips turn to face it.
  void Instantiate(Scene& scene, uint32_t c, bool match_role = true) const;
  // Every character, marks before the defenders who mark them, except those in `skip` (empty
  // characters the caller fills later: a defender marking one faces its start position until
  // the caller instantiates the scene again).
  void InstantiateAll(Scene& scene, std::span<const uint32_t> skip = {}) const;
  // The defenders whose splicing reads character c (they mark it).
  std::span<const uint32_t> Dependents(uint32_t c) const { return dependents_[c]; }
  // The scene's end: the last frame of any player's motion, or a shot's ball reaching the rim.
  uint32_t SceneEnd(const Scene& scene) const;
  // The latest end (motion or shot) of the characters other than c, in the scene last
  // evaluated.
  uint32_t OthersEnd(uint32_t c) const {
    uint32_t end = 0;
    for (size_t k = 0; k < own_.size(); ++k) {
      if (k != c) end = std::max(end, own_[k].end);
    }
    return end;
  }
  // The frame at which character c's shot (its first action of a shot symbol) reaches the rim,
  // or 0 without a shot.
  uint32_t ShotArrival(const CharacterState& state, uint32_t c) const;
  // Until which frame a marking defender has no other instruction from the diagram: the start
  // of the action matched to its second role symbol (the first is the guard every marking
  // defender starts with; the others are paths, blocks, pushes), else never (UINT32_MAX).
  // g_defend applies before it.
  uint32_t DefendUntil(const CharacterState& state, uint32_t c) const;
  // −log P(Z) by term. `clip_errors`, when given, receives per character per action the error
  // attributed to that clip (its rules, half of each adjacent seam, its synchs and collisions),
  // the weights Q_I picks clips by. Allocation-free after the first call with a scene shape.
  EnergyTerms Evaluate(const Scene& scene, std::vector<std::vector<double>>* clip_errors = nullptr);
  // The same after only character `changed` changed (its clips, or X and T too) since the last
  // Evaluate or EvaluateChanged (on this scene, or on a copy differing in that character only):
  // re-evaluates only the terms that read it. Rollback undoes the last EvaluateChanged (the
  // caller rejected the move and kept the scene before it).
  EnergyTerms EvaluateChanged(const Scene& scene, uint32_t changed,
                              std::vector<std::vector<double>>* clip_errors = nullptr);
  void Rollback();
  ConstraintErrors Errors(const Scene& scene);
  // The same into `out` (its buffers reused); without `collisions`, collision_frames,
  // max_penetration_m and max_correction_speed_mps stay 0 and the frame-by-frame collision
  // sweep, most of the cost, is skipped. AddCollisions runs that sweep alone, filling in the
  // collision fields.
  void Errors(const Scene& scene, ConstraintErrors& out, bool collisions = true);
  void AddCollisions(const Scene& scene, ConstraintErrors& out) const;
  // max_correction_speed_mps alone (it allocates: the coordinator's checks, not the steps).
  void AddCorrectionSpeed(const Scene& scene, ConstraintErrors& out) const;

  // Where character `c` is (pelvis on the ground) and faces at scene frame t; before its first
  // frame at its start, after its last frame where its motion ended.
  glm::vec2 PositionAt(const CharacterState& state, uint32_t c, uint32_t frame) const;
  float HeadingAt(const CharacterState& state, uint32_t c, uint32_t frame) const;
  // Where character c is at a scene frame: the pelvis on the ground, the facing, the clip
  // frame's body (ClipTracks::body_relative) and how to place it.
  struct TrackSample {
    glm::vec2 pelvis{0.0f};
    float heading = 0.0f;
    float cos_yaw = 1.0f, sin_yaw = 0.0f;
    float reach = 0.0f;  // ClipTracks::reach
    uint32_t body = 0;   // index of the first body point in ClipTracks::body_relative
    uint32_t action = 0;
  };
  TrackSample SampleAt(const CharacterState& state, uint32_t c, uint32_t frame) const;
  // SampleAt at frames 0, step, 2·step, … (count of them), in one pass over the clips.
  void SampleTrack(const CharacterState& state, uint32_t c, uint32_t step, uint32_t count,
                   TrackSample* out) const;
  // The world body points of a sample (ClipTracks::body_points of them).
  void PlaceBody(const TrackSample& sample, std::span<glm::vec3> out) const;
  // Penetration depth of two characters' bodies at their samples (0 when apart).
  float SamplePenetration(const TrackSample& a, const TrackSample& b) const;
  // g_defend's error at one sample of defender `d` and its mark `m` (before the weights' time
  // factor): metres off, radians off.
  std::pair<double, double> DefendError(const TrackSample& d, const TrackSample& m) const;
  // The scene frame of `event` in action `a` (its first event of that kind; the clip's end when
  // the kind is empty or absent and `at_end`, else its start).
  uint32_t EventFrame(const CharacterState& state, uint32_t a, const std::string& event,
                      bool at_end) const;

  const SynthesisWeights& weights() const { return weights_; }
  const ClipTracks& tracks() const { return tracks_; }
  // Whether unmatched occurrences of `terminal` are free (SynthesisWeights::free_symbols).
  bool IsFree(SymbolId terminal) const { return free_symbol_[terminal] != 0; }
  // extra[a] = 1 for each action that g_extra charges: unmatched, not a free move, and not a
  // repeat of the matched action that follows it.
  // For character c: the initial ball holder's moves before its first role action (it would
  // run with the ball) are extra too, except idle. extra[a] = 2 for a ball action
  // (SynthesisWeights::ball_symbols), whose cost is ExtraCost(2).
  void MarkExtraActions(uint32_t c, std::span<const SymbolId> actions,
                        std::span<const uint8_t> matched, std::vector<uint8_t>& extra) const;
  double ExtraCost(uint8_t mark) const {
    return mark == 2 ? weights_.extra_ball_action : mark ? weights_.extra_action : 0.0;
  }
  // Index row of a library clip, or -1.
  int32_t Row(uint32_t clip) const { return rows_[clip]; }
  double SeamCost(uint32_t clip_a, uint32_t clip_b) const;

 private:
  void MeasureSteerTravel(CharacterState& state) const;
  void Splice(Scene& scene, uint32_t c, bool match_role) const;
  bool SteersToMark(uint32_t c, SymbolId terminal) const;
  std::pair<size_t, uint32_t> Locate(const CharacterState& state, uint32_t frame) const;
  double ConstraintError(const Scene& scene, uint32_t c, const ActionConstraint& k) const;
  double RuleErrors(const Scene& scene, uint32_t c, uint32_t a) const;
  uint32_t OpponentOf(const Scene& scene, uint32_t c, uint32_t frame) const;
  uint32_t ReceiverOf(uint32_t c, uint32_t role_action, const Scene& scene) const;

  const SynthesisProblem& problem_;
  const Grammar& grammar_;
  const ClipLibrary& library_;
  const ClipTracks& tracks_;
  const TransitionIndex* index_;
  SynthesisWeights weights_;
  std::vector<int32_t> rows_;
  std::vector<uint8_t> free_symbol_;  // per terminal
  struct CharacterTerms {
    double user = 0, extra = 0, rules = 0, smooth = 0, effort = 0, defend = 0;
    uint32_t end = 0;  // max(total frames, shot arrival)
  };
  void OwnTerms(const Scene& scene, uint32_t c);
  void DefendTerms(const Scene& scene, uint32_t c, CharacterTerms& t, std::vector<double>& errors);
  void SynchTerms(const Scene& scene);
  double SynchFrames(const Scene& scene, size_t k, int32_t& a, int32_t& b) const;
  bool SampleTracks(const Scene& scene, std::span<const uint8_t> changed);
  double PairCollision(uint32_t i, uint32_t j, uint32_t from);
  EnergyTerms Sum(const Scene& scene, std::vector<std::vector<double>>& errors) const;

  std::vector<std::vector<uint32_t>> readers_;
  std::vector<std::vector<uint32_t>> dependents_;
  std::vector<uint32_t> instantiation_order_;
  std::vector<uint8_t> shot_symbol_, steer_to_mark_, standing_symbol_,
      ball_symbol_;                                 // per terminal
  std::vector<uint8_t> changed_;                    // EvaluateChanged's scratch
  mutable std::vector<glm::vec3> body_a_, body_b_;  // SamplePenetration's scratch
  mutable std::vector<TrackSample> frame_samples_;  // AddCollisions' scratch
  mutable std::unique_ptr<EarleyParser> parser_;    // CanContinue (one evaluator per chain)
  std::vector<std::vector<SymbolId>> role_ids_;     // X̂ per character
  mutable std::vector<uint16_t> lcs_table_;  // Instantiate's scratch (one evaluator per chain)
  std::vector<uint8_t> scratch_extra_;
  std::vector<std::vector<double>> scratch_errors_;
  // The cache of the last evaluation, and its copy before the last EvaluateChanged.
  std::vector<CharacterTerms> own_, backup_own_;
  std::vector<std::vector<double>> own_errors_, backup_errors_;
  std::vector<uint8_t> backup_dirty_;
  std::vector<double> pair_, backup_pair_, synch_value_, backup_synch_value_;
  std::vector<int32_t> synch_action_a_, synch_action_b_, backup_synch_a_, backup_synch_b_;
  std::vector<TrackSample> track_, backup_track_;  // characters × samples_
  // Per pair (i · n + j, i < j) and sample, the bodies' penetration depth; and, after
  // SampleTracks, the first sample of each character that changed (samples_: none).
  std::vector<float> depth_, backup_depth_;
  std::vector<uint32_t> first_changed_;
  uint32_t samples_ = 0, backup_samples_ = 0;
};

// The heading a character starts with: the diagram's, or facing its first path's end when the
// diagram gave none (CharacterProblem::heading_fixed).
float StartHeading(const CharacterProblem& problem);

// The symbols of shots, whose ball flies to the rim (shoot, layup).
bool IsShotSymbol(const std::string& name);

}  // namespace mogra
