// Synthesis end to end on the curated basketball library (scripts/build-library.sh over the
// sample corpus): every output scene parses under the grammar, every player's X contains X̂, a
// synthesised pass is synchronised, the outputs are written, and a restart from them works.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "grammars/earley.h"
#include "grammars/mg_reader.h"
#include "synth/diagram.h"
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
  Result<SynthesisOutcome> Run(const std::string& diagram_name, uint64_t seed,
                               const std::string& from = {}) {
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
    EXPECT_EQ(outcome->motions[c].frame_count(), s.total_frames);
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
  EXPECT_EQ(outcome->flights.size(), 2u);
  EXPECT_FALSE(outcome->ball.empty());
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
  for (const auto& entry : fs::directory_iterator(dir_->path()))
    EXPECT_EQ(entry.path().filename().string().find(".screen."), std::string::npos) << entry.path();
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
