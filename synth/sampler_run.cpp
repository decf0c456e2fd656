// Synthesize: bootstrapping, the nested loops on K tempered chains, swaps, the best scene.
#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "synth/sampler.h"

namespace mogra {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

bool PlausibleWithoutCollisions(const ConstraintErrors& e, const SamplerOptions& o) {
  if (e.missing_role_symbols > 0) return false;
  for (size_t c = 0; c < e.tail_frames.size(); ++c) {
    if (e.can_continue[c] && e.tail_frames[c] > kTailToleranceFrames) return false;
  }

  for (double d : e.position_m) {
    if (d > o.plausible_position_m) return false;
  }
  for (double d : e.synch_frames) {
    if (d > o.plausible_synch_frames) return false;
  }
  return true;
}

// Whether `scene` meets the plausibility thresholds (false when they are unset). The collision
// sweep, most of the cost, runs only when everything else passes; `errors` is scratch.
bool Plausible(SceneEvaluator& evaluator, const Scene& scene, const SamplerOptions& o,
               ConstraintErrors& errors) {
  if (o.plausible_position_m <= 0.0) return false;
  evaluator.Errors(scene, errors, false);
  if (!PlausibleWithoutCollisions(errors, o)) return false;
  evaluator.AddCorrectionSpeed(scene, errors);
  if (errors.max_correction_speed_mps > o.plausible_correction_speed_mps) return false;
  evaluator.AddCollisions(scene, errors);
  return errors.max_penetration_m <= o.plausible_penetration_m;
}

struct ChainTimes {
  double outer = 0, inner = 0;
};

}  // namespace

Result<SamplerResult> Synthesize(const SynthesisProblem& problem, const Grammar& grammar,
                                 const ClipLibrary& library, const ClipTracks& tracks,
                                 const TransitionIndex* index, const SynthesisWeights& weights,
                                 const SamplerOptions& options, const Scene* from) {
  const auto start_time = Clock::now();
  SamplerResult result;
  const uint32_t k = std::max<uint32_t>(1, options.chains);
  std::vector<std::unique_ptr<Chain>> chains;
  for (uint32_t n = 0; n < k; ++n) {
    chains.push_back(std::make_unique<Chain>(
        problem, grammar, library, tracks, index, weights, options, options.seed * 1000003ULL + n,
        options.base_temperature * std::pow(options.temperature_ratio, n)));
  }
  // Run r starts from the earlier scene (--from) or from a bootstrap seeded by (seed, r).
  auto start_scene = [&](uint32_t run) -> Result<Scene> {
    if (from) return *from;
    SamplerOptions seeded = options;
    seeded.seed = options.seed + 0x9e3779b9ULL * run;
    return InitialScene(problem, grammar, library, chains[0]->evaluator(), seeded);
  };
  auto initial = start_scene(0);
  if (!initial.ok()) return initial.error();
  for (auto& chain : chains) chain->Reset(initial.value());
  result.initial = chains[0]->terms();
  result.best = chains[0]->scene();
  double best = chains[0]->energy();
  result.curve.emplace_back(Seconds(start_time), best);
  ConstraintErrors errors;
  if (Plausible(chains[0]->evaluator(), result.best, options, errors))
    result.plausible_seconds = Seconds(start_time);
  result.bootstrap_seconds = Seconds(start_time);  // with the chains' set-up and first check
  const auto loop_start = Clock::now();

  std::vector<ChainTimes> times(k);
  double coordinate_seconds = 0, restart_seconds = 0, check_seconds = 0;
  std::mt19937_64 swap_rng(options.seed ^ 0x5bd1e995ULL);
  std::vector<MoveStats> swaps(k);
  std::atomic<bool> stop{false};
  uint32_t iteration = 0;
  double run_best = best;  // the current run's lowest energy when it last dropped by restart_gain
  uint32_t run_gain_at = 0;
  // A stagnating run starts again from a fresh bootstrap (SamplerOptions::restart_after).
  auto restart_if_stuck = [&]() {
    double lowest = chains[0]->energy();
    for (auto& chain : chains) lowest = std::min(lowest, chain->energy());
    if (lowest < run_best - options.restart_gain) {
      run_best = lowest;
      run_gain_at = iteration;
    }
    if (options.restart_after == 0 || iteration - run_gain_at < options.restart_after) return;
    const auto restart_start = Clock::now();
    auto scene = start_scene(result.restarts + 1);
    restart_seconds += Seconds(restart_start);
    if (!scene.ok()) return;  // the first bootstrap succeeded, so a later one only fails alike
    ++result.restarts;
    for (auto& chain : chains) chain->Reset(scene.value());
    run_best = chains[0]->energy();
    run_gain_at = iteration;
  };
  // Runs on one thread while the others wait: swaps, best scene, restarts, stopping rules,
  // progress.
  // With several chains, each runs `sweeps` outer iterations between two meetings at the
  // barrier: a meeting wakes every thread, which on a loaded machine costs a scheduler slice.
  const uint32_t sweeps = k > 1 ? std::max<uint32_t>(1, options.sweeps_per_meeting) : 1;
  uint32_t meetings = 0;
  auto coordinate = [&]() noexcept {
    const auto coordinate_start = Clock::now();
    iteration += sweeps;
    ++meetings;
    for (uint32_t n = meetings % 2; n + 1 < k; n += 2) {
      Chain& a = *chains[n];
      Chain& b = *chains[n + 1];
      const double log_ratio =
          (a.energy() - b.energy()) * (1.0 / a.temperature() - 1.0 / b.temperature());
      ++swaps[n].proposed;
      if (log_ratio >= 0.0 ||
          std::log(std::uniform_real_distribution<double>(0.0, 1.0)(swap_rng)) < log_ratio) {
        // Swap the states by swapping the temperatures and then the chains' slots, so that no
        // scene is copied: chain objects keep their RNGs, slot n always holds temperature T_n.
        const double ta = a.temperature();
        a.set_temperature(b.temperature());
        b.set_temperature(ta);
        std::swap(chains[n], chains[n + 1]);
        ++swaps[n].accepted;
      }
    }
    // The result is the lowest-energy scene, or, with plausibility thresholds, the first
    // plausible scene any chain reaches: after a restart the chains' scenes are all above the
    // best energy, yet one of them may be plausible where the best is not (a lower energy
    // bought by a missed path end), so every chain's scene is checked, not only a new best.
    for (auto& chain : chains) {
      if (result.plausible_seconds >= 0) break;
      const auto check_start = Clock::now();
      const bool plausible = Plausible(chain->evaluator(), chain->scene(), options, errors);
      check_seconds += Seconds(check_start);
      if (plausible) {
        result.best = chain->scene();
        best = std::min(best, chain->energy());
        result.plausible_seconds = Seconds(start_time);
      } else if (chain->energy() < best) {
        best = chain->energy();
        result.best = chain->scene();
      }
    }
    restart_if_stuck();
    result.curve.emplace_back(Seconds(start_time), best);
    if (options.progress) {
      options.progress(
          {iteration, result.restarts, best, result.plausible_seconds >= 0, Seconds(start_time)});
    }
    if (options.cancel && options.cancel->load()) {
      result.cancelled = true;
      stop = true;
    }
    if (iteration >= options.outer_iterations) stop = true;
    if (options.time_limit_s > 0 && Seconds(start_time) >= options.time_limit_s) stop = true;
    if (result.plausible_seconds >= 0 && options.plausible_position_m > 0) stop = true;
    coordinate_seconds += Seconds(coordinate_start);
  };
  std::barrier sync(static_cast<std::ptrdiff_t>(k), coordinate);
  auto work = [&](uint32_t slot_hint) {
    (void)slot_hint;
    while (!stop.load()) {
      // Each thread advances the chain in its slot; slots are only permuted at the barrier.
      Chain& chain = *chains[slot_hint];
      for (uint32_t sweep = 0; sweep < sweeps; ++sweep) {
        auto t0 = Clock::now();
        chain.SubtreeStep();
        chain.ProductionStep();
        auto t1 = Clock::now();
        for (uint32_t j = 0; j < options.inner_iterations; ++j) chain.ClipStep();
        times[slot_hint].outer += std::chrono::duration<double>(t1 - t0).count();
        times[slot_hint].inner += Seconds(t1);
      }
      sync.arrive_and_wait();
    }
  };
  if (options.outer_iterations == 0) stop = true;
  if (options.cancel && options.cancel->load()) result.cancelled = stop = true;
  std::vector<std::thread> threads;
  for (uint32_t n = 1; n < k; ++n) threads.emplace_back(work, n);
  work(0);
  for (std::thread& t : threads) t.join();
  const double loop_seconds = Seconds(loop_start);

  result.iterations = iteration;
  for (uint32_t n = 0; n < k; ++n) {
    ChainStats stats = chains[n]->stats();
    stats.temperature = chains[n]->temperature();
    stats.swap = swaps[n];
    result.chains.push_back(stats);
  }
  for (const ChainTimes& t : times) result.thread_seconds.push_back(t.outer + t.inner);
  // The main thread's own steps; the rest of the loop is coordination and barrier waits.
  result.outer_seconds = times[0].outer;
  result.inner_seconds = times[0].inner;
  result.coordinate_seconds = coordinate_seconds;
  result.restart_seconds = restart_seconds;
  result.check_seconds = check_seconds;
  result.wait_seconds = std::max(
      0.0, loop_seconds - result.outer_seconds - result.inner_seconds - coordinate_seconds);
  const auto final_start = Clock::now();
  Chain scorer(problem, grammar, library, tracks, index, weights, options, 0, 1.0);
  scorer.Reset(result.best);
  result.final_terms = scorer.terms();
  result.best = scorer.scene();
  result.final_seconds = Seconds(final_start);
  result.total_seconds = Seconds(start_time);
  return result;
}

}  // namespace mogra
