#include "tests/synth/tiny_library.h"

#include <gtest/gtest.h>

#include <random>

#include "grammars/mg_reader.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "tests/support/test_support.h"

namespace mogra::test {

Grammar TinyGrammar(const char* text) {
  auto raw = ParseGrammar(text, "tiny.mg");
  EXPECT_TRUE(raw.ok()) << raw.error().message;
  auto grammar = Grammar::Build(raw.value());
  EXPECT_TRUE(grammar.ok()) << grammar.error().message;
  return std::move(grammar.value());
}

ClipLibrary TinyLibrary(const Grammar& grammar) {
  auto raw = ParseBvh(TinyBvh(), "tiny");
  EXPECT_TRUE(raw.ok());
  auto takes = BuildTakes(raw.value(), "tiny");
  EXPECT_TRUE(takes.ok());
  ClipLibrary library;
  library.character = takes.value()[0].skeleton;
  library.frame_time = 1.0 / 30.0;
  library.clips_of_symbol.resize(grammar.terminal_count());
  const uint32_t channels = library.character.channel_count();
  struct Spec {
    const char* symbol;
    uint32_t frames;
    float speed;  // metres per frame along +z
  };
  const Spec specs[] = {
      {"a", 10, 0.02f}, {"a", 14, 0.05f}, {"b", 8, 0.03f}, {"b", 12, 0.01f}, {"b", 6, 0.06f}};
  for (const Spec& spec : specs) {
    LibraryClip clip;
    clip.clip_id = static_cast<int64_t>(library.clips.size()) + 1;
    clip.symbol = grammar.find_symbol(spec.symbol);
    clip.symbol_name = spec.symbol;
    clip.frames = spec.frames;
    clip.pose_offset = library.channels.size();
    for (uint32_t f = 0; f < spec.frames; ++f) {
      std::vector<float> frame(channels, 0.0f);
      frame[1] = 0.9f;            // Hips Yposition
      frame[2] = spec.speed * f;  // Hips Zposition
      library.channels.insert(library.channels.end(), frame.begin(), frame.end());
    }
    library.clips_of_symbol[clip.symbol].push_back(static_cast<uint32_t>(library.clips.size()));
    library.clips.push_back(clip);
  }
  return library;
}

SynthesisProblem TinyProblem() {
  SynthesisProblem problem;
  CharacterProblem c;
  c.id = "A";
  c.team = "offense";
  c.start_symbol = "S";
  c.role = {"a"};
  ActionConstraint end_of_a;
  end_of_a.kind = ActionConstraint::Kind::kPosition;
  end_of_a.role_index = 0;
  end_of_a.point = {0.0f, 0.5f};
  c.constraints.push_back(end_of_a);
  problem.characters.push_back(c);
  return problem;
}

SynthesisProblem TinyDuelProblem() {
  SynthesisProblem problem = TinyProblem();
  CharacterProblem defender = problem.characters[0];
  defender.id = "D";
  defender.team = "defense";
  defender.marks = 0;
  defender.start_position = {0.3f, 0.2f};
  defender.constraints[0].target = 0;
  defender.constraints[0].kind = ActionConstraint::Kind::kDistance;
  defender.constraints[0].near_m = 0.5f;
  defender.constraints[0].far_m = 1.0f;
  problem.characters.push_back(defender);
  SynchConstraint synch;
  synch.character_a = 0;
  synch.character_b = 1;
  synch.flight_time = true;
  problem.synchs.push_back(synch);
  return problem;
}

TransitionIndex RandomBoundaryIndex(const ClipLibrary& library, uint64_t seed) {
  BoundarySet set;
  set.symbols = {"a", "b"};
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (const LibraryClip& clip : library.clips) {
    set.clips.push_back(
        BoundaryClip{clip.clip_id, 1, 0, clip.frames, clip.symbol_name == "a" ? 0u : 1u, true});
    for (uint32_t d = 0; d < kBoundaryDimension; ++d) {
      set.starts.push_back(normal(rng));
      set.ends.push_back(normal(rng));
    }
  }
  TransitionIndexOptions options;
  options.exact = true;
  auto index = TransitionIndex::Build(set, options);
  EXPECT_TRUE(index.ok()) << index.error().message;
  return std::move(index.value());
}

}  // namespace mogra::test
