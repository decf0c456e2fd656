// The .mg reader and Grammar::Build: the shipped grammars, and one test per error message.
#include <gtest/gtest.h>

#include "grammars/mg_reader.h"

namespace mogra {
namespace {

const std::string kGrammars = MOGRA_GRAMMARS_DIR;

std::string BuildError(const char* text) {
  auto raw = ParseGrammar(text, "bad.mg");
  if (!raw.ok()) return raw.error().message;
  auto grammar = Grammar::Build(raw.value());
  return grammar.ok() ? "no error" : grammar.error().message;
}

TEST(GrammarReader, BasketballHasTheAppendixCounts) {
  auto grammar = LoadGrammar(kGrammars + "/basketball.mg");
  ASSERT_TRUE(grammar.ok()) << grammar.error().message;
  EXPECT_EQ(grammar->terminal_count(), 17u);
  EXPECT_EQ(grammar->user_symbol_count() - grammar->terminal_count(), 19u);
  EXPECT_EQ(grammar->user_production_count(), 43u);
  ASSERT_EQ(grammar->starts().size(), 2u);
  EXPECT_EQ(grammar->symbol_name(grammar->starts()[0]), "SA");
  EXPECT_EQ(grammar->symbol_name(grammar->starts()[1]), "SD");
  EXPECT_TRUE(grammar->nullable(grammar->find_symbol("Attacks")));
  EXPECT_FALSE(grammar->nullable(grammar->find_symbol("Moves")));
  EXPECT_EQ(grammar->min_length(grammar->find_symbol("Ball")), 1u);
}

TEST(GrammarReader, BasketballRulesAndRequirements) {
  auto grammar = LoadGrammar(kGrammars + "/basketball.mg");
  ASSERT_TRUE(grammar.ok()) << grammar.error().message;
  const TerminalInfo& pass = grammar->terminal_info(grammar->find_symbol("pass"));
  ASSERT_EQ(pass.rules.size(), 2u);
  EXPECT_EQ(pass.rules[0].function, RuleFunction::kDir);
  EXPECT_EQ(pass.rules[0].target, "receiver");
  EXPECT_EQ(pass.rules[1].function, RuleFunction::kSynch);
  EXPECT_EQ(pass.rules[1].events, std::vector<std::string>{"catch"});
  EXPECT_EQ(pass.rules[1].offset.kind, TimeOffset::Kind::kNamed);
  EXPECT_EQ(pass.required_events, std::vector<std::string>{"release"});
  EXPECT_EQ(pass.required_relations, std::vector<std::string>{"pass->catch"});

  const TerminalInfo& guard = grammar->terminal_info(grammar->find_symbol("guard"));
  ASSERT_EQ(guard.rules.size(), 1u);
  EXPECT_DOUBLE_EQ(*guard.rules[0].band.near_m, 0.5);
  EXPECT_DOUBLE_EQ(*guard.rules[0].band.far_m, 2.0);
  EXPECT_EQ(FormatRule(guard.rules[0]), "dist(opponent, > 50 cm and < 2 m)");

  const TerminalInfo& layup = grammar->terminal_info(grammar->find_symbol("layup"));
  EXPECT_FALSE(layup.rules[1].band.near_m.has_value());
  EXPECT_DOUBLE_EQ(*layup.rules[1].band.far_m, 2.5);

  // run† rules apply to the Defense occurrence only.
  const TerminalInfo& run = grammar->terminal_info(grammar->find_symbol("run"));
  ASSERT_EQ(run.rules.size(), 2u);
  EXPECT_EQ(run.rule_marks[0], "dagger");
  const TerminalInfo& block = grammar->terminal_info(grammar->find_symbol("block"));
  EXPECT_EQ(block.rules[2].events, (std::vector<std::string>{"shoot", "fake_shot"}));
  EXPECT_EQ(block.rules[2].offset.value, 0.0);
}

TEST(GrammarReader, CarryFigure2) {
  auto grammar = LoadGrammar(kGrammars + "/carry.mg");
  ASSERT_TRUE(grammar.ok()) << grammar.error().message;
  EXPECT_EQ(grammar->terminal_count(), 4u);  // walk, pickup, putdown, carry
  const TerminalInfo& walk = grammar->terminal_info(grammar->find_symbol("walk"));
  ASSERT_EQ(walk.rules.size(), 2u);
  EXPECT_TRUE(walk.rules[0].at_start);
  EXPECT_EQ(walk.rule_marks[0], "dagger");
  EXPECT_FALSE(walk.rules[1].at_start);
  EXPECT_EQ(walk.rule_marks[1], "ddagger");
  const TerminalInfo& pickup = grammar->terminal_info(grammar->find_symbol("pickup"));
  EXPECT_DOUBLE_EQ(*pickup.rules[1].band.far_m, 0.5);
}

TEST(GrammarReader, AsciiSpellingsAndContinuationLines) {
  auto raw = ParseGrammar("start S\nS -> a S\n  | eps\nT -> x@tag | b\n", "t.mg");
  ASSERT_TRUE(raw.ok());
  ASSERT_FALSE(Grammar::Build(raw.value()).ok());  // T is unreachable
  auto ok = ParseGrammar(
      "start S\nS -> a S\n  | eps   # comment\n  | x@tag\nrule x@tag: dir(rim)\n", "t.mg");
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  auto grammar = Grammar::Build(ok.value());
  ASSERT_TRUE(grammar.ok()) << grammar.error().message;
  EXPECT_EQ(grammar->user_production_count(), 3u);
  EXPECT_TRUE(grammar->nullable(grammar->find_symbol("S")));
}

TEST(GrammarErrors, UndefinedNonterminal) {
  EXPECT_EQ(
      BuildError("S -> a Missing\n"),
      "bad.mg:1:8: undefined nonterminal 'Missing' (no production has it on the left-hand side)");
}

TEST(GrammarErrors, UndeclaredSymbolWhenTerminalsAreDeclared) {
  EXPECT_EQ(BuildError("terminals a\nS -> a b\n"),
            "bad.mg:2:8: undefined symbol 'b': not a declared terminal and no productions");
}

TEST(GrammarErrors, UnreachableSymbol) {
  EXPECT_EQ(BuildError("start S\nS -> a\nT -> b\n"),
            "bad.mg:3:1: nonterminal 'T' is unreachable from the start symbol(s) S");
  EXPECT_EQ(BuildError("terminals a b\nS -> a\n"),
            "bad.mg:1:13: terminal 'b' is unreachable from the start symbol(s) S");
}

TEST(GrammarErrors, NonterminalWithoutTerminalString) {
  EXPECT_EQ(
      BuildError("S -> a B\nB -> carry B\n"),
      "bad.mg:2:1: nonterminal 'B' derives no terminal string (every alternative leads back to "
      "it; add a terminating alternative such as '| ε')");
}

TEST(GrammarErrors, RuleArity) {
  EXPECT_EQ(BuildError("S -> pass\nrule pass: dir(receiver, rim)\n"),
            "bad.mg:2:12: dir takes 1 argument(s): dir(target), found 2");
  EXPECT_EQ(BuildError("S -> pass\nrule pass: synch(receiver, catch)\n"),
            "bad.mg:2:12: synch takes 3 argument(s): synch(target, event or {events}, time "
            "offset), found 2");
}

TEST(GrammarErrors, RuleUnits) {
  EXPECT_EQ(BuildError("S -> layup\nrule layup: dist(rim, 2.5)\n"),
            "bad.mg:2:23: expected a distance unit (m, cm or mm) after 2.5");
  EXPECT_EQ(BuildError("S -> layup\nrule layup: dist(rim, > 2 s)\n"),
            "bad.mg:2:25: expected a distance (m, cm or mm), found the time '2 s'");
  EXPECT_EQ(
      BuildError("S -> layup\nrule layup: dist(rim, 2 furlong)\n"),
      "bad.mg:2:25: unknown unit 'furlong' (use m, cm, mm for distances; s, ms, frames for times)");
  EXPECT_EQ(BuildError("S -> pass\nrule pass: synch(receiver, catch, 3 m)\n"),
            "bad.mg:2:35: expected a time offset (s, ms or frames), found the distance '3 m'");
  EXPECT_EQ(BuildError("S -> guard\nrule guard: dist(opponent, > 2 m and < 50 cm)\n"),
            "bad.mg:2:28: empty distance band: the lower bound is not below the upper");
}

TEST(GrammarErrors, UnknownRuleFunctionAndTarget) {
  EXPECT_EQ(BuildError("S -> a\nrule a: speed(3)\n"),
            "bad.mg:2:9: unknown rule function 'speed' (expected pos, dir, synch, dist or line)");
  EXPECT_EQ(BuildError("S -> a\nrule b: dir(rim)\n"),
            "bad.mg:2:6: annotation of unknown symbol 'b'");
  EXPECT_EQ(BuildError("S -> a\nrule S: dir(rim)\n"),
            "bad.mg:2:6: rules and requirements attach to terminals; 'S' is a nonterminal");
  EXPECT_EQ(BuildError("S -> a\nrule a†: dir(rim)\n"),
            "bad.mg:2:6: no production has an occurrence of 'a' with this mark");
  EXPECT_EQ(BuildError("S -> a\nrule a: pos(middle, p0)\n"),
            "bad.mg:2:13: expected 'start' or 'end' (which frame of the clip), found 'middle'");
}

TEST(GrammarErrors, Syntax) {
  EXPECT_EQ(
      BuildError("S -> a |\n"),
      "bad.mg:1:9: expected a symbol or ε (an empty alternative is written ε), found end of line");
  EXPECT_EQ(BuildError("S -> a ε\n"),
            "bad.mg:1:8: expected '|' before ε (ε stands alone in an alternative), found 'ε'");
  EXPECT_EQ(
      BuildError("S a b\n"),
      "bad.mg:1:3: expected '->' after 'S' (a statement is a production or starts with grammar, "
      "start, terminals, rule, events or relations), found 'a'");
  EXPECT_EQ(BuildError("S -> a $\n"), "bad.mg:1:8: unexpected character '$'");
  EXPECT_EQ(BuildError("start X\nS -> a\n"), "bad.mg:1:7: start symbol 'X' has no productions");
  EXPECT_EQ(BuildError("# nothing\n"),
            "bad.mg: the grammar has no productions (expected lines like 'S -> a S | ε')");
  EXPECT_EQ(BuildError("S -> a\nrule a dir(rim)\n"),
            "bad.mg:2:8: expected ':' or ',', found 'dir'");
  EXPECT_EQ(BuildError("terminals S\nS -> a\n"),
            "bad.mg:1:11: 'S' is declared a terminal but has productions (line 2)");
  EXPECT_EQ(BuildError("S -> Run† a\nRun -> b\n"),
            "bad.mg:1:6: marks (†, @name) apply to terminals; 'Run' is a nonterminal");
}

TEST(GrammarErrors, ColumnsCountCharactersNotBytes) {
  // "ε" and "†" are two and three bytes; the column of 'Missing' counts them as one each.
  EXPECT_EQ(
      BuildError("S -> a† | ε | Missing\n"),
      "bad.mg:1:15: undefined nonterminal 'Missing' (no production has it on the left-hand side)");
}

TEST(GrammarErrors, MissingFile) {
  auto grammar = LoadGrammar("/nonexistent/g.mg");
  ASSERT_FALSE(grammar.ok());
  EXPECT_NE(grammar.error().message.find("/nonexistent/g.mg"), std::string::npos);
}

// Fuzz-like: every prefix and every single-byte corruption of the shipped grammar either loads
// or fails with a located message; nothing crashes.
TEST(GrammarReader, CorruptionsFailCleanly) {
  auto raw = ReadGrammarFile(kGrammars + "/basketball.mg");
  ASSERT_TRUE(raw.ok());
  std::string text;
  {
    FILE* f = std::fopen((kGrammars + "/basketball.mg").c_str(), "rb");
    ASSERT_NE(f, nullptr);
    char buffer[4096];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
    std::fclose(f);
  }
  uint32_t state = 12345;
  const char replacements[] = {'(',  ')', '|', ':', ',', '-', '>',
                               '\n', ' ', 'X', '@', '{', '9', '\xE2'};
  for (int trial = 0; trial < 3000; ++trial) {
    state = state * 1664525u + 1013904223u;
    std::string mutated = text;
    if (trial % 3 == 0) {
      mutated.resize(state % text.size());
    } else {
      mutated[state % text.size()] = replacements[(state >> 16) % sizeof replacements];
    }
    auto parsed = ParseGrammar(mutated, "fuzz.mg");
    if (!parsed.ok()) {
      EXPECT_EQ(parsed.error().message.rfind("fuzz.mg", 0), 0u) << parsed.error().message;
      continue;
    }
    auto built = Grammar::Build(parsed.value());
    if (!built.ok()) {
      EXPECT_EQ(built.error().message.rfind("fuzz.mg", 0), 0u) << built.error().message;
    }
  }
}

}  // namespace
}  // namespace mogra
