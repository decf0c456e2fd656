// Tactics diagrams: the paper's seven diagrams compile into the expected roles, rules and synchs;
// every role is realisable under basketball.mg (checked independently with Suggest); every
// infeasible example is rejected with its exact reason; malformed JSON gives a located error;
// random mutations never crash the reader or the compiler.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "core/file_io.h"
#include "grammars/earley.h"
#include "grammars/mg_reader.h"
#include "synth/diagram.h"

namespace mogra {
namespace {

const std::string kGrammars = MOGRA_GRAMMARS_DIR;
const std::string kExamples = MOGRA_EXAMPLES_DIR;

struct Shipped {
  const char* file;
  const char* name;
  size_t players;  // Table 2
  const char* ball_holder;
  std::vector<std::string> roles;  // "A1: hold pass", one per player, in file order
};

const std::vector<Shipped>& ShippedDiagrams() {
  static const std::vector<Shipped> diagrams = {
      {"pass_and_shoot.json",
       "Pass and Shoot",
       4,
       "A1",
       {"A1: hold pass", "A2: run catch shoot", "D1: guard", "D2: guard run block"}},
      {"screen.json",
       "Screen",
       5,
       "A1",
       {"A1: hold pass", "A2: run catch shoot", "A3: run screen", "D1: guard", "D2: guard push"}},
      {"backdoor.json",
       "Backdoor",
       4,
       "A1",
       {"A1: hold pass", "A2: feint run catch layup", "D1: guard", "D2: guard run"}},
      {"give_and_go.json",
       "Give and Go",
       6,
       "A1",
       {"A1: hold pass run catch layup", "A2: catch pass", "A3: idle", "D1: guard run", "D2: guard",
        "D3: guard"}},
      {"double_team.json",
       "Double Team",
       4,
       "A1",
       {"A1: hold dribble pass", "A2: catch shoot", "D1: guard run", "D2: guard run"}},
      {"passing_drills.json",
       "Passing Drills",
       3,
       "A1",
       {"A1: hold pass run catch pass", "A2: catch pass run catch shoot", "A3: catch pass"}},
      {"weave_pass.json",
       "Weave Pass",
       3,
       "A1",
       {"A1: hold pass run catch dribble layup", "A2: catch dribble pass run",
        "A3: run catch dribble pass"}},
  };
  return diagrams;
}

std::string RoleLine(const CharacterProblem& ch) {
  std::string line = ch.id + ":";
  for (const std::string& s : ch.role) line += " " + s;
  return line;
}

class Diagrams : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto loaded = LoadGrammar(kGrammars + "/basketball.mg");
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    grammar_ = new Grammar(std::move(loaded.value()));
  }
  static void TearDownTestSuite() {
    delete grammar_;
    grammar_ = nullptr;
  }
  static Result<SynthesisProblem> Compile(const std::string& path) {
    auto diagram = ReadDiagram(path);
    if (!diagram.ok()) return diagram.error();
    return CompileDiagram(diagram.value(), *grammar_);
  }
  static Grammar* grammar_;
};
Grammar* Diagrams::grammar_ = nullptr;

// Independent of RoleChecker: a depth-first search over valid prefixes (EarleyParser::Suggest)
// that takes the role's symbols in order and inserts at most `budget` other symbols.
bool SubsequenceOfValidPrefix(EarleyParser& parser, std::vector<SymbolId>& prefix,
                              const std::vector<SymbolId>& role, size_t k, int budget,
                              SymbolId start) {
  if (k == role.size()) return true;  // a valid prefix extends to a valid string
  const Suggestion s = parser.Suggest(prefix, start);
  if (!s.prefix_valid) return false;
  for (SymbolId next : s.next) {
    const bool match = next == role[k];
    if (!match && budget == 0) continue;
    prefix.push_back(next);
    const bool found =
        SubsequenceOfValidPrefix(parser, prefix, role, match ? k + 1 : k, budget - !match, start);
    prefix.pop_back();
    if (found) return true;
  }
  return false;
}

TEST_F(Diagrams, ShippedDiagramsCompileWithTable2PlayerCountsAndExpectedRoles) {
  for (const Shipped& shipped : ShippedDiagrams()) {
    SCOPED_TRACE(shipped.file);
    auto problem = Compile(kExamples + "/" + shipped.file);
    ASSERT_TRUE(problem.ok()) << problem.error().message;
    EXPECT_EQ(problem->name, shipped.name);
    ASSERT_EQ(problem->characters.size(), shipped.players);
    std::vector<std::string> roles;
    std::string holder;
    for (const CharacterProblem& ch : problem->characters) {
      roles.push_back(RoleLine(ch));
      if (ch.has_ball) {
        EXPECT_TRUE(holder.empty()) << "two ball holders";
        holder = ch.id;
      }
      EXPECT_EQ(ch.start_symbol, ch.team == "offense" ? "SA" : "SD");
    }
    EXPECT_EQ(roles, shipped.roles);
    EXPECT_EQ(holder, shipped.ball_holder);
  }
}

TEST_F(Diagrams, EveryShippedRoleIsASubsequenceOfAValidString) {
  EarleyParser parser(*grammar_);
  auto checker = RoleChecker::Create(*grammar_);
  ASSERT_TRUE(checker.ok()) << checker.error().message;
  for (const Shipped& shipped : ShippedDiagrams()) {
    auto problem = Compile(kExamples + "/" + shipped.file);
    ASSERT_TRUE(problem.ok()) << problem.error().message;
    for (const CharacterProblem& ch : problem->characters) {
      SCOPED_TRACE(std::string(shipped.file) + " " + RoleLine(ch));
      const SymbolId start = grammar_->find_symbol(ch.start_symbol);
      std::vector<SymbolId> role = ActionIds(*grammar_, ch.role), prefix;
      EXPECT_TRUE(SubsequenceOfValidPrefix(parser, prefix, role, 0, 3, start));
      const RoleChecker::Check check = checker->Verify(ch.role, ch.start_symbol);
      ASSERT_TRUE(check.realisable) << check.message;
      // The example is a valid string that contains the role as a subsequence.
      ASSERT_FALSE(check.example.empty());
      EXPECT_TRUE(parser.Recognize(ActionIds(*grammar_, check.example), start));
      size_t k = 0;
      for (const std::string& s : check.example) k += k < ch.role.size() && s == ch.role[k];
      EXPECT_EQ(k, ch.role.size());
    }
  }
}

TEST_F(Diagrams, AuxiliaryRulesAndSynchs) {
  auto problem = Compile(kExamples + "/pass_and_shoot.json");
  ASSERT_TRUE(problem.ok()) << problem.error().message;
  const auto& chars = problem->characters;
  // Every character: pos at its circle on its first action's first frame.
  for (const CharacterProblem& ch : chars) {
    ASSERT_FALSE(ch.constraints.empty());
    const ActionConstraint& circle = ch.constraints.front();
    EXPECT_EQ(circle.kind, ActionConstraint::Kind::kPosition);
    EXPECT_EQ(circle.role_index, 0u);
    EXPECT_TRUE(circle.at_start);
    EXPECT_EQ(circle.point, ch.start_position);
    EXPECT_EQ(circle.source, "diagram: circle of " + ch.id);
  }
  // A2: run (path end), catch, shoot (dir rim).
  const CharacterProblem& a2 = chars[1];
  ASSERT_EQ(a2.constraints.size(), 3u);
  EXPECT_EQ(a2.constraints[1].kind, ActionConstraint::Kind::kPosition);
  EXPECT_EQ(a2.constraints[1].role_index, 0u);
  EXPECT_FALSE(a2.constraints[1].at_start);
  EXPECT_EQ(a2.constraints[1].point, glm::vec2(2.6f, 5.0f));
  EXPECT_EQ(a2.constraints[2].kind, ActionConstraint::Kind::kDirection);
  EXPECT_EQ(a2.constraints[2].role_index, 2u);
  EXPECT_EQ(a2.constraints[2].point, problem->rim);
  EXPECT_EQ(a2.constraints[2].target, kNoCharacter);
  // A1: pass facing A2.
  const CharacterProblem& a1 = chars[0];
  ASSERT_EQ(a1.constraints.size(), 2u);
  EXPECT_EQ(a1.constraints[1].kind, ActionConstraint::Kind::kDirection);
  EXPECT_EQ(a1.constraints[1].role_index, 1u);
  EXPECT_EQ(a1.constraints[1].target, 1u);
  // Defenders mark their attackers.
  EXPECT_EQ(chars[2].marks, 0u);
  EXPECT_EQ(chars[3].marks, 1u);
  // pass → catch with the flight time, shot → block at 0.
  ASSERT_EQ(problem->synchs.size(), 2u);
  const SynchConstraint& pass = problem->synchs[0];
  EXPECT_EQ(pass.character_a, 0u);
  EXPECT_EQ(pass.role_index_a, 1u);
  EXPECT_EQ(pass.event_a, "release");
  EXPECT_EQ(pass.character_b, 1u);
  EXPECT_EQ(pass.role_index_b, 1u);
  EXPECT_EQ(pass.event_b, "catch");
  EXPECT_TRUE(pass.flight_time);
  const SynchConstraint& block = problem->synchs[1];
  EXPECT_EQ(block.character_b, 3u);
  EXPECT_EQ(block.role_index_b, 2u);
  EXPECT_FALSE(block.flight_time);
  EXPECT_EQ(block.offset_s, 0.0f);

  auto screen = Compile(kExamples + "/screen.json");
  ASSERT_TRUE(screen.ok()) << screen.error().message;
  ASSERT_FALSE(screen->synchs.empty());
  const SynchConstraint& push = screen->synchs[0];
  EXPECT_EQ(screen->characters[push.character_a].role[push.role_index_a], "screen");
  EXPECT_EQ(screen->characters[push.character_b].role[push.role_index_b], "push");
  EXPECT_FALSE(push.flight_time);
  EXPECT_EQ(push.offset_s, 0.0f);
}

TEST_F(Diagrams, BallTracing) {
  const std::string players =
      R"("court": {"rim": [0, 0]}, "players": [{"id": "A1", "team": "offense", "start": [0, 7]},
         {"id": "A2", "team": "offense", "start": [4, 4]}, {"id": "A3", "team": "offense",
         "start": [-4, 4]}], )";
  auto compile = [&](const std::string& elements) {
    auto d = ParseDiagram("{" + players + "\"elements\": [" + elements + "]}", "t.json");
    EXPECT_TRUE(d.ok()) << d.error().message;
    return CompileDiagram(d.value(), *grammar_);
  };
  auto holder = [](const SynthesisProblem& p) {
    for (const CharacterProblem& ch : p.characters)
      if (ch.has_ball) return ch.id;
    return std::string("nobody");
  };
  // Traced backward from the shot: A3 ← A2 ← A1.
  auto chain = compile(R"({"type": "pass", "from": "A2", "to": "A3"}, {"type": "shoot",
      "player": "A3"})");
  ASSERT_TRUE(chain.ok()) << chain.error().message;
  EXPECT_EQ(holder(chain.value()), "A2");
  auto dribbler = compile(R"({"type": "move", "player": "A3", "path": [[-2, 2]],
      "style": "dribble"})");
  ASSERT_TRUE(dribbler.ok()) << dribbler.error().message;
  EXPECT_EQ(holder(dribbler.value()), "A3");
  EXPECT_EQ(RoleLine(dribbler->characters[2]), "A3: hold dribble");
  // An unstyled move of the holder is a dribble.
  auto moves = compile(R"({"type": "move", "player": "A1", "path": [[1, 5]]}, {"type": "pass",
      "from": "A1", "to": "A2"}, {"type": "move", "player": "A1", "path": [[1, 2]]})");
  ASSERT_TRUE(moves.ok()) << moves.error().message;
  EXPECT_EQ(RoleLine(moves->characters[0]), "A1: hold dribble pass run");
  auto none = compile(R"({"type": "move", "player": "A1", "path": [[1, 5]]})");
  ASSERT_TRUE(none.ok()) << none.error().message;
  EXPECT_EQ(holder(none.value()), "nobody");
  EXPECT_EQ(RoleLine(none->characters[0]), "A1: run");
  // A zigzag by the holder is a pivot; an unspecified shot near the rim is a layup.
  auto pivot = compile(R"({"type": "feint", "player": "A1", "pivot": "right"}, {"type": "move",
      "player": "A1", "path": [[0.5, 1.5]]}, {"type": "shoot", "player": "A1"})");
  ASSERT_TRUE(pivot.ok()) << pivot.error().message;
  EXPECT_EQ(RoleLine(pivot->characters[0]), "A1: hold pivot_right dribble layup");
}

// Every file of examples/diagrams/infeasible is rejected with exactly this reason.
const std::map<std::string, std::string>& InfeasibleReasons() {
  static const std::map<std::string, std::string> reasons = {
      {"backward_in_time.json",
       "element 1 (pass A2 → A3): A2 passes a ball it receives only later, at element 2 (pass A1 "
       "→ A2): a link backward in time"},
      {"defender_passes.json", "element 1 (pass D1 → A1): D1 is a defender: only attackers pass"},
      {"dribble_after_pass.json",
       "element 2 (move A1): A1 dribbles without the ball (A2 holds it since element 1 (pass A1 → "
       "A2)): the diagram implies two ball holders"},
      {"duplicate_player.json", "players 1 and 2 are both named 'A1'"},
      {"feint_without_catch.json",
       "element 1 (feint A2): a feint leads to a catch (Catch -> Feint catch), but A2 never "
       "catches the ball afterwards"},
      {"marks_teammate.json", "player D1 marks D2, a defender: defenders mark attackers"},
      {"pass_after_shot.json",
       "element 2 (pass A1 → A2): A1 passes without the ball: nobody holds it after element 1 "
       "(shoot A1)"},
      {"pass_to_defender.json",
       "element 1 (pass A1 → D1): D1 is a defender: a pass goes to an attacker"},
      {"pass_to_self.json", "element 1 (pass A1 → A1): a pass to oneself: A1 passes to A1"},
      {"run_with_ball.json",
       "element 1 (move A1): A1 holds the ball: a ball holder moves by dribbling (style "
       "\"dribble\" or none), not \"run\""},
      {"same_step_catch.json",
       "element 2 (pass A2 → A3): A2 passes in step 1, the step in which it catches the ball "
       "(element 1 (pass A1 → A2)): a link backward in time (give it a later step)"},
      {"screen_with_ball.json",
       "element 1 (screen A1 on D1): A1 holds the ball: pass it before setting a screen"},
      {"shot_without_ball.json",
       "element 2 (shoot A1): A1 shoots without the ball (A2 holds it since element 1 (pass A1 → "
       "A2)): the diagram implies two ball holders"},
      {"steps_out_of_order.json",
       "element 2 (move A3): step 2 comes before step 3 of element 1: a link backward in time "
       "(list the elements in time order)"},
      {"two_ball_holders.json",
       "element 1 (pass A1 → A2): A1 passes in step 1, and so does A3 at element 2 (pass A3 → "
       "A2): the diagram implies two ball holders"},
      {"two_ball_holders_stated.json",
       "two ball holders: A2 starts with the ball (\"ball\": true), but the ball traced backward "
       "from element 2 (shoot A2) starts with A1"},
      {"unknown_player.json",
       "element 1 (pass A1 → A9): unknown player 'A9' (players: A1, A2, A3, D1)"},
      {"unrealisable_role.json",
       "element 2 (move A1): A1's role 'hold shoot run' is not realisable under basketball.mg "
       "(SA): no string of SA has 'hold shoot run' as a subsequence: 'run' cannot come after "
       "'hold shoot'"},
  };
  return reasons;
}

TEST_F(Diagrams, EveryInfeasibleExampleIsRejectedWithItsReason) {
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kExamples + "/infeasible")) {
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    ++files;
    auto it = InfeasibleReasons().find(name);
    ASSERT_NE(it, InfeasibleReasons().end()) << "no expected reason for " << name;
    auto diagram = ReadDiagram(entry.path().string());
    ASSERT_TRUE(diagram.ok()) << diagram.error().message;  // well-formed, but infeasible
    auto problem = CompileDiagram(diagram.value(), *grammar_);
    ASSERT_FALSE(problem.ok());
    EXPECT_EQ(problem.error().code, ErrorCode::kInvalidInput);
    EXPECT_EQ(problem.error().message, it->second);
  }
  EXPECT_EQ(files, InfeasibleReasons().size());
}

TEST(DiagramReader, MalformedJsonGivesALocatedError) {
  auto syntax = ParseDiagram("{\n  \"court\": {\"rim\": [0, 0]},\n  \"players\": [,]\n}", "x.json");
  ASSERT_FALSE(syntax.ok());
  EXPECT_EQ(syntax.error().message.rfind("x.json:3:15: invalid JSON: ", 0), 0u)
      << syntax.error().message;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"([1, 2])",
       "x.json: /: expected a diagram object {\"court\", \"players\", \"elements\"}, "
       "found an array [1,2]"},
      {R"({"players": [], "elements": []})", "x.json: /: missing required key \"court\""},
      {R"({"court": {"rim": [0]}, "players": [], "elements": []})",
       "x.json: /court/rim: expected a point [x, z] (two numbers, metres), found an array [0]"},
      {R"({"court": {"rim": [0, 0]}, "players": [], "elements": []})",
       "x.json: /players: expected an array of 1 to 32 players, found an array []"},
      {R"({"court": {"rim": [0, 0]}, "players": [{"id": "A1", "team": "red", "start": [0, 1]}],
           "elements": []})",
       "x.json: /players/0/team: expected \"offense\" or \"defense\", found \"red\""},
      {R"({"court": {"rim": [0, 0]}, "plyers": []})",
       "x.json: /plyers: unknown key \"plyers\" (expected one of: name, description, court, "
       "players, elements)"},
      {R"({"court": {"rim": [0, 0]}, "players": [{"id": "A1", "team": "offense", "start": [0, 1]}],
           "elements": [{"type": "dunk", "player": "A1"}]})",
       "x.json: /elements/0/type: expected \"move\", \"pass\", \"shoot\", \"screen\" or \"feint\", "
       "found \"dunk\""},
      {R"({"court": {"rim": [0, 0]}, "players": [{"id": "A1", "team": "offense", "start": [0, 1]}],
           "elements": [{"type": "move", "player": "A1", "path": [[1, 2], [3, "a"]]}]})",
       "x.json: /elements/0/path/1: expected a point [x, z] (two numbers, metres), found an array "
       "[3,\"a\"]"},
      {R"({"court": {"rim": [0, 0]}, "players": [{"id": "A1", "team": "offense", "start": [0, 1]}],
           "elements": [{"type": "pass", "from": "A1"}]})",
       "x.json: /elements/0: missing required key \"to\""},
      {R"({"court": {"rim": [0, 0]}, "players": [{"id": "A1", "team": "offense", "start": [0, 1]}],
           "elements": [{"type": "move", "player": "A1", "path": [[1, 2]], "step": 0}]})",
       "x.json: /elements/0/step: expected a time step: an integer >= 1, found 0"},
  };
  for (const auto& [text, message] : cases) {
    auto d = ParseDiagram(text, "x.json");
    ASSERT_FALSE(d.ok()) << text;
    EXPECT_EQ(d.error().message, message);
  }
  auto missing = ReadDiagram("/nonexistent/diagram.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/nonexistent/diagram.json"), std::string::npos);
}

TEST_F(Diagrams, RoleCheckerExplainsUnrealisableRoles) {
  auto checker = RoleChecker::Create(*grammar_);
  ASSERT_TRUE(checker.ok()) << checker.error().message;
  using V = std::vector<std::string>;
  EXPECT_TRUE(checker->Verify(V{"catch", "dribble", "shoot"}, "SA").realisable);
  EXPECT_TRUE(checker->Verify(V{}, "SD").realisable);
  // A subsequence may need insertions (a pass needs Moves after it; a catch before a dribble).
  EXPECT_TRUE(checker->Verify(V{"hold", "pass", "catch"}, "SA").realisable);
  const auto catch_sd = checker->Verify(V{"catch"}, "SD");
  EXPECT_FALSE(catch_sd.realisable);
  EXPECT_EQ(catch_sd.failed_at, 0u);
  EXPECT_EQ(catch_sd.message, "no string of SD contains 'catch'");
  const auto after_shot = checker->Verify(V{"catch", "shoot", "dribble", "walk"}, "SA");
  EXPECT_FALSE(after_shot.realisable);
  EXPECT_EQ(after_shot.failed_at, 2u);
  const auto unknown = checker->Verify(V{"run", "moonwalk"}, "SA");
  EXPECT_FALSE(unknown.realisable);
  EXPECT_EQ(unknown.failed_at, 1u);
  EXPECT_EQ(unknown.message, "'moonwalk' is not a terminal of the grammar");
  EXPECT_FALSE(checker->Verify(V{"run"}, "Moves").realisable);
}

// Random edits of the shipped diagrams (text-level and structural) never crash; a failure always
// has a message.
TEST_F(Diagrams, RandomMutationsNeverCrash) {
  using nlohmann::json;
  std::vector<std::string> texts;
  for (const Shipped& shipped : ShippedDiagrams()) {
    auto text = ReadWholeFile(kExamples + "/" + shipped.file);
    ASSERT_TRUE(text.ok());
    texts.push_back(text.value());
  }
  std::mt19937_64 rng(6);
  const std::vector<json> values = {json("A1"),
                                    json("A2"),
                                    json("D1"),
                                    json("A9"),
                                    json(""),
                                    json(0),
                                    json(-3.5),
                                    json(1e300),
                                    json(nullptr),
                                    json::array(),
                                    json::array({1.0, 2.0}),
                                    json::object(),
                                    json("pass"),
                                    json("shoot"),
                                    json("screen"),
                                    json("feint"),
                                    json("move"),
                                    json("dribble"),
                                    json("layup"),
                                    json(true),
                                    json(2),
                                    json(1)};
  size_t compiled = 0, rejected = 0;
  for (int iteration = 0; iteration < 3000; ++iteration) {
    std::string text = texts[rng() % texts.size()];
    if (iteration % 2 == 0) {  // bytes
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < edits && !text.empty(); ++k) {
        const size_t at = rng() % text.size();
        switch (rng() % 3) {
          case 0:
            text.erase(at, 1 + rng() % 3);
            break;
          case 1:
            text.insert(at, 1, "{}[],:\"0a-9.e"[rng() % 14]);
            break;
          default:
            text[at] = static_cast<char>(rng() % 128);
            break;
        }
      }
    } else {  // structure: replace a random value somewhere in the tree
      json root = json::parse(text);
      const int edits = 1 + static_cast<int>(rng() % 3);
      for (int k = 0; k < edits; ++k) {
        json* node = &root;
        for (int depth = 0; depth < 4 && (node->is_object() || node->is_array()) &&
                            !node->empty() && rng() % 4 != 0;
             ++depth) {
          auto it = node->begin();
          std::advance(it, static_cast<long>(rng() % node->size()));
          node = &*it;
        }
        if (rng() % 5 == 0 && node->is_array() && !node->empty()) {
          node->erase(node->begin());
        } else {
          *node = values[rng() % values.size()];
        }
      }
      text = root.dump();
    }
    auto diagram = ParseDiagram(text, "fuzz.json");
    if (!diagram.ok()) {
      EXPECT_FALSE(diagram.error().message.empty());
      continue;
    }
    auto problem = CompileDiagram(diagram.value(), *grammar_);
    if (problem.ok()) {
      ++compiled;
      for (const CharacterProblem& ch : problem->characters) {
        EXPECT_FALSE(ch.role.empty());
        for (const ActionConstraint& a : ch.constraints) EXPECT_LT(a.role_index, ch.role.size());
      }
    } else {
      ++rejected;
      EXPECT_FALSE(problem.error().message.empty());
    }
  }
  EXPECT_GT(compiled + rejected, 0u);
}

}  // namespace
}  // namespace mogra
