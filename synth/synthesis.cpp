// RunSynthesis: library, index, sampler, post-processing, ball track.
#include "synth/synthesis.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "body/body_joints.h"
#include "core/fk.h"
#include "synth/index_store.h"

namespace mogra {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

constexpr float kGravity = 9.81f;
constexpr float kRimHeight = 3.05f;

// The right hand of every player at every frame (the ball rides there while held).
std::vector<std::vector<glm::vec3>> HandTracks(const Skeleton& skeleton,
                                               const std::vector<Motion>& motions) {
  std::vector<std::vector<glm::vec3>> hands(motions.size());
  auto body = FindBodyJoints(skeleton);
  if (!body.ok()) return hands;
  std::vector<glm::vec3> positions(skeleton.joint_count());
  std::vector<glm::quat> rotations(skeleton.joint_count());
  for (size_t p = 0; p < motions.size(); ++p) {
    for (uint32_t f = 0; f < motions[p].frame_count(); ++f) {
      ComputeGlobalPose(skeleton, motions[p].frame(f), positions, rotations);
      hands[p].push_back(positions[static_cast<uint32_t>(body->key.right_hand)]);
    }
  }
  return hands;
}

glm::vec3 HandAt(const std::vector<std::vector<glm::vec3>>& hands, uint32_t player,
                 uint32_t frame) {
  const std::vector<glm::vec3>& track = hands[player];
  if (track.empty()) return glm::vec3(0.0f, 1.0f, 0.0f);
  return track[std::min<size_t>(frame, track.size() - 1)];
}

// Ball: in the holder's hand, along a ballistic arc for each pass (release → catch) and shot
// (release → rim, flight at the pass speed), then dropping under the rim.
void BallTrack(const SynthesisProblem& problem, SceneEvaluator& evaluator, const Scene& scene,
               const std::vector<Motion>& motions, const Skeleton& skeleton, const Grammar& grammar,
               double frame_time, SynthesisOutcome& out) {
  const auto hands = HandTracks(skeleton, motions);
  uint32_t frames = 0;
  for (const Motion& m : motions) frames = std::max(frames, m.frame_count());
  struct Change {
    uint32_t release, arrive;
    uint32_t from, to;  // to = kNoCharacter: the rim
  };
  std::vector<Change> changes;
  for (const SynchConstraint& s : problem.synchs) {
    if (!s.flight_time) continue;
    const CharacterState& a = scene.characters[s.character_a];
    const CharacterState& b = scene.characters[s.character_b];
    const int32_t ia = s.role_index_a < a.role_match.size() ? a.role_match[s.role_index_a] : -1;
    const int32_t ib = s.role_index_b < b.role_match.size() ? b.role_match[s.role_index_b] : -1;
    if (ia < 0 || ib < 0) continue;
    const uint32_t release = evaluator.EventFrame(a, static_cast<uint32_t>(ia), s.event_a, true);
    const uint32_t arrive = evaluator.EventFrame(b, static_cast<uint32_t>(ib), s.event_b, false);
    changes.push_back({release, std::max(arrive, release + 1), s.character_a, s.character_b});
  }
  const SymbolId shoot = grammar.find_symbol("shoot"), layup = grammar.find_symbol("layup");
  for (uint32_t c = 0; c < scene.characters.size(); ++c) {
    const CharacterState& s = scene.characters[c];
    for (uint32_t a = 0; a < s.actions.size(); ++a) {
      if (s.actions[a] != shoot && s.actions[a] != layup) continue;
      const uint32_t release = evaluator.EventFrame(s, a, "release", true);
      const glm::vec3 from = HandAt(hands, c, release);
      const float distance = std::hypot(from.x - problem.rim.x, from.z - problem.rim.y);
      const uint32_t flight =
          std::max<uint32_t>(8, static_cast<uint32_t>(distance / 7.0f / frame_time));
      changes.push_back({release, release + flight, c, kNoCharacter});
    }
  }
  std::sort(changes.begin(), changes.end(),
            [](const Change& x, const Change& y) { return x.release < y.release; });
  uint32_t holder = kNoCharacter;
  for (uint32_t c = 0; c < problem.characters.size(); ++c) {
    if (problem.characters[c].has_ball) holder = c;
  }
  out.ball.assign(frames, glm::vec3(problem.rim.x, 0.12f, problem.rim.y));
  size_t next = 0;
  const glm::vec3 rim(problem.rim.x, kRimHeight, problem.rim.y);
  glm::vec3 resting = holder != kNoCharacter ? HandAt(hands, holder, 0) : rim;
  for (uint32_t f = 0; f < frames;) {
    if (next < changes.size() && f >= changes[next].release) {
      const Change& c = changes[next++];
      const glm::vec3 start = HandAt(hands, c.from, c.release);
      const glm::vec3 end = c.to == kNoCharacter ? rim : HandAt(hands, c.to, c.arrive);
      const float duration = (c.arrive - c.release) * static_cast<float>(frame_time);
      const float apex =
          kGravity * duration * duration / 8.0f;  // height above the chord at mid-flight
      for (uint32_t g = c.release; g < c.arrive && g < frames; ++g) {
        const float u = static_cast<float>(g - c.release) / (c.arrive - c.release);
        out.ball[g] = glm::mix(start, end, u) + glm::vec3(0.0f, 4.0f * apex * u * (1.0f - u), 0.0f);
      }
      out.flights.push_back({c.release, c.arrive, problem.characters[c.from].id,
                             c.to == kNoCharacter ? "rim" : problem.characters[c.to].id, start,
                             end});
      holder = c.to;
      resting = end;
      f = std::max(f, c.arrive);
      continue;
    }
    if (holder != kNoCharacter) {
      out.ball[f] = HandAt(hands, holder, f);
    } else {  // after a shot: drop from the rim to the floor, then rest
      resting.y = std::max(0.12f, resting.y - kGravity * static_cast<float>(frame_time) * 0.5f);
      out.ball[f] = resting;
    }
    ++f;
  }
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
  auto tracks = ComputeClipTracks(out.library);
  if (!tracks.ok()) return tracks.error();
  out.tracks = std::move(tracks.value());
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
    for (uint32_t c = 0; c < initial.characters.size(); ++c) evaluator.Instantiate(initial, c);
    out.notes.push_back("restarted from " +
                        (file ? options.from_directory : std::string("the previous state")) + ": " +
                        std::to_string(out.restored.size()) + " of " +
                        std::to_string(problem.characters.size()) + " player(s) restored");
    from = &initial;
  }
  auto result = Synthesize(problem, grammar, out.library, tracks, index, options.weights,
                           options.sampler, from);
  if (!result.ok()) return result.error();
  out.result = std::move(result.value());
  Scene& best = out.result.best;
  for (uint32_t c = 0; c < best.characters.size(); ++c) evaluator.Instantiate(best, c);
  out.errors_before_post = evaluator.Errors(best);
  auto t0 = Clock::now();
  for (uint32_t c = 0; c < best.characters.size(); ++c) {
    Motion motion = SpliceCharacter(out.library, best.characters[c]);
    auto post =
        PostProcess(out.library.character, motion,
                    RootTargets(problem, evaluator, out.library, best, c), options.lock_feet);
    if (!post.ok()) return post.error();
    out.post.push_back(post.value());
    out.motions.push_back(std::move(motion));
  }
  BallTrack(problem, evaluator, best, out.motions, out.library.character, grammar,
            out.library.frame_time, out);
  out.seconds_post = Seconds(t0);
  return out;
}

}  // namespace mogra
