// The multi-level MCMC sampler (paper §5, Algorithm 1) with parallel tempering.
//
// Moves, each a Metropolis–Hastings step with its exact proposal ratio (sampler.cpp derives
// both in its comments):
//   Q_I  clip substitution: pick (character, action) with probability ∝ its clip error, replace
//        its clip by another of the same terminal: with probability α one of the candidates N
//        the transition index proposes (the k best to follow the previous clip and the k best to
//        precede the next one), else uniformly among the terminal's clips (ergodicity).
//   Q_P  production change: pick a node whose symbol has several productions (∝ E(T)), give it
//        another production; children that the old and new right-hand sides share keep their
//        subtrees and clips, the others are derived afresh (a wait inserted before an attack).
//   Q_S  subtree replacement: pick a nonterminal node with probability ∝ E(T) (eq. 10, the
//        geometric mean of its children's errors; a leaf's error is its clip's), regenerate its
//        subtree by random derivation with a length within ±3 of the old one, and instantiate it:
//        a new action that the leaf alignment pairs with an old action of the same terminal
//        keeps that clip with probability γ; the others draw clips aimed at the old duration.
// Outer loop: one Q_S and one Q_P step; inner loop: M Q_I steps. Each is a P-invariant kernel, so
// their composition targets P exactly. (Algorithm 1 runs the inner loop before accepting the outer
// move; that combined proposal has no tractable density, so the outer move is accepted on its
// own first.) Bootstrapping runs Q_S on P(X) alone per character until g_user = 0.
//
// Parallel tempering: chain n targets P(Z)^(1/T_n), T_n = base · ratio^n; after every outer
// iteration all chains meet at a barrier and neighbouring pairs (alternating even/odd) swap states
// with the probability of eq. 11. Each chain has its own RNG seeded from (seed, n); swaps draw from
// a master RNG: the result is deterministic for a seed and chain count unless the time limit stops
// the run at a different iteration. A run that stagnates restarts from a fresh bootstrap
// (SamplerOptions::restart_after); the best scene over all runs is the result.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"
#include "grammars/derivation.h"
#include "synth/scene.h"

namespace mogra {

// What the progress callback sees after each outer iteration.
struct SamplerProgress {
  uint32_t iteration = 0;
  uint32_t restarts = 0;
  double best_energy = 0;  // −log P of the best scene so far
  bool plausible = false;  // a scene met the plausibility thresholds (when they are set)
  double seconds = 0;      // since Synthesize started
};

struct SamplerOptions {
  uint64_t seed = 1;
  uint32_t chains = 1;
  uint32_t outer_iterations = 400;
  uint32_t inner_iterations = 40;  // M
  // With several chains: outer iterations each chain runs between two meetings (swaps, best
  // scene, plausibility checks, stopping). 1 meets after every iteration.
  uint32_t sweeps_per_meeting = 4;
  double time_limit_s = 0;  // 0: none
  // T_n = base · ratio^n. P itself is T = 1; the scene space is huge (every clip choice of every
  // action), so at T = 1 the sheer number of long strings outweighs their higher energy and the
  // chain drifts to padded strings. A colder base chain concentrates on low −log P (the best
  // sample is what synthesis returns) while the hotter ones keep exploring.
  double base_temperature = 0.2;
  double temperature_ratio = 1.6;
  float neighbour_mix = 0.7f;  // α: share of Q_I proposals drawn from the index candidates
  // γ: share of Q_I proposals for a player's last action drawn by length, to end it with the
  // others (Chain::ClipStep).
  float tail_mix = 0.4f;
  uint32_t candidates = 8;    // k per neighbour query
  uint32_t length_slack = 3;  // Q_S: new subtree length within ±slack of the old
  // Q_S draws the new subtree's clips so that their total length comes near the old one's
  // (Chain::TimedClips): with probability `timed_mix` from weights exp(−|miss| / timed_frames),
  // else uniformly. A regenerated subtree then keeps its partners' synchs more often.
  float timed_mix = 0.8f;
  float timed_frames = 3.0f;
  // γ: Q_S aligns the old and the new subtree's actions (a longest common subsequence) and an
  // aligned new action keeps the old action's clip with this probability. A re-derived tree then
  // changes only the actions it adds or drops, so that large subtrees (the whole string: waiting
  // before an attack needs the root's production) get accepted.
  float keep_mix = 0.9f;
  // Restarts: when the lowest energy of the current run has not dropped by `restart_gain` for
  // `restart_after` outer iterations, every chain starts again from a fresh bootstrap (seeded by
  // the seed and the restart count; with --from, from the earlier scene again). The best scene of
  // all runs is kept. Within a run each kernel still targets P; restarts only cut the heavy tail
  // of the time to a plausible scene, where a chain sits in a local minimum that needs several
  // uphill structure moves (a wait added at the root, a feint dropped) to leave. 0 disables.
  // Before issue 13, 1500 against 3000: both 35 of 35 plausible in the benchmark, the slowest
  // run 3.5 s against 5.3 s. With issue 13's stricter plausibility 400 (not yet compared with
  // 1500 on an idle machine; docs/benchmarks.md).
  uint32_t restart_after = 400;
  double restart_gain = 1.0;
  uint32_t max_actions = 48;  // per character
  uint32_t bootstrap_iterations = 20000;
  uint32_t bootstrap_polish = 3000;  // structure-only iterations after X first contains X̂
  // Stop early once a chain's current scene meets these (the benchmark's "plausible"), and
  // return that scene rather than the lowest-energy one; 0 disables. A plausible scene also has
  // no missing role symbol, no player who could go on stopping more than kTailToleranceFrames
  // before the end, and no two bodies overlapping by more than plausible_penetration_m.
  double plausible_position_m = 0.0, plausible_synch_frames = 0.0;
  // The benchmark's thresholds (`mogra synth --until-plausible`, the tactics board, Python's
  // until_plausible): path ends within 0.3 m, synchs within 2 frames.
  void StopWhenPlausible() {
    plausible_position_m = 0.3;
    plausible_synch_frames = 2.0;
  }
  double plausible_penetration_m = 0.02;
  // ... and no player needing post-processing to add more root speed than this (issue 13: at
  // most 1 m/s, less a margin for SeparateBodies).
  double plausible_correction_speed_mps = 0.8;
  // Called from the coordinating thread after each outer iteration.
  std::function<void(const SamplerProgress&)> progress;
  // When set and true, the run stops after the current outer iteration (checked there and before
  // the first), and the result is the best scene so far with SamplerResult::cancelled set. The
  // board's newer edits cancel older runs this way.
  const std::atomic<bool>* cancel = nullptr;
};

struct MoveStats {
  uint64_t proposed = 0, accepted = 0;
};

struct ChainStats {
  double temperature = 1;
  MoveStats clip, subtree, production, swap;
};

struct SamplerResult {
  Scene best;
  EnergyTerms initial, final_terms;
  std::vector<ChainStats> chains;
  uint32_t iterations = 0;
  uint32_t restarts = 0;
  bool cancelled = false;  // SamplerOptions::cancel stopped the run
  // Wall time, in phases that add up to total_seconds: bootstrap (the first), then the loop —
  // the main thread's structure steps (outer) and clip steps (inner), the coordination between
  // iterations (swaps, plausibility checks, best-scene copies, restarts with their bootstraps:
  // coordinate, of which restart and check), and the main thread waiting at the barrier for the
  // other chains (wait) — then scoring the result (final).
  double bootstrap_seconds = 0, outer_seconds = 0, inner_seconds = 0, coordinate_seconds = 0,
         restart_seconds = 0, check_seconds = 0, wait_seconds = 0, final_seconds = 0,
         total_seconds = 0;
  std::vector<double>
      thread_seconds;             // per chain thread: its steps' time (thread 0 = outer + inner)
  double plausible_seconds = -1;  // when a scene first met the plausibility thresholds
  std::vector<std::pair<double, double>> curve;  // (seconds, best energy) after each iteration
};

// The initial structure (bootstrapped to g_user = 0 when reachable) and a random instantiation.
// Fails (kInvalidInput) when a character's start symbol is not in the grammar or a terminal of
// its role has no clip in the library. Characters listed in `supplied` are checked but left
// empty, for the caller to fill (an incremental update restores them from the earlier state;
// bootstrapping them too cost 0.1-0.3 s per edit).
Result<Scene> InitialScene(const SynthesisProblem& problem, const Grammar& grammar,
                           const ClipLibrary& library, const SceneEvaluator& evaluator,
                           const SamplerOptions& options, std::span<const uint32_t> supplied = {});

Result<SamplerResult> Synthesize(const SynthesisProblem& problem, const Grammar& grammar,
                                 const ClipLibrary& library, const ClipTracks& tracks,
                                 const TransitionIndex* index, const SynthesisWeights& weights,
                                 const SamplerOptions& options, const Scene* from = nullptr);

// One chain, exposed for tests (the stationary-distribution test runs it directly).
class Chain {
 public:
  Chain(const SynthesisProblem& problem, const Grammar& grammar, const ClipLibrary& library,
        const ClipTracks& tracks, const TransitionIndex* index, const SynthesisWeights& weights,
        const SamplerOptions& options, uint64_t seed, double temperature);
  void Reset(const Scene& scene);
  // One Q_I / Q_S Metropolis–Hastings step; returns whether it was accepted.
  bool ClipStep();
  bool SubtreeStep();
  bool ProductionStep();
  const Scene& scene() const { return scene_; }
  double energy() const { return energy_; }
  EnergyTerms terms() { return evaluator_.Evaluate(scene_); }
  double temperature() const { return temperature_; }
  void set_temperature(double t) { temperature_ = t; }
  ChainStats& stats() { return stats_; }
  SceneEvaluator& evaluator() { return evaluator_; }

 private:
  double PickWeight(double error) const;
  void CandidatesFor(uint32_t c, uint32_t a, std::vector<uint32_t>& out);
  double TimedClips(const std::vector<SymbolId>& actions, uint32_t begin, uint32_t end,
                    double target_frames, const std::vector<int32_t>& keep, bool draw,
                    std::vector<uint32_t>& clips);
  // exp E(v) per node of every character (0 for leaves and, with `changeable_only`, for nodes
  // whose symbol has one production); returns the sum.
  double NodeWeights(const Scene& scene, const std::vector<std::vector<double>>& errors,
                     bool changeable_only, std::vector<std::vector<double>>& out) const;
  // Metropolis–Hastings on a whole-scene proposal (proposal_, proposal_errors_): swaps it in
  // when accepted, else restores the evaluator's cache to scene_.
  bool AcceptProposal(double log_ratio, double proposed_energy, MoveStats& stats);
  // Draws (character, node) of the current scene with probability weight / total, the weights
  // being NodeWeights(scene_, errors_, changeable_only) (kept in node_weights_ for the Hastings
  // ratio); false when no node is eligible.
  bool PickNode(bool changeable_only, uint32_t& c, uint32_t& node, double& total);
  // Node errors E(T) of character c's tree (preorder), from its clip errors.
  void NodeErrors(const CharacterState& s, const std::vector<double>& clip_errors,
                  std::vector<double>& out) const;

  const Grammar& grammar_;
  const ClipLibrary& library_;
  const TransitionIndex* index_;
  SamplerOptions options_;
  SceneEvaluator evaluator_;
  RandomDeriver deriver_;
  std::mt19937_64 rng_;
  double temperature_;
  Scene scene_, proposal_;
  double energy_ = 0;
  std::vector<std::vector<double>> errors_, proposal_errors_;
  std::vector<int32_t> index_symbol_;  // grammar terminal → index symbol id (-1: none)
  std::vector<double> mean_frames_;    // per terminal: the mean length of its clips
  std::vector<double> rest_frames_, timed_weights_;  // TimedClips scratch
  std::vector<int32_t> keep_new_, keep_old_;         // Q_S: clip kept per re-derived action
  std::vector<int32_t> old_to_new_, new_to_old_;     // Q_S: the leaf alignment
  std::vector<uint16_t> lcs_table_;
  std::vector<uint32_t> candidates_;
  std::vector<Transition> transitions_;
  // The library clips of each index row (CSR: row r's are row_clips_[row_clip_begin_[r] ..
  // row_clip_begin_[r + 1]), ascending): a candidate row becomes its clips without scanning the
  // terminal's pool, which grows with the library (issue 21).
  std::vector<uint32_t> row_clip_begin_, row_clips_;
  TransitionScratch scratch_;
  RandomDeriver::Scratch derivation_;
  std::vector<std::vector<double>> node_weights_, proposal_weights_;
  ChainStats stats_;
};

}  // namespace mogra
