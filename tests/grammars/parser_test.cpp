// The Earley parser: the paper's examples, diagnostics, suggestions, trees and tree counts,
// agreement with a brute-force recogniser, and the determinism report.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "brute_force.h"
#include "grammars/determinism.h"
#include "grammars/earley.h"
#include "grammars/mg_reader.h"
#include "grammars/parse_tree.h"

namespace mogra {
namespace {

const std::string kGrammars = MOGRA_GRAMMARS_DIR;

std::vector<std::string> Words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

class Basketball : public ::testing::Test {
 protected:
  void SetUp() override {
    auto loaded = LoadGrammar(kGrammars + "/basketball.mg");
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    grammar_ = std::make_unique<Grammar>(std::move(loaded.value()));
    parser_ = std::make_unique<EarleyParser>(*grammar_);
  }
  std::vector<SymbolId> Ids(const std::string& text) { return ActionIds(*grammar_, Words(text)); }
  std::vector<std::string> Names(const std::vector<SymbolId>& ids) {
    std::vector<std::string> names;
    for (SymbolId s : ids) names.push_back(grammar_->symbol_name(s));
    std::sort(names.begin(), names.end());
    return names;
  }
  SymbolId Sym(const char* name) { return grammar_->find_symbol(name); }
  std::unique_ptr<Grammar> grammar_;
  std::unique_ptr<EarleyParser> parser_;
};

TEST_F(Basketball, PaperExampleIsValidForSA) {
  EXPECT_TRUE(parser_->Recognize(Ids("catch dribble dribble shoot"), Sym("SA")));
  EXPECT_FALSE(parser_->Recognize(Ids("catch dribble dribble shoot"), Sym("SD")));
  EXPECT_TRUE(parser_->Recognize(Ids("catch dribble dribble shoot")));  // any start
}

TEST_F(Basketball, DoubleDribbleIsDiagnosedAtHold) {
  Diagnostic d = parser_->Diagnose(Ids("catch dribble hold dribble"), Sym("SA"));
  ASSERT_FALSE(d.valid);
  EXPECT_EQ(d.position, 2u);  // the third symbol
  EXPECT_FALSE(d.unknown_symbol);
  EXPECT_EQ(Names(d.expected), (std::vector<std::string>{"dribble", "layup", "pass", "pivot_left",
                                                         "pivot_right", "shoot"}));
  EXPECT_FALSE(d.end_expected);
  EXPECT_EQ(d.message,
            "action 3 'hold' cannot follow 'catch dribble'; expected one of: pass, pivot_left, "
            "pivot_right, dribble, layup, shoot");
}

TEST_F(Basketball, DiagnosticsForUnknownAndIncompleteStrings) {
  auto ids = ActionIds(*grammar_, Words("catch moonwalk"));
  Diagnostic unknown = parser_->Diagnose(ids, Sym("SA"));
  EXPECT_FALSE(unknown.valid);
  EXPECT_TRUE(unknown.unknown_symbol);
  EXPECT_EQ(unknown.position, 1u);
  Diagnostic incomplete = parser_->Diagnose(Ids("catch dribble"), Sym("SA"));
  EXPECT_FALSE(incomplete.valid);
  EXPECT_EQ(incomplete.position, 2u);
  EXPECT_NE(incomplete.message.find("incomplete"), std::string::npos);
  Diagnostic empty_sd = parser_->Diagnose({}, Sym("SD"));
  EXPECT_FALSE(empty_sd.valid);
  EXPECT_EQ(Names(empty_sd.expected),
            (std::vector<std::string>{"block", "guard", "push", "run", "walk"}));
  EXPECT_TRUE(parser_->Diagnose({}, Sym("SA")).valid);  // SA -> Attacks -> ε
}

TEST_F(Basketball, SuggestsNextActions) {
  Suggestion s = parser_->Suggest(Ids("catch dribble"), Sym("SA"));
  EXPECT_TRUE(s.prefix_valid);
  EXPECT_FALSE(s.complete);
  EXPECT_EQ(Names(s.next), (std::vector<std::string>{"dribble", "layup", "pass", "pivot_left",
                                                     "pivot_right", "shoot"}));
  Suggestion after_shot = parser_->Suggest(Ids("walk catch shoot"), Sym("SA"));
  EXPECT_TRUE(after_shot.complete);
  EXPECT_TRUE(after_shot.next.empty());
  Suggestion after_pass = parser_->Suggest(Ids("catch pass"), Sym("SA"));
  EXPECT_FALSE(after_pass.complete);
  EXPECT_EQ(Names(after_pass.next), (std::vector<std::string>{"idle", "run", "screen", "walk"}));
  Suggestion bad = parser_->Suggest(Ids("hold hold"), Sym("SA"));
  EXPECT_FALSE(bad.prefix_valid);
  EXPECT_EQ(bad.failed_at, 1u);
}

TEST_F(Basketball, TreeOfThePaperExample) {
  ParseResult result = ParseWithTree(*parser_, Ids("catch dribble dribble shoot"), Sym("SA"));
  ASSERT_TRUE(result.valid);
  EXPECT_EQ(result.trees.count, 1u);
  EXPECT_FALSE(result.trees.saturated);
  ASSERT_TRUE(CheckTree(*grammar_, result.tree).ok());
  EXPECT_EQ(result.tree.Leaves(), Ids("catch dribble dribble shoot"));
  const std::string text = FormatTree(*grammar_, result.tree);
  EXPECT_EQ(text.substr(0, text.find('\n')), "SA -> Attacks");
  EXPECT_NE(text.find("    Ball -> Catch Pivot Dribble\n"), std::string::npos) << text;
  EXPECT_NE(text.find("shoot  [4]"), std::string::npos) << text;
}

TEST_F(Basketball, DefenceLeavesCarryTheirMark) {
  ParseResult result = ParseWithTree(*parser_, Ids("run guard walk"), Sym("SD"));
  ASSERT_TRUE(result.valid);
  uint32_t leaf = 0;
  while (result.tree.nodes[leaf].production >= 0) ++leaf;
  EXPECT_EQ(grammar_->symbol_name(result.tree.nodes[leaf].symbol), "run");
  EXPECT_EQ(result.tree.LeafMark(*grammar_, leaf), "dagger");
  // With any start, "run" alone is both an attacker's move and a defender's: two trees.
  ParseResult any = ParseWithTree(*parser_, Ids("run"));
  EXPECT_EQ(any.trees.count, 2u);
}

TEST_F(Basketball, LongTakesParseInLinearTime) {
  // 20,000 moves then an attack: right recursion through Moves and Dribbles. Without Leo's memo
  // this is ~2·10^8 completions; with it, a few per symbol (checked by the item count).
  std::vector<SymbolId> input(20000, Sym("run"));
  for (int i = 0; i < 5000; ++i) input.push_back(i == 0 ? Sym("catch") : Sym("dribble"));
  input.push_back(Sym("shoot"));
  EXPECT_TRUE(parser_->Recognize(input, Sym("SA")));
  size_t items = 0;
  for (uint32_t i = 0; i < parser_->set_count(); ++i) items += parser_->set(i).size();
  EXPECT_LT(items, 40 * input.size());
}

TEST_F(Basketball, DeterminismReport) {
  DeterminismReport report = AnalyzeDeterminism(*grammar_);
  EXPECT_FALSE(report.ll1);  // Moves -> Move | Move Moves share their first terminals
  bool moves_conflict = false;
  for (const GrammarConflict& c : report.ll1_conflicts) {
    moves_conflict |= c.text.find("'Moves -> Move' and 'Moves -> Move Moves'") != std::string::npos;
  }
  EXPECT_TRUE(moves_conflict);
  ASSERT_EQ(report.lr1.size(), 3u);
  EXPECT_TRUE(report.lr1[0].lr1) << (report.lr1[0].conflicts.empty()
                                         ? ""
                                         : report.lr1[0].conflicts[0].text);
  EXPECT_TRUE(report.lr1[1].lr1) << (report.lr1[1].conflicts.empty()
                                         ? ""
                                         : report.lr1[1].conflicts[0].text);
  // SA and SD both derive "run": the union of the starts is ambiguous, so not LR(1).
  EXPECT_FALSE(report.lr1[2].lr1);
}

TEST(Determinism, FindsTheConflictsOfAnAmbiguousGrammar) {
  Grammar g = test::GrammarFromText("start E\nE -> E plus E | a\n");
  DeterminismReport report = AnalyzeDeterminism(g);
  EXPECT_FALSE(report.ll1);
  ASSERT_EQ(report.lr1.size(), 1u);
  EXPECT_FALSE(report.lr1[0].lr1);
  ASSERT_FALSE(report.lr1[0].conflicts.empty());
  EXPECT_EQ(report.lr1[0].conflicts[0].kind, GrammarConflict::Kind::kShiftReduce);
  EXPECT_NE(report.lr1[0].conflicts[0].text.find("on plus"), std::string::npos)
      << report.lr1[0].conflicts[0].text;
}

TEST(Determinism, Ll1GrammarIsBoth) {
  Grammar g = test::GrammarFromText("start S\nS -> a S | b\n");
  DeterminismReport report = AnalyzeDeterminism(g);
  EXPECT_TRUE(report.ll1);
  EXPECT_TRUE(report.lr1[0].lr1);
}

TEST(Earley, CountsTreesOfAmbiguousGrammars) {
  Grammar g = test::GrammarFromText("start E\nE -> E plus E | a\n");
  EarleyParser parser(g);
  auto ids = [&](int operands) {
    std::vector<SymbolId> v;
    for (int i = 0; i < operands; ++i) {
      if (i) v.push_back(g.find_symbol("plus"));
      v.push_back(g.find_symbol("a"));
    }
    return v;
  };
  // Catalan numbers: 1, 1, 2, 5, 14, 42.
  const uint64_t catalan[] = {1, 1, 2, 5, 14, 42};
  for (int n = 1; n <= 6; ++n) {
    ParseResult r = ParseWithTree(parser, ids(n));
    ASSERT_TRUE(r.valid);
    EXPECT_EQ(r.trees.count, catalan[n - 1]) << n << " operands";
    EXPECT_TRUE(CheckTree(g, r.tree).ok());
    EXPECT_EQ(r.tree.Leaves(), ids(n));
  }
}

TEST(Earley, InfinitelyAmbiguousGrammarSaturates) {
  Grammar g = test::GrammarFromText("start S\nS -> S | a\n");
  EarleyParser parser(g);
  std::vector<SymbolId> input{g.find_symbol("a")};
  ParseResult r = ParseWithTree(parser, input);
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.trees.saturated);
  EXPECT_TRUE(CheckTree(g, r.tree).ok());
}

// Random single-symbol mutations of valid strings: the Earley parser and the brute-force
// recogniser agree on every one, for grammars with ε, left and right recursion and ambiguity.
void ExpectAgreement(const Grammar& g, uint64_t seed) {
  EarleyParser parser(g);
  std::mt19937_64 rng(seed);
  const uint32_t terminals = g.terminal_count();
  int valid = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<SymbolId> input(rng() % 13);
    for (SymbolId& s : input) s = static_cast<SymbolId>(rng() % terminals);
    for (int mutation = 0; mutation < 4; ++mutation) {
      for (SymbolId start : g.starts()) {
        bool earley = parser.Recognize(input, start);
        bool brute = test::BruteForceRecognize(g, input, start);
        ASSERT_EQ(earley, brute) << "seed " << seed << " input '" << JoinActions(g, input) << "'";
        valid += earley;
        ParseResult r = ParseWithTree(parser, input, start);
        ASSERT_EQ(r.valid, brute);
        if (r.valid) {
          Status tree = CheckTree(g, r.tree);
          ASSERT_TRUE(tree.ok()) << tree.error().message << " for '" << JoinActions(g, input)
                                 << "'\n"
                                 << FormatTree(g, r.tree);
        }
      }
      if (!input.empty()) input[rng() % input.size()] = static_cast<SymbolId>(rng() % terminals);
    }
  }
  EXPECT_GT(valid, 0);
}

TEST(Earley, AgreesWithBruteForceOnTrickyGrammars) {
  ExpectAgreement(test::GrammarFromText("start E\nE -> E plus E | E times E | a | ε\n"), 1);
  ExpectAgreement(test::GrammarFromText("start S\nS -> A S B | ε | c\nA -> a | ε\nB -> b | A A\n"),
                  2);
  ExpectAgreement(test::GrammarFromText("start S\nS -> S S | a | S b | ε\n"), 3);
  ExpectAgreement(test::GrammarFromText("start L\nL -> L a | R\nR -> b R | b\n"), 4);
}

TEST_F(Basketball, AgreesWithBruteForceOnMutationsOfDerivations) {
  // Valid strings come from the grammar itself (random derivations are tested in
  // derivation_test); here: mutate known-valid SA strings one symbol at a time.
  const std::vector<std::string> seeds = {
      "catch dribble dribble shoot", "walk run catch pivot_left fake_shot pass run hold layup",
      "feint run catch dribble pivot_right pass walk idle catch shoot",
      "guard run block push walk"};
  std::mt19937_64 rng(7);
  for (const std::string& text : seeds) {
    std::vector<SymbolId> input = Ids(text);
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<SymbolId> mutated = input;
      mutated[rng() % mutated.size()] = static_cast<SymbolId>(rng() % grammar_->terminal_count());
      for (SymbolId start : grammar_->starts()) {
        ASSERT_EQ(parser_->Recognize(mutated, start),
                  test::BruteForceRecognize(*grammar_, mutated, start))
            << JoinActions(*grammar_, mutated);
      }
    }
  }
}

}  // namespace
}  // namespace mogra
