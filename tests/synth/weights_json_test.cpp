// SynthesisWeights from JSON (synth/weights_json.h): overrides, refusals, round trip.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "grammars/mg_reader.h"
#include "synth/diagram.h"
#include "synth/synthesis.h"
#include "synth/weights_json.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

std::string ErrorOf(const nlohmann::json& document, SynthesisWeights& weights) {
  Status s = ApplySynthesisWeights(document, "w.json", weights);
  return s ? std::string() : s.error().message;
}

TEST(SynthesisWeightsJson, OverridesOnlyTheKeysGiven) {
  SynthesisWeights weights;
  const SynthesisWeights defaults;
  ASSERT_EQ(ErrorOf({{"position", 35}, {"collision_step", 3}, {"free_symbols", {"run", "idle"}}},
                    weights),
            "");
  EXPECT_EQ(weights.position, 35.0f);
  EXPECT_EQ(weights.collision_step, 3u);
  EXPECT_EQ(weights.free_symbols, (std::vector<std::string>{"run", "idle"}));
  EXPECT_EQ(weights.synch, defaults.synch);
  EXPECT_EQ(weights.stride_warp, defaults.stride_warp);
}

TEST(SynthesisWeightsJson, RefusesWhatCannotBeAWeightAndChangesNothing) {
  const std::pair<nlohmann::json, std::string> cases[] = {
      {{{"positoin", 1}}, "w.json: unknown weight 'positoin' (known: w_user,"},
      {{{"position", -1}}, "w.json: 'position' must be a number >= 0, found -1"},
      {{{"position", "10"}}, "w.json: 'position' must be a number >= 0, found \"10\""},
      {{{"w_user", 0}}, "w.json: 'w_user' must be a positive number, found 0"},
      {{{"ball_speed", 0}}, "w.json: 'ball_speed' must be a positive number, found 0"},
      {{{"stride_warp", 0.7}}, "w.json: 'stride_warp' must be a number from 0 to 0.5, found 0.7"},
      {{{"steer_degrees", 200}}, "w.json: 'steer_degrees' must be a number from 0 to 180"},
      {{{"collision_step", 0}}, "w.json: 'collision_step' must be an integer from 1 to 1000"},
      {{{"collision_step", 1.5}}, "w.json: 'collision_step' must be an integer from 1 to 1000"},
      {{{"free_symbols", "run"}}, "w.json: 'free_symbols' must be an array of terminal names"},
      {{{"free_symbols", {1}}}, "w.json: 'free_symbols' must be an array of terminal names"},
      {nlohmann::json::array({1}), "w.json: expected a JSON object of weights, found array"},
  };
  for (const auto& [document, message] : cases) {
    SynthesisWeights weights;
    // A valid key first: a refused file must not apply half of itself.
    nlohmann::json with_valid = document;
    if (with_valid.is_object()) with_valid["synch"] = 9;
    const std::string error = ErrorOf(with_valid, weights);
    EXPECT_NE(error.find(message), std::string::npos) << error;
    EXPECT_EQ(weights.synch, SynthesisWeights{}.synch) << message;
  }
}

TEST(SynthesisWeightsJson, RoundTripsThroughTheReportForm) {
  SynthesisWeights weights;
  weights.position = 12.5f;
  weights.free_symbols = {"walk"};
  weights.collision_step = 4;
  SynthesisWeights back;
  ASSERT_EQ(ErrorOf(SynthesisWeightsJson(weights), back), "");
  EXPECT_EQ(SynthesisWeightsJson(back), SynthesisWeightsJson(weights));
}

TEST(SynthesisWeightsJson, FileErrorsNameTheFileAndThePlace) {
  test::TempDir dir;
  const std::string path = (dir / "w.json").string();
  test::WriteTextFile(path, "{\"position\": 20,\n \"synch\": }\n");
  SynthesisWeights weights;
  Status s = ReadSynthesisWeights(path, weights);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find(path + ": not valid JSON"), std::string::npos);
  EXPECT_NE(s.error().message.find("line 2"), std::string::npos) << s.error().message;
  EXPECT_FALSE(ReadSynthesisWeights((dir / "missing.json").string(), weights));
  test::WriteTextFile(path, "{\"synch\": 3}");
  ASSERT_TRUE(ReadSynthesisWeights(path, weights));
  EXPECT_EQ(weights.synch, 3.0f);
}

}  // namespace
}  // namespace mogra

namespace mogra {
namespace {

// Every JSON reader of synth bounds nesting (core/json_nesting.h): 100,000 brackets crashed
// `mogra diagram check` (dump() of the value found recursed per level).
TEST(DeepJson, EveryReaderRefusesItWithItsPosition) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  SynthesisWeights weights;
  const Status w = ParseSynthesisWeights(deep, "w.json", weights);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().message.rfind("w.json:1:65: JSON nested deeper than 64 levels", 0), 0u)
      << w.error().message;
  const auto diagram = ParseDiagram(deep, "d.json");
  ASSERT_FALSE(diagram.ok());
  EXPECT_EQ(diagram.error().message.rfind("d.json:1:65: JSON nested deeper than 64 levels", 0), 0u)
      << diagram.error().message;
  // state.json of `synth --from`.
  test::TempDir dir;
  test::WriteTextFile(dir / "state.json", deep);
  std::vector<uint32_t> restored;
  auto grammar = LoadGrammar(std::string(MOGRA_SOURCE_DIR) + "/grammars/basketball.mg");
  ASSERT_TRUE(grammar.ok());
  const auto state = ReadSynthesisState(dir.path().string(), *grammar, ClipLibrary{},
                                        SynthesisProblem{}, restored);
  ASSERT_FALSE(state.ok());
  EXPECT_NE(state.error().message.find("state.json:1:65: JSON nested deeper than 64 levels"),
            std::string::npos)
      << state.error().message;
  // Within the bound the reader's own checks answer (and may quote the deep value).
  const std::string within = "{\"court\": {\"rim\": [0, 0]}, \"players\": " + std::string(60, '[') +
                             std::string(60, ']') + ", \"elements\": []}";
  const auto shallow = ParseDiagram(within, "d.json");
  ASSERT_FALSE(shallow.ok());
  EXPECT_NE(shallow.error().message.find("/players/0"), std::string::npos)
      << shallow.error().message;
}

}  // namespace
}  // namespace mogra
