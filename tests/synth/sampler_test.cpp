// The sampler targets P: on a tiny library whose scene space can be enumerated, a long chain's
// empirical distribution over scenes matches P(Z) ∝ exp(−E(Z)) (chi-squared, fixed seed), for
// clip substitutions alone, for subtree replacements alone, for production changes with clip
// substitutions, and for all three mixed, on a grammar with and without ε. Plus splicing and
// the energy terms on hand-checked cases.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <map>

#include "core/fk.h"
#include "grammars/mg_reader.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "synth/sampler.h"
#include "synth/scene_motion.h"
#include "tests/support/test_support.h"
#include "tests/synth/tiny_library.h"

namespace mogra {
namespace {

class TinySampler : public ::testing::Test {
 protected:
  void SetUp() override {
    tracks_ = ComputeClipTracks(library_).value();
    weights_.w_effort = 2.0f;  // total time matters, so every scene has its own energy
    weights_.position = 3.0f;
  }
  std::string Key(const Scene& scene) const {
    std::string key;
    for (const CharacterState& c : scene.characters) {
      for (uint32_t clip : c.clips) key += std::to_string(clip) + ",";
      key += "|";
    }
    return key;
  }
  // Every pair of one-character scenes (A's and D's), both of at most `max_length` actions.
  std::vector<Scene> EnumeratePairs(size_t max_length) {
    std::vector<Scene> singles, pairs;
    for (const Scene& s : Enumerate()) {
      if (s.characters[0].actions.size() <= max_length) singles.push_back(s);
    }
    for (const Scene& a : singles) {
      for (const Scene& d : singles) {
        Scene scene;
        scene.characters = {a.characters[0], d.characters[0]};
        pairs.push_back(scene);
      }
    }
    return pairs;
  }
  // Every scene: X ∈ {a, a b, a b b}, with every clip choice.
  std::vector<Scene> Enumerate() {
    std::vector<Scene> scenes;
    EarleyParser parser(grammar_);
    for (const char* text : {"a", "a b", "a b b"}) {
      std::vector<std::string> words;
      for (const char* p = text; *p; ++p) {
        if (*p != ' ') words.emplace_back(1, *p);
      }
      std::vector<SymbolId> ids = ActionIds(grammar_, words);
      ParseResult parsed = ParseWithTree(parser, ids);
      EXPECT_TRUE(parsed.valid);
      std::vector<std::vector<uint32_t>> choices{{}};
      for (SymbolId s : ids) {
        std::vector<std::vector<uint32_t>> next;
        for (const auto& prefix : choices) {
          for (uint32_t clip : library_.clips_of_symbol[s]) {
            next.push_back(prefix);
            next.back().push_back(clip);
          }
        }
        choices = std::move(next);
      }
      for (const auto& clips : choices) {
        Scene scene;
        CharacterState state;
        state.tree = parsed.tree;
        state.actions = ids;
        state.clips = clips;
        scene.characters.push_back(state);
        scenes.push_back(scene);
      }
    }
    return scenes;
  }
  // Runs `steps` steps from the first scene of `space` and returns the chi-squared statistic of
  // the visit counts against exp(-E)/Z over `space` (the scenes the moves can reach). Consecutive
  // states of a chain are correlated, which inflates the statistic, so only every kThin-th state
  // is counted.
  // `step(chain, i)` makes step i.
  using Step = std::function<void(Chain&, uint64_t)>;
  double ChiSquared(const std::vector<Scene>& space, const Step& step, uint64_t steps,
                    uint64_t seed, const TransitionIndex* index = nullptr) {
    SamplerOptions options;
    options.length_slack = 3;
    options.max_actions = max_actions_;
    options.candidates = 1;  // N smaller than the pool, so that α matters
    Chain chain(problem_, grammar_, library_, tracks_, index, weights_, options, seed, 1.0);
    std::map<std::string, double> probability;
    double z = 0.0;
    for (const Scene& scene : space) {
      chain.Reset(scene);
      probability[Key(scene)] = std::exp(-chain.energy());
      z += probability[Key(scene)];
    }
    for (auto& [key, p] : probability) p /= z;
    chain.Reset(space.front());
    std::map<std::string, uint64_t> visits;
    constexpr uint64_t kThin = 8;
    for (uint64_t i = 0; i < steps * kThin; ++i) {
      step(chain, i);
      if (i % kThin == kThin - 1) ++visits[Key(chain.scene())];
    }
    double chi2 = 0.0;
    for (const auto& [key, p] : probability) {
      const double expected = p * steps;
      const double observed = static_cast<double>(visits[key]);
      chi2 += (observed - expected) * (observed - expected) / expected;
    }
    for (const auto& [key, count] : visits)
      EXPECT_TRUE(probability.count(key)) << "visited an unknown scene " << key;
    return chi2;
  }

  static void ClipSteps(Chain& chain, uint64_t) { chain.ClipStep(); }
  static void SubtreeSteps(Chain& chain, uint64_t) { chain.SubtreeStep(); }
  static void ClipAndSubtreeSteps(Chain& chain, uint64_t i) {
    i % 2 == 0 ? chain.ClipStep() : chain.SubtreeStep();
  }
  static void ClipAndProductionSteps(Chain& chain, uint64_t i) {
    i % 2 == 0 ? chain.ClipStep() : chain.ProductionStep();
  }
  static void AllSteps(Chain& chain, uint64_t i) {
    if (i % 3 == 0) chain.ClipStep();
    if (i % 3 == 1) chain.SubtreeStep();
    if (i % 3 == 2) chain.ProductionStep();
  }

  Grammar grammar_ = test::TinyGrammar();
  uint32_t max_actions_ = 8;
  ClipLibrary library_ = test::TinyLibrary(grammar_);
  ClipTracks tracks_;
  SynthesisWeights weights_;
  SynthesisProblem problem_ = test::TinyProblem();
};

TEST_F(TinySampler, SplicingContinuesWhereTheLastClipEnded) {
  SceneEvaluator evaluator(problem_, grammar_, library_, tracks_, nullptr, weights_);
  Scene scene = Enumerate()[2];  // "a b", clips 0 and 2
  ASSERT_EQ(scene.characters[0].clips, (std::vector<uint32_t>{0, 2}));
  evaluator.Instantiate(scene, 0);
  const CharacterState& s = scene.characters[0];
  EXPECT_EQ(s.start_frame, (std::vector<uint32_t>{0, 10}));
  EXPECT_EQ(s.total_frames, 18u);
  // Clip 0 covers 10 frames at 2 cm/frame: the next clip starts 20 cm ahead (its extrapolated
  // end), and clip 2 adds 8 × 3 cm.
  EXPECT_NEAR(evaluator.PositionAt(s, 0, 10).y, 0.20f, 1e-5f);
  EXPECT_NEAR(evaluator.PositionAt(s, 0, 18).y, 0.44f, 1e-5f);
  EXPECT_NEAR(evaluator.PositionAt(s, 0, 500).y, 0.44f, 1e-5f);  // stands where it ended
  EXPECT_EQ(s.lcs, 1u);
}

TEST_F(TinySampler, EnergyTermsOnAKnownScene) {
  SceneEvaluator evaluator(problem_, grammar_, library_, tracks_, nullptr, weights_);
  Scene scene = Enumerate()[0];  // "a" with clip 0: ends 0.20 m ahead, 10 frames
  evaluator.Instantiate(scene, 0);
  EnergyTerms terms = evaluator.Evaluate(scene);
  EXPECT_NEAR(terms.rules, 3.0 * 0.30, 1e-5);  // 0.30 m from the point, c = 3
  EXPECT_NEAR(terms.effort, (10.0 / 30.0) / 2.0, 1e-6);
  EXPECT_EQ(terms.user, 0.0);
  EXPECT_EQ(terms.collision, 0.0);
  ConstraintErrors errors = evaluator.Errors(scene);
  ASSERT_EQ(errors.position_m.size(), 1u);
  EXPECT_NEAR(errors.position_m[0], 0.30, 1e-5);
}

TEST_F(TinySampler, ClipSubstitutionTargetsP) {
  // X fixed to "a b b": 2 × 3 × 3 = 18 scenes reachable by clip substitution alone.
  std::vector<Scene> all = Enumerate(), fixed;
  for (const Scene& s : all) {
    if (s.characters[0].actions.size() == 3) fixed.push_back(s);
  }
  ASSERT_EQ(fixed.size(), 18u);
  const double chi2 = ChiSquared(fixed, ClipSteps, 200000, 17);
  EXPECT_LT(chi2, 40.8) << "17 degrees of freedom, p = 0.001";
}

TEST_F(TinySampler, SubtreeReplacementTargetsP) {
  std::vector<Scene> all = Enumerate();
  ASSERT_EQ(all.size(), 2u + 6u + 18u);
  const double chi2 = ChiSquared(all, SubtreeSteps, 150000, 23);
  EXPECT_LT(chi2, 52.6) << "25 degrees of freedom, p = 0.001";
}

TEST_F(TinySampler, MixedMovesTargetP) {
  const double chi2 = ChiSquared(Enumerate(), ClipAndSubtreeSteps, 150000, 29);
  EXPECT_LT(chi2, 52.6) << "25 degrees of freedom, p = 0.001";
}

// Q_P changes S -> a B into S -> a (and back, deriving B afresh) and B -> b into B -> b b while
// the shared children keep their clips; with Q_I, which changes the kept clips, it is ergodic.
TEST_F(TinySampler, ProductionChangeTargetsP) {
  const double chi2 = ChiSquared(Enumerate(), ClipAndProductionSteps, 150000, 41);
  EXPECT_LT(chi2, 52.6) << "25 degrees of freedom, p = 0.001";
}

TEST_F(TinySampler, AllThreeMovesTargetP) {
  const double chi2 = ChiSquared(Enumerate(), AllSteps, 150000, 43);
  EXPECT_LT(chi2, 52.6) << "25 degrees of freedom, p = 0.001";
}

// A right-recursive grammar with ε: T -> b T | ε. Q_P turns T -> ε into T -> b T (a fresh b and
// a fresh T of any length the bounds allow) and back (dropping a whole tail, whose reverse
// probability is its derivation's), and max_actions cuts the space at three actions: the same
// 26 scenes as the tiny grammar, with different trees.
class EpsilonSampler : public TinySampler {
 protected:
  void SetUp() override {
    grammar_ = test::TinyGrammar("start S\nS -> a T\nT -> b T | ε\n");
    library_ = test::TinyLibrary(grammar_);
    max_actions_ = 3;
    TinySampler::SetUp();
  }
};

TEST_F(EpsilonSampler, ProductionChangeTargetsP) {
  std::vector<Scene> all = Enumerate();
  ASSERT_EQ(all.size(), 26u);
  const double chi2 = ChiSquared(all, ClipAndProductionSteps, 150000, 47);
  EXPECT_LT(chi2, 52.6) << "25 degrees of freedom, p = 0.001";
}

TEST_F(EpsilonSampler, AllThreeMovesTargetP) {
  const double chi2 = ChiSquared(Enumerate(), AllSteps, 150000, 53);
  EXPECT_LT(chi2, 52.6) << "25 degrees of freedom, p = 0.001";
}

// With a transition index, Q_I draws from the index's candidates N with probability α: the
// proposal is not symmetric, and only the exact Hastings correction keeps P the target. The
// seam costs (g_smooth) now differ between clip pairs too.
TEST_F(TinySampler, IndexGuidedClipSubstitutionTargetsP) {
  const TransitionIndex index = test::RandomBoundaryIndex(library_, 3);
  weights_.w_smooth = 0.5f;
  SceneEvaluator evaluator(problem_, grammar_, library_, tracks_, &index, weights_);
  EXPECT_GT(evaluator.SeamCost(0, 2), 0.0);
  std::vector<Scene> all = Enumerate(), fixed;
  for (const Scene& s : all) {
    if (s.characters[0].actions.size() == 3) fixed.push_back(s);
  }
  EXPECT_LT(ChiSquared(fixed, ClipSteps, 200000, 31, &index), 40.8);
  EXPECT_LT(ChiSquared(all, ClipAndSubtreeSteps, 150000, 37, &index), 52.6);
}

// Two characters that read each other, with every term of −log P at work: a defender marking
// the attacker (g_defend, and its clips turn to face it: its splicing depends on the other's),
// a synch, collisions between their bodies, g_tail (their lengths differ), seams from an index.
// X ∈ {a, a b} each: 8 × 8 = 64 scenes; all three moves on both characters target P.
TEST_F(TinySampler, TwoPlayersWithEveryTermTargetP) {
  problem_ = test::TinyDuelProblem();
  problem_.characters[1].start_position = {0.25f, 0.15f};
  weights_.w_collision = 0.5f;
  weights_.collision_step = 1;
  weights_.tail = 3.0f;
  weights_.defend_position = 1.0f;
  weights_.defend_facing = 1.0f;
  max_actions_ = 2;
  const TransitionIndex index = test::RandomBoundaryIndex(library_, 3);
  weights_.w_smooth = 0.5f;
  const std::vector<Scene> space = EnumeratePairs(2);
  ASSERT_EQ(space.size(), 64u);
  // Every new term is non-zero somewhere in the space, and the energies differ.
  SceneEvaluator evaluator(problem_, grammar_, library_, tracks_, &index, weights_);
  double tail = 0, defend = 0, collision = 0;
  for (Scene scene : space) {
    evaluator.InstantiateAll(scene);
    const EnergyTerms t = evaluator.Evaluate(scene);
    tail += t.tail, defend += t.defend, collision += t.collision;
  }
  EXPECT_GT(tail, 0.0);
  EXPECT_GT(defend, 0.0);
  EXPECT_GT(collision, 0.0);
  const double chi2 = ChiSquared(space, AllSteps, 200000, 59, &index);
  EXPECT_LT(chi2, 103.4) << "63 degrees of freedom, p = 0.001";
}

// Incremental evaluation: after every accepted or rejected clip move, the chain's energy equals a
// full evaluation of its scene, with two characters that read each other (a marking defender,
// a synch, collisions) and seams from an index.
TEST_F(TinySampler, IncrementalEvaluationMatchesFullEvaluation) {
  problem_ = test::TinyDuelProblem();
  weights_.collision_step = 1;
  weights_.w_collision = 5.0f;  // cheap enough that the chain stays in colliding scenes often
  problem_.characters[1].start_position = {0.2f, 0.1f};  // close: their bodies touch
  SamplerOptions options;
  options.max_actions = 8;
  Chain chain(problem_, grammar_, library_, tracks_, nullptr, weights_, options, 41, 1.0);
  Scene start;
  start.characters = {Enumerate()[25].characters[0], Enumerate()[10].characters[0]};
  chain.Reset(start);
  SceneEvaluator reference(problem_, grammar_, library_, tracks_, nullptr, weights_);
  uint32_t accepted = 0, colliding = 0, defending = 0;
  for (int step = 0; step < 3000; ++step) {
    if (step % 7 == 0) {
      accepted += chain.SubtreeStep();
    } else if (step % 7 == 3) {
      accepted += chain.ProductionStep();
    } else {
      accepted += chain.ClipStep();
    }
    Scene copy = chain.scene();
    reference.InstantiateAll(copy);
    const EnergyTerms terms = reference.Evaluate(copy);
    ASSERT_NEAR(chain.energy(), terms.total(), 1e-6) << "step " << step;
    colliding += terms.collision > 0.0;
    defending += terms.defend > 0.0;
  }
  EXPECT_GT(accepted, 100u);
  // The terms that read two characters were there to get wrong.
  EXPECT_GT(colliding, 100u);
  EXPECT_GT(defending, 100u);
}

TEST_F(TinySampler, SynthesizeIsDeterministicAndImproves) {
  SamplerOptions options;
  options.outer_iterations = 60;
  options.inner_iterations = 10;
  options.max_actions = 8;
  options.seed = 5;
  for (uint32_t chains : {1u, 3u}) {
    options.chains = chains;
    auto a = Synthesize(problem_, grammar_, library_, tracks_, nullptr, weights_, options);
    auto b = Synthesize(problem_, grammar_, library_, tracks_, nullptr, weights_, options);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(Key(a->best), Key(b->best));
    EXPECT_LE(a->final_terms.total(), a->initial.total() + 1e-9);
    EXPECT_EQ(a->chains.size(), chains);
    EXPECT_EQ(a->iterations, 60u);
  }
}

// An incremental update: InitialScene leaves the supplied characters empty and instantiates the
// others (a defender marking a supplied one too); the caller fills them and instantiates again.
TEST_F(TinySampler, InitialSceneLeavesSuppliedCharactersToTheCaller) {
  problem_ = test::TinyDuelProblem();
  SamplerOptions options;
  options.max_actions = 8;
  SceneEvaluator evaluator(problem_, grammar_, library_, tracks_, nullptr, weights_);
  auto full = InitialScene(problem_, grammar_, library_, evaluator, options);
  ASSERT_TRUE(full.ok()) << full.error().message;
  for (uint32_t supplied : {0u, 1u}) {
    const uint32_t other = 1 - supplied;
    const std::vector<uint32_t> list{supplied};
    auto scene = InitialScene(problem_, grammar_, library_, evaluator, options, list);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    ASSERT_EQ(scene->characters.size(), 2u);
    EXPECT_TRUE(scene->characters[supplied].clips.empty());
    const CharacterState& s = scene->characters[other];
    ASSERT_FALSE(s.clips.empty());
    EXPECT_EQ(s.placement.size(), s.clips.size());
    EXPECT_GT(s.total_frames, 0u);
    scene->characters[supplied] = full->characters[supplied];
    evaluator.InstantiateAll(scene.value());
    EXPECT_TRUE(std::isfinite(evaluator.Evaluate(scene.value()).total()));
  }
}

// A cancel flag already set stops the run before its first iteration; the result is the best
// scene so far (the initial one), marked cancelled.
TEST_F(TinySampler, CancelStopsTheRunWithTheBestSceneSoFar) {
  SamplerOptions options;
  options.outer_iterations = 60;
  options.max_actions = 8;
  std::atomic<bool> cancel{true};
  options.cancel = &cancel;
  uint32_t reports = 0;
  options.progress = [&reports](const SamplerProgress&) { ++reports; };
  auto result = Synthesize(problem_, grammar_, library_, tracks_, nullptr, weights_, options);
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_TRUE(result->cancelled);
  EXPECT_EQ(result->iterations, 0u);
  EXPECT_EQ(reports, 0u);
  EXPECT_FALSE(result->best.characters.empty());
  cancel = false;
  auto whole = Synthesize(problem_, grammar_, library_, tracks_, nullptr, weights_, options);
  ASSERT_TRUE(whole.ok());
  EXPECT_FALSE(whole->cancelled);
  EXPECT_EQ(whole->iterations, 60u);
  EXPECT_EQ(reports, 60u);
}

// With plausibility thresholds the result is the first plausible scene a chain reaches, even
// when a lower energy misses a target: here effort outweighs position, so the short a clip (its
// end 0.27 m or more from the target) has the lowest energy, while only the long one (≈ 0.1 m
// off once stride-warped) is within 0.15 m.
TEST_F(TinySampler, ThresholdsReturnAPlausibleSceneOverALowerEnergyOne) {
  weights_.w_effort = 0.08f;  // effort = seconds / w_effort: the 4 frames more cost 1.7
  weights_.position = 1.0f;   // and 0.2 m closer gains 0.2
  SceneEvaluator evaluator(problem_, grammar_, library_, tracks_, nullptr, weights_);
  SamplerOptions options;
  options.outer_iterations = 400;
  options.inner_iterations = 10;
  options.max_actions = 8;
  options.seed = 3;
  options.chains = 4;  // the hottest (T = 0.82) visits the long clip often
  auto lowest = Synthesize(problem_, grammar_, library_, tracks_, nullptr, weights_, options);
  ASSERT_TRUE(lowest.ok());
  Scene best = lowest->best;
  evaluator.Instantiate(best, 0);
  const double lowest_error = evaluator.Errors(best).position_m[0];
  EXPECT_GT(lowest_error, 0.15) << "the lowest energy should miss the target here";
  EXPECT_LT(lowest->plausible_seconds, 0.0);  // no thresholds: none checked
  options.plausible_position_m = 0.15;
  options.plausible_synch_frames = 2.0;
  auto plausible = Synthesize(problem_, grammar_, library_, tracks_, nullptr, weights_, options);
  ASSERT_TRUE(plausible.ok());
  EXPECT_GE(plausible->plausible_seconds, 0.0);
  EXPECT_LT(plausible->iterations, options.outer_iterations);  // it stopped there
  Scene chosen = plausible->best;
  evaluator.Instantiate(chosen, 0);
  EXPECT_LE(evaluator.Errors(chosen).position_m[0], 0.15);
  EXPECT_GT(plausible->final_terms.total(), lowest->final_terms.total());
}

TEST_F(TinySampler, SplicedMotionFollowsThePlacedRootPath) {
  SceneEvaluator evaluator(problem_, grammar_, library_, tracks_, nullptr, weights_);
  Scene scene = Enumerate()[25];  // "a b b" with clips 1, 4, 4
  CharacterState& s = scene.characters[0];
  s.clips = {1, 4, 4};
  problem_.characters[0].start_position = {2.0f, -1.0f};
  problem_.characters[0].start_heading = 1.2f;  // the whole path turns
  evaluator.Instantiate(scene, 0);
  SpliceOptions options;
  options.blend_frames = 0;
  Motion motion = SpliceCharacter(library_, s, options);
  ASSERT_EQ(motion.frame_count(), s.total_frames);
  std::vector<glm::vec3> positions(library_.character.joint_count());
  std::vector<glm::quat> rotations(library_.character.joint_count());
  for (uint32_t f = 0; f < motion.frame_count(); ++f) {
    ComputeGlobalPose(library_.character, motion.frame(f), positions, rotations);
    const glm::vec2 expected = evaluator.PositionAt(s, 0, f);
    EXPECT_NEAR(positions[0].x, expected.x, 1e-4f) << f;
    EXPECT_NEAR(positions[0].z, expected.y, 1e-4f) << f;
    EXPECT_NEAR(positions[0].y, 0.9f, 1e-4f);
  }
}

// Stride warping scales the ground travel of the clips towards a path end so that they cover
// its distance, by at most ±stride_warp, and never changes timing.
TEST_F(TinySampler, StrideWarpCoversTheDistanceLeftWithinItsBound) {
  weights_.steer_degrees = 0.0f;
  // Clip 1: 14 frames at 5 cm/frame, so its extrapolated end lies 0.70 m ahead.
  const std::pair<float, float> cases[] = {
      {0.63f, 0.63f},          // 0.9x: within 15 %, hit exactly
      {1.40f, 0.70f * 1.15f},  // 2x wanted: clamped at +15 %
      {0.20f, 0.70f * 0.85f},  // clamped at -15 %
  };
  for (const auto& [target, reached] : cases) {
    problem_.characters[0].constraints[0].point = {0.0f, target};
    SceneEvaluator evaluator(problem_, grammar_, library_, tracks_, nullptr, weights_);
    Scene scene = Enumerate()[1];  // "a" with clip 1
    ASSERT_EQ(scene.characters[0].clips, (std::vector<uint32_t>{1}));
    evaluator.Instantiate(scene, 0);
    const CharacterState& s = scene.characters[0];
    EXPECT_EQ(s.total_frames, 14u);
    EXPECT_NEAR(evaluator.PositionAt(s, 0, 14).y, reached, 1e-5f) << target;
    EXPECT_NEAR(evaluator.PositionAt(s, 0, 0).y, 0.0f, 1e-6f);  // the start does not move
    EXPECT_NEAR(evaluator.Evaluate(scene).rules, 3.0 * std::abs(target - reached), 1e-4);
  }
  weights_.stride_warp = 0.0f;  // off: rigid placement
  SceneEvaluator rigid(problem_, grammar_, library_, tracks_, nullptr, weights_);
  Scene scene = Enumerate()[1];
  rigid.Instantiate(scene, 0);
  EXPECT_NEAR(rigid.PositionAt(scene.characters[0], 0, 14).y, 0.70f, 1e-5f);
}

// Trimmed variants of waiting clips: prefixes that share the full clip's poses and clip id.
TEST_F(TinySampler, TrimmedVariantsArePrefixesOfTheirClip) {
  ClipLibraryOptions options;
  options.trim_symbols = {"b"};
  options.trim_min_frames = 4;
  options.trim_step_frames = 2;
  library_.clips[3].events.push_back({"catch", 5});  // a clip with an event is never trimmed
  const size_t before = library_.clips.size();
  AddTrimmedVariants(options, library_);
  // b clips: 8 frames -> 4, 6; 12 frames (with an event) -> none; 6 frames -> 4.
  ASSERT_EQ(library_.clips.size(), before + 3);
  EXPECT_EQ(library_.clips_of_symbol[grammar_.find_symbol("b")].size(), 6u);
  const uint32_t expected_frames[] = {4, 6, 4};
  const int32_t expected_parent[] = {2, 2, 4};
  for (size_t i = 0; i < 3; ++i) {
    const LibraryClip& v = library_.clips[before + i];
    const LibraryClip& full = library_.clips[static_cast<size_t>(expected_parent[i])];
    EXPECT_EQ(v.frames, expected_frames[i]);
    EXPECT_EQ(v.trimmed_from, expected_parent[i]);
    EXPECT_EQ(v.clip_id, full.clip_id);
    EXPECT_EQ(v.pose_offset, full.pose_offset);
  }
  ASSERT_FALSE(library_.notes.empty());
  EXPECT_NE(library_.notes.back().find("trimmed variants"), std::string::npos);
  // A variant plays the first frames of its clip: same root track, ending sooner.
  ClipTracks tracks = ComputeClipTracks(library_).value();
  const uint32_t variant = static_cast<uint32_t>(before);
  for (uint32_t f = 0; f < library_.clips[variant].frames; ++f) {
    EXPECT_EQ(tracks.position[tracks.offset[variant] + f], tracks.position[tracks.offset[2] + f]);
  }
}

TEST(SplineDisplacement, HitsEveryKnotAndHoldsOutside) {
  std::vector<std::pair<uint32_t, glm::vec2>> knots = {
      {5, {1.0f, 0.0f}}, {20, {0.0f, 2.0f}}, {40, {-1.0f, 1.0f}}};
  std::vector<glm::vec2> d = SplineDisplacement(60, knots);
  for (const auto& [frame, value] : knots) {
    EXPECT_NEAR(d[frame].x, value.x, 1e-5f);
    EXPECT_NEAR(d[frame].y, value.y, 1e-5f);
  }
  EXPECT_EQ(d[0], d[5]);
  EXPECT_EQ(d[59], d[40]);
  // Smooth: no jump between neighbouring frames larger than the knots' slope allows.
  for (uint32_t f = 1; f < 60; ++f) EXPECT_LT(glm::length(d[f] - d[f - 1]), 0.2f) << f;
}

TEST_F(TinySampler, PostProcessHitsTheTargetsAndLocksSlidingFeet) {
  // Clips in which the hips glide 1 cm per frame (0.3 m/s, slow enough to count as standing)
  // while the legs stay straight: the feet slide along the ground the whole time.
  CharacterState s;
  s.clips = {3, 3, 3};
  s.actions = {grammar_.find_symbol("b"), grammar_.find_symbol("b"), grammar_.find_symbol("b")};
  Scene scene;
  scene.characters.push_back(s);
  SceneEvaluator evaluator(problem_, grammar_, library_, tracks_, nullptr, weights_);
  evaluator.Instantiate(scene, 0);
  Motion motion = SpliceCharacter(library_, scene.characters[0]);
  // Bend the knees a little (thigh forward, shin back), as a standing person does: the legs
  // then have a bend plane and room to reach.
  for (uint32_t f = 0; f < motion.frame_count(); ++f) {
    std::span<float> frame = motion.frame(f);
    for (uint32_t hip_x : {13u, 22u}) {
      frame[hip_x] = -15.0f;     // LeftUpLeg / RightUpLeg Xrotation
      frame[hip_x + 3] = 30.0f;  // LeftLeg / RightLeg Xrotation
    }
  }
  std::vector<RootTarget> targets = {{10, {0.3f, 0.8f}}, {30, {-0.2f, 1.5f}}};
  auto report = PostProcess(library_.character, motion, targets);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_GT(report->max_target_error_before_m, 0.1);
  EXPECT_LT(report->max_target_error_after_m, 1e-4);
  ASSERT_GT(report->contact_frames, 0u);
  EXPECT_LT(report->sliding_after_cm, 0.5 * report->sliding_before_cm);
}

}  // namespace
}  // namespace mogra
