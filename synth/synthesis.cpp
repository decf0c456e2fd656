// RunSynthesis: library, index, sampler, post-processing, ball track.
#include "synth/synthesis.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "synth/body_separation.h"
#include "synth/index_store.h"

namespace mogra {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

}  // namespace

Result<SynthesisResources> LoadSynthesisResources(Library& library, const Grammar& grammar,
                                                  const ClipLibraryOptions& options) {
  SynthesisResources out;
  auto revision = library.CatalogRevision();
  if (!revision.ok()) return revision.error();
  out.catalog_revision = revision.value();
  auto t0 = Clock::now();
  auto clips = LoadClipLibrary(library, grammar, options);
  if (!clips.ok()) return clips.error();
  out.library = std::move(clips.value());
  out.seconds_library = Seconds(t0);
  t0 = Clock::now();
  auto index = EnsureTransitionIndex(library);
  if (!index.ok()) return index.error();
  out.index = std::move(index->index);
  out.seconds_index = Seconds(t0);
  t0 = Clock::now();
  auto tracks = ComputeClipTracks(out.library);
  if (!tracks.ok()) return tracks.error();
  out.tracks = std::move(tracks.value());
  out.seconds_tracks = Seconds(t0);
  return out;
}

Result<SynthesisOutcome> RunSynthesis(Library& library, const Grammar& grammar,
                                      const SynthesisProblem& problem,
                                      const SynthesisRunOptions& options) {
  auto resources = LoadSynthesisResources(library, grammar, options.library);
  if (!resources.ok()) return resources.error();
  return RunSynthesis(resources.value(), grammar, problem, options);
}

Result<SynthesisOutcome> RunSynthesis(const SynthesisResources& resources, const Grammar& grammar,
                                      const SynthesisProblem& problem,
                                      const SynthesisRunOptions& options) {
  SynthesisOutcome out;
  out.problem = problem;
  out.weights = options.weights;
  out.library = resources.library;
  for (const auto& [clip, why] : out.library.excluded)
    out.notes.push_back("clip:" + std::to_string(clip) + " excluded: " + why);
  out.seconds_library = resources.seconds_library;
  out.seconds_index = resources.seconds_index;
  const ClipTracks& tracks = resources.tracks;
  const TransitionIndex* index = &resources.index;
  SceneEvaluator evaluator(problem, grammar, out.library, tracks, index, options.weights);
  auto t0 = Clock::now();
  Scene initial;
  const Scene* from = nullptr;
  if (!options.from_directory.empty() || !options.from_state.empty()) {
    const bool file = !options.from_directory.empty();
    auto previous = file ? ReadSynthesisState(options.from_directory, grammar, out.library, problem,
                                              out.restored)
                         : ParseSynthesisState(options.from_state, "the previous state", grammar,
                                               out.library, problem, out.restored);
    if (!previous.ok()) return previous.error();
    // Only the players not restored are bootstrapped.
    auto scene =
        InitialScene(problem, grammar, out.library, evaluator, options.sampler, out.restored);
    if (!scene.ok()) return scene.error();
    initial = std::move(scene.value());
    for (uint32_t c : out.restored) initial.characters[c] = previous->characters[c];
    evaluator.InstantiateAll(initial);
    out.notes.push_back("restarted from " +
                        (file ? options.from_directory : std::string("the previous state")) + ": " +
                        std::to_string(out.restored.size()) + " of " +
                        std::to_string(problem.characters.size()) + " player(s) restored");
    from = &initial;
  }
  // The resources' tracks and, with --from, reading the earlier scene.
  out.seconds_tracks = resources.seconds_tracks + Seconds(t0);
  auto result = Synthesize(problem, grammar, out.library, tracks, index, options.weights,
                           options.sampler, from);
  if (!result.ok()) return result.error();
  out.result = std::move(result.value());
  t0 = Clock::now();
  Scene& best = out.result.best;
  evaluator.InstantiateAll(best);
  out.errors_before_post = evaluator.Errors(best);
  // Every motion runs to the scene's end: a player who stops early (a shooter, whom the grammar
  // gives nothing after the shot, or one within the 2-frame tolerance) settles into an idle clip.
  out.scene_frames = evaluator.SceneEnd(best);
  const int32_t settle = SettleClip(out.library, grammar);
  for (uint32_t c = 0; c < best.characters.size(); ++c) {
    const CharacterState& s = best.characters[c];
    Motion motion = SpliceCharacter(out.library, s);
    PlayerSettle ending;
    if (out.scene_frames > s.total_frames && !s.actions.empty()) {
      ending.frames = out.scene_frames - s.total_frames;
      const std::string& last = grammar.symbol_name(s.actions.back());
      ending.reason =
          !s.can_continue ? "the grammar allows no action after '" + last + "'"
          : ending.frames <= kTailToleranceFrames
              ? "within the " + std::to_string(kTailToleranceFrames) +
                    "-frame tolerance of the scene's end"
              : "stopped " + std::to_string(ending.frames) + " frames before the scene's end";
      if (settle >= 0) {
        AppendSettle(out.library, tracks, static_cast<uint32_t>(settle),
                     evaluator.PositionAt(s, c, s.total_frames),
                     evaluator.HeadingAt(s, c, s.total_frames), ending.frames, motion);
      } else {
        ending.reason += "; no idle clip to settle into: the last pose is held";
        std::vector<float> values(motion.values().begin(), motion.values().end());
        const uint32_t channels = motion.channel_count();
        const std::vector<float> held(values.end() - channels, values.end());
        for (uint32_t f = 0; f < ending.frames; ++f)
          values.insert(values.end(), held.begin(), held.end());
        motion = Motion(out.scene_frames, channels, motion.frame_time(), std::move(values));
      }
    }
    auto post = CorrectRootPath(out.library.character, motion,
                                RootTargets(problem, evaluator, out.library, best, c));
    if (!post.ok()) return post.error();
    out.post.push_back(post.value());
    out.settles.push_back(ending);
    out.motions.push_back(std::move(motion));
  }
  // Bodies that the blends and corrections made overlap are pushed apart, then the feet are
  // planted on the final root paths. Twice: planting a foot moves it by a few centimetres, into
  // a neighbour's shin (Screen seed 4: A2's foot in D2's shin by 4.8 cm after one round, 0.0
  // after two); the second round's pushes are small, so the feet it shifts are re-planted.
  // The report keeps the first round's sliding before locking: the clips' own.
  std::vector<double> sliding_before(out.motions.size(), 0.0);
  for (int round = 0; round < 2; ++round) {
    SeparateBodies(tracks.body, out.library.character, out.motions, out.post);
    for (uint32_t c = 0; c < out.motions.size(); ++c) {
      if (Status s =
              LockFeet(out.library.character, out.motions[c], options.lock_feet, out.post[c]);
          !s.ok())
        return s.error();
      if (round == 0) sliding_before[c] = out.post[c].sliding_before_cm;
    }
  }
  for (uint32_t c = 0; c < out.motions.size(); ++c)
    out.post[c].sliding_before_cm = sliding_before[c];
  out.seconds_post = Seconds(t0);
  t0 = Clock::now();
  out.bodies = ComputeSceneBodies(tracks.body, out.library.character, out.motions);
  out.ball =
      ComputeBallTrack(problem, grammar, evaluator, best, out.bodies, out.library.frame_time);
  std::vector<uint32_t> defend_until;
  for (uint32_t c = 0; c < best.characters.size(); ++c)
    defend_until.push_back(evaluator.DefendUntil(best.characters[c], c));
  out.measures = MeasureScene(problem, out.bodies, out.motions, out.post, out.ball,
                              out.library.character, defend_until);
  out.seconds_ball = Seconds(t0);
  return out;
}

}  // namespace mogra
