// Random derivation: every derived string parses, with exactly one tree when the grammar is
// unambiguous, its length lies in the bounds, and the reported probability is the exact
// probability of the tree (checked against the empirical frequency and LogProbability).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "brute_force.h"
#include "grammars/derivation.h"
#include "grammars/earley.h"
#include "grammars/mg_reader.h"

namespace mogra {
namespace {

const std::string kGrammars = MOGRA_GRAMMARS_DIR;

Grammar Load(const char* name) {
  auto grammar = LoadGrammar(kGrammars + "/" + name);
  EXPECT_TRUE(grammar.ok()) << grammar.error().message;
  return std::move(grammar.value());
}

TEST(Derivation, EveryBasketballDerivationParsesWithOneTree) {
  Grammar g = Load("basketball.mg");
  RandomDeriver deriver(g, 64);
  EarleyParser parser(g);
  std::mt19937_64 rng(2016);
  for (SymbolId start : g.starts()) {
    for (int trial = 0; trial < 300; ++trial) {
      LengthBounds bounds{static_cast<uint32_t>(trial % 5), static_cast<uint32_t>(5 + trial % 40)};
      double log_p = 0.0;
      auto tree = deriver.Derive(start, bounds, rng, &log_p);
      if (!tree.ok()) {
        // SD derives no empty string: only the bounds that exclude every length may fail.
        ASSERT_EQ(tree.error().code, ErrorCode::kInvalidInput);
        continue;
      }
      ASSERT_TRUE(CheckTree(g, tree.value()).ok());
      std::vector<SymbolId> leaves = tree->Leaves();
      EXPECT_GE(leaves.size(), bounds.min);
      EXPECT_LE(leaves.size(), bounds.max);
      ParseResult parsed = ParseWithTree(parser, leaves, start);
      ASSERT_TRUE(parsed.valid) << JoinActions(g, leaves);
      // The basketball grammar is unambiguous for each start symbol: the parser finds exactly
      // the derivation's tree.
      EXPECT_EQ(parsed.trees.count, 1u) << JoinActions(g, leaves);
      EXPECT_EQ(parsed.tree.nodes.size(), tree->nodes.size());
      EXPECT_NEAR(deriver.LogProbability(tree.value(), 0, bounds), log_p, 1e-9);
    }
  }
}

TEST(Derivation, ProbabilitiesMatchFrequencies) {
  // S -> a S | b | ε, lengths 0..3: enumerate the trees' frequencies and compare with exp(log_p).
  Grammar g = test::GrammarFromText("start S\nS -> a S | b | ε\n");
  RandomDeriver deriver(g, 8);
  std::mt19937_64 rng(11);
  std::map<std::string, std::pair<int, double>> seen;
  const int draws = 40000;
  for (int i = 0; i < draws; ++i) {
    double log_p = 0.0;
    auto tree = deriver.Derive(kNoSymbol, {0, 3}, rng, &log_p);
    ASSERT_TRUE(tree.ok());
    auto& entry = seen[JoinActions(g, tree->Leaves()) + "/" + std::to_string(tree->nodes.size())];
    ++entry.first;
    entry.second = std::exp(log_p);
  }
  double total = 0.0;
  for (const auto& [key, entry] : seen) {
    const double expected = entry.second * draws;
    EXPECT_NEAR(entry.first, expected, 5 * std::sqrt(expected) + 1) << key;
    total += entry.second;
  }
  EXPECT_NEAR(total, 1.0, 1e-9);  // every possible tree was drawn: probabilities sum to one
}

TEST(Derivation, RegenerateReplacesOneSubtree) {
  Grammar g = Load("basketball.mg");
  RandomDeriver deriver(g, 64);
  EarleyParser parser(g);
  std::mt19937_64 rng(5);
  const SymbolId sa = g.find_symbol("SA");
  for (int trial = 0; trial < 200; ++trial) {
    auto tree = deriver.Derive(sa, {4, 20}, rng);
    ASSERT_TRUE(tree.ok());
    // A random nonterminal node.
    std::vector<uint32_t> inner;
    for (uint32_t n = 0; n < tree->nodes.size(); ++n) {
      if (tree->nodes[n].production >= 0) inner.push_back(n);
    }
    const uint32_t node = inner[rng() % inner.size()];
    double log_p = 0.0;
    auto regenerated = deriver.Regenerate(tree.value(), node, {0, 10}, rng, &log_p);
    if (!regenerated.ok()) continue;  // e.g. a node whose symbol derives nothing in 0..10
    ASSERT_TRUE(CheckTree(g, regenerated.value()).ok());
    std::vector<SymbolId> leaves = regenerated->Leaves();
    EXPECT_TRUE(parser.Recognize(leaves, sa)) << JoinActions(g, leaves);
    // Outside the regenerated span, the string is unchanged.
    const ParseNode& old_node = tree->nodes[node];
    std::vector<SymbolId> before = tree->Leaves();
    for (uint32_t i = 0; i < old_node.begin; ++i) EXPECT_EQ(leaves[i], before[i]);
    const size_t tail = before.size() - old_node.end;
    for (size_t i = 0; i < tail; ++i)
      EXPECT_EQ(leaves[leaves.size() - 1 - i], before[before.size() - 1 - i]);
    // The new subtree sits at the same preorder index (everything before it is copied as is)
    // and its probability is what Regenerate reported.
    EXPECT_EQ(regenerated->nodes[node].symbol, old_node.symbol);
    EXPECT_NEAR(deriver.LogProbability(regenerated.value(), node, {0, 10}), log_p, 1e-9);
  }
}

TEST(Derivation, BoundsThatNoStringMeetsAreRejected) {
  Grammar g = Load("carry.mg");
  RandomDeriver deriver(g, 32);
  std::mt19937_64 rng(1);
  auto tree = deriver.Derive(kNoSymbol, {0, 1}, rng);  // S needs at least walk walk
  ASSERT_FALSE(tree.ok());
  EXPECT_EQ(tree.error().message, "'S' derives no string of length 0..1 (tabulated up to 32)");
  auto ok = deriver.Derive(kNoSymbol, {2, 2}, rng);
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(JoinActions(g, ok->Leaves()), "walk walk");
  EXPECT_EQ(ok->LeafMark(g, 1), "dagger");
}

TEST(Derivation, SameSeedSameTree) {
  Grammar g = Load("basketball.mg");
  RandomDeriver deriver(g);
  std::mt19937_64 a(99), b(99);
  auto ta = deriver.Derive(kNoSymbol, {1, 30}, a);
  auto tb = deriver.Derive(kNoSymbol, {1, 30}, b);
  ASSERT_TRUE(ta.ok() && tb.ok());
  EXPECT_EQ(ta->Leaves(), tb->Leaves());
}

}  // namespace
}  // namespace mogra
