// Synthesis end to end on the curated basketball library (scripts/build-library.sh over the
// sample corpus): every output scene parses under the grammar, every player's X contains X̂, a
// synthesised pass is synchronised, the outputs are written, and a restart from them works.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <glm/geometric.hpp>

#include "grammars/earley.h"
#include "grammars/mg_reader.h"
#include "synth/contact_sheet.h"
#include "synth/diagram.h"
#include "synth/role_matching.h"
#include "synth/synthesis.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
const std::string kSource = MOGRA_SOURCE_DIR;

class Synthesis : public test::CuratedLibraryTest {
 protected:
  void SetUp() override {
    CuratedLibraryTest::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    auto grammar = LoadGrammar(kSource + "/grammars/basketball.mg");
    ASSERT_TRUE(grammar.ok()) << grammar.error().message;
    grammar_ = std::make_unique<Grammar>(std::move(grammar.value()));
  }
  // until_plausible: stop at the first plausible scene, as `mogra synth --until-plausible`
  // (positions within 0.3 m, synchs within 2 frames, every player acting to the end, …).
  Result<SynthesisOutcome> Run(const std::string& diagram_name, uint64_t seed,
                               const std::string& from = {}, bool until_plausible = false) {
    auto diagram = ReadDiagram(kSource + "/examples/diagrams/" + diagram_name);
    if (!diagram.ok()) return diagram.error();
    auto problem = CompileDiagram(diagram.value(), *grammar_);
    if (!problem.ok()) return problem.error();
    auto library = Library::Open(db());
    if (!library.ok()) return library.error();
    SynthesisRunOptions options;
    options.sampler.seed = seed;
    options.sampler.chains = 2;
    options.sampler.outer_iterations = 3000;  // fixed work, no time limit: deterministic
    options.sampler.time_limit_s = 0;
    if (until_plausible) {
      options.sampler.plausible_position_m = 0.3;
      options.sampler.plausible_synch_frames = 2.0;
    }
    options.library.character_take = "06_14";
    options.from_directory = from;
    auto outcome = RunSynthesis(library.value(), *grammar_, problem.value(), options);
    if (outcome.ok()) outcome->diagram_marks = DiagramMarks(diagram.value());
    return outcome;
  }
  std::unique_ptr<Grammar> grammar_;
};

TEST_F(Synthesis, PassAndShootParsesContainsTheRolesAndSynchronisesThePass) {
  auto outcome = Run("pass_and_shoot.json", 1);
  ASSERT_TRUE(outcome.ok()) << outcome.error().message;
  EarleyParser parser(*grammar_);
  const Scene& scene = outcome->result.best;
  ASSERT_EQ(scene.characters.size(), outcome->problem.characters.size());
  for (uint32_t c = 0; c < scene.characters.size(); ++c) {
    const CharacterState& s = scene.characters[c];
    const CharacterProblem& p = outcome->problem.characters[c];
    EXPECT_TRUE(parser.Recognize(s.actions, grammar_->find_symbol(p.start_symbol)))
        << p.id << ": " << JoinActions(*grammar_, s.actions);  // g_parse = 1
    std::vector<int32_t> match;
    EXPECT_EQ(MatchRole(*grammar_, s.actions, p.role, match), p.role.size()) << p.id;  // X ⊇ X̂
    // The motion: the sampler's frames, then the settle to the scene's end.
    EXPECT_EQ(outcome->motions[c].frame_count(), s.total_frames + outcome->settles[c].frames);
    EXPECT_EQ(outcome->motions[c].frame_count(), outcome->scene_frames);
  }
  // The pass: the receiver's catch within 2 frames of the release plus the flight time.
  size_t passes = 0;
  for (size_t k = 0; k < outcome->problem.synchs.size(); ++k) {
    if (!outcome->problem.synchs[k].flight_time) continue;
    ++passes;
    EXPECT_LE(outcome->errors_before_post.synch_frames[k], 2.0) << "synch " << k;
  }
  EXPECT_EQ(passes, 1u);
  EXPECT_EQ(outcome->errors_before_post.missing_role_symbols, 0u);
  EXPECT_LT(outcome->result.final_terms.total(), outcome->result.initial.total());
  // Post-processing puts every root target in place and does not make the feet slide more.
  for (const PostProcessReport& post : outcome->post) {
    EXPECT_LT(post.max_target_error_after_m, 1e-3);
    EXPECT_LE(post.sliding_after_cm, post.sliding_before_cm + 1e-9);
  }
  // The ball has a position at every frame, and one flight per pass and shot.
  EXPECT_EQ(outcome->ball.flights.size(), 2u);
  EXPECT_EQ(outcome->ball.position.size(), outcome->scene_frames);
}

// Every player acts until the scene's end: every motion is the scene's length, and none ends
// in a held pose (no run of frozen frames at its end; a shooter settles into an idle clip). A
// plausible scene has every player whom the grammar lets go on ending within 2 frames; Give and
// Go seed 1 reaches none in 3,000 iterations (its best scene ends D1 3 frames early, and the
// settle covers them), Pass and Shoot must.
TEST_F(Synthesis, NoPlayerFreezesBeforeTheEnd) {
  for (const char* diagram : {"pass_and_shoot.json", "give_and_go.json"}) {
    auto outcome = Run(diagram, 1, {}, true);
    ASSERT_TRUE(outcome.ok()) << outcome.error().message;
    const bool plausible = outcome->result.plausible_seconds >= 0.0;
    if (std::string(diagram) == "pass_and_shoot.json") {
      EXPECT_TRUE(plausible);
    }
    const SceneBodies& bodies = outcome->bodies;
    ASSERT_EQ(bodies.frames, outcome->scene_frames);
    for (uint32_t c = 0; c < outcome->motions.size(); ++c) {
      const std::string& id = outcome->problem.characters[c].id;
      EXPECT_EQ(outcome->motions[c].frame_count(), outcome->scene_frames) << diagram << " " << id;
      // The last frames move: a held pose would move by nothing at all.
      uint32_t still_at_end = 0;
      for (uint32_t f = bodies.frames - 1; f > 0; --f) {
        float moved = 0.0f;
        for (uint32_t i = 0; i < bodies.points; ++i)
          moved = std::max(moved, glm::length(bodies.at(c, f)[i] - bodies.at(c, f - 1)[i]));
        if (moved >= kFrozenMetres) break;
        ++still_at_end;
      }
      EXPECT_LE(still_at_end, 1u) << diagram << " " << id;
      EXPECT_LE(outcome->measures.players[c].frozen_fraction, 0.02) << diagram << " " << id;
      // A player the grammar lets go on ends within the tolerance; a settle says why.
      const PlayerSettle& settle = outcome->settles[c];
      if (outcome->result.best.characters[c].can_continue) {
        if (plausible) {
          EXPECT_LE(settle.frames, kTailToleranceFrames) << diagram << " " << id;
        }
      } else {
        EXPECT_NE(settle.reason.find("allows no action after"), std::string::npos) << id;
      }
    }
  }
}

// The ball leaves from and arrives at a hand (its centre within 15 cm of the palm at every
// release and catch), a shot reaches the rim, a dribble bounces it on the floor, and it never
// passes through a body.
TEST_F(Synthesis, TheBallIsPlayed) {
  auto outcome = Run("double_team.json", 2);
  ASSERT_TRUE(outcome.ok()) << outcome.error().message;
  const BallTrack& ball = outcome->ball;
  uint32_t releases = 0, catches = 0, bounces = 0;
  for (const BallEvent& e : ball.events) {
    if (e.kind == "release" || e.kind == "catch") {
      EXPECT_GE(e.hand_distance_m, 0.0) << e.kind << " at " << e.frame;
      EXPECT_LE(e.hand_distance_m, 0.15) << e.kind << " of " << e.player << " at " << e.frame;
      releases += e.kind == "release";
      catches += e.kind == "catch";
    }
    if (e.kind == "bounce") {
      ++bounces;
      EXPECT_LE(ball.position[e.frame].y, kBallRadius + 0.15f) << "bounce at " << e.frame;
    }
    if (e.kind == "rim" && e.frame < ball.position.size()) {
      const glm::vec3 rim(outcome->problem.rim.x, kRimHeight, outcome->problem.rim.y);
      EXPECT_LT(glm::length(ball.position[e.frame] - rim), 0.05f);
    }
  }
  EXPECT_GE(releases, 2u);  // the pass, the shot (and the dribble's)
  EXPECT_GE(catches, 1u);
  EXPECT_GE(bounces, 2u) << "A1 dribbles to the corner";
  // The floor: some frame of the dribble has the ball on it.
  float lowest = 1e9f;
  for (const glm::vec3& p : ball.position) lowest = std::min(lowest, p.y);
  EXPECT_LT(lowest, kBallRadius + 0.02f);
  EXPECT_LE(ball.max_hand_distance_m, 0.15);
  // Never inside a body it does not touch: held, dribbled or in flight.
  EXPECT_LE(ball.max_body_penetration_m, 0.001) << ball.penetration_where;
}

// A defender who marks an attacker and has no other instruction stays between it and the rim,
// facing it: Pass and Shoot's D1 guards A1, who holds the ball and passes.
TEST_F(Synthesis, TheDefenderStaysBetweenItsMarkAndTheRim) {
  auto outcome = Run("pass_and_shoot.json", 1);
  ASSERT_TRUE(outcome.ok()) << outcome.error().message;
  const SynthesisProblem& problem = outcome->problem;
  uint32_t d1 = 0;
  while (d1 < problem.characters.size() && problem.characters[d1].id != "D1") ++d1;
  ASSERT_LT(d1, problem.characters.size());
  const uint32_t a1 = problem.characters[d1].marks;
  ASSERT_NE(a1, kNoCharacter);
  const SceneBodies& bodies = outcome->bodies;
  uint32_t between = 0;
  for (uint32_t f = 0; f < bodies.frames; ++f) {
    const glm::vec2 d = bodies.pelvis(d1, f), a = bodies.pelvis(a1, f), rim = problem.rim;
    // On the rim's side of the mark, within 0.6 m of the segment from the mark to the rim.
    const glm::vec2 axis = glm::normalize(rim - a);
    const float along = glm::dot(d - a, axis);
    const float off = std::abs(axis.x * (d - a).y - axis.y * (d - a).x);
    between += along > 0.3f && along < 2.5f && off < 0.6f;
  }
  EXPECT_GE(between, bodies.frames * 9 / 10) << between << " of " << bodies.frames;
  EXPECT_GE(outcome->measures.players[d1].coverage, 0.9);
}

TEST_F(Synthesis, SameSeedSameScene) {
  auto a = Run("backdoor.json", 3), b = Run("backdoor.json", 3);
  ASSERT_TRUE(a.ok() && b.ok());
  for (size_t c = 0; c < a->result.best.characters.size(); ++c) {
    EXPECT_EQ(a->result.best.characters[c].actions, b->result.best.characters[c].actions);
    EXPECT_EQ(a->result.best.characters[c].clips, b->result.best.characters[c].clips);
  }
  EXPECT_DOUBLE_EQ(a->result.final_terms.total(), b->result.final_terms.total());
}

TEST_F(Synthesis, WritesEveryOutputAndRestartsFromThem) {
  auto outcome = Run("screen.json", 2);
  ASSERT_TRUE(outcome.ok()) << outcome.error().message;
  const fs::path out = dir() / "screen";
  ASSERT_TRUE(WriteSynthesis(out.string(), *grammar_, outcome.value()).ok());
  for (const char* name :
       {"scene.glb", "report.json", "court.svg", "state.json", "A1.bvh", "D2.bvh"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
    EXPECT_GT(fs::file_size(out / name), 100u) << name;
  }
  // What the board serves from memory is what synth wrote, byte for byte, and nothing else.
  size_t files = 0;
  for (const std::string& name : SynthesisFileNames(outcome.value())) {
    auto bytes = SynthesisFileBytes(name, *grammar_, outcome.value());
    ASSERT_TRUE(bytes.ok()) << name << ": " << bytes.error().message;
    EXPECT_TRUE(bytes.value() == test::ReadTextFile(out / name)) << name;
    ++files;
  }
  EXPECT_EQ(files, static_cast<size_t>(
                       std::distance(fs::directory_iterator(out), fs::directory_iterator())));
  EXPECT_EQ(SynthesisFileBytes("contact_sheet.png", *grammar_, outcome.value()).error().code,
            ErrorCode::kNotFound);
  const std::string report = test::ReadTextFile(out / "report.json");
  for (const char* key :
       {"\"terms\"", "\"start\"", "\"end\"", "\"g_smooth\"", "\"position_m\"", "\"synch_frames\"",
        "\"foot_sliding_cm_per_contact_frame_after\"", "\"clip_substitution\"", "\"outer_loop\""}) {
    EXPECT_NE(report.find(key), std::string::npos) << key;
  }
  // Incremental update: restart from the written state; every player is restored and the restart
  // starts where the first run ended.
  auto again = Run("screen.json", 2, out.string());
  ASSERT_TRUE(again.ok()) << again.error().message;
  bool restored = false;
  for (const std::string& note : again->notes)
    restored |= note.find("5 of 5 player(s) restored") != std::string::npos;
  EXPECT_TRUE(restored);
  EXPECT_NEAR(again->result.initial.total(), outcome->result.final_terms.total(), 1e-6);
  // Written again over the first run: replaced as a whole, with nothing left beside it.
  ASSERT_TRUE(WriteSynthesis(out.string(), *grammar_, again.value()).ok());
  EXPECT_TRUE(fs::exists(out / "state.json"));
  for (const auto& entry : fs::directory_iterator(dir()))
    EXPECT_EQ(entry.path().filename().string().find(".screen."), std::string::npos) << entry.path();
  // The contact sheet `mogra synth --preview` writes beside the outputs is synth's own: a second
  // run into the same directory replaces it with the rest.
  ASSERT_TRUE(WriteContactSheet((out / kContactSheetFileName).string(), again.value(), {}).ok());
  ASSERT_TRUE(WriteSynthesis(out.string(), *grammar_, again.value()).ok());
  EXPECT_FALSE(fs::exists(out / kContactSheetFileName));
  // A directory holding anything else is refused before anything is written.
  test::WriteTextFile(out / "notes.txt", "mine");
  const Status refused = WriteSynthesis(out.string(), *grammar_, again.value());
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("holds 'notes.txt'"), std::string::npos)
      << refused.error().message;
  EXPECT_EQ(test::ReadTextFile(out / "notes.txt"), "mine");
}

}  // namespace
}  // namespace mogra
