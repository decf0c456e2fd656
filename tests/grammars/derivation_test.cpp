// Random derivation: every derived string parses, with exactly one tree when the grammar is
// unambiguous, its length lies in the bounds, and the reported probability is the exact
// probability of the tree (checked against the empirical frequency and LogProbability).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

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

// A production change keeps the paired children's subtrees verbatim, derives the others, and
// leaves a tree of the same start symbol whose string differs only inside the node's span.
TEST(Derivation, ChangeProductionKeepsPairedChildren) {
  Grammar g = Load("basketball.mg");
  RandomDeriver deriver(g, 64);
  EarleyParser parser(g);
  std::mt19937_64 rng(11);
  const SymbolId sa = g.find_symbol("SA");
  int changed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto tree = deriver.Derive(sa, {4, 20}, rng);
    ASSERT_TRUE(tree.ok());
    std::vector<uint32_t> changeable;
    for (uint32_t n = 0; n < tree->nodes.size(); ++n) {
      const ParseNode& node = tree->nodes[n];
      if (node.production >= 0 && g.productions_of(node.symbol).size() > 1) changeable.push_back(n);
    }
    if (changeable.empty()) continue;
    const uint32_t node = changeable[rng() % changeable.size()];
    const ParseNode old_node = tree->nodes[node];
    const auto productions = g.productions_of(old_node.symbol);
    uint32_t production = productions[rng() % productions.size()];
    if (production == static_cast<uint32_t>(old_node.production)) continue;
    // Pair each new child with the first unused old child of its symbol.
    const auto old_children = tree->children_of(node);
    const auto rhs = g.rhs(production);
    std::vector<int32_t> kept(rhs.size(), -1);
    std::vector<bool> used(old_children.size(), false);
    for (size_t d = 0; d < rhs.size(); ++d) {
      for (size_t o = 0; o < old_children.size(); ++o) {
        if (!used[o] && tree->nodes[old_children[o]].symbol == rhs[d]) {
          kept[d] = static_cast<int32_t>(o);
          used[o] = true;
          break;
        }
      }
    }
    auto result = deriver.ChangeProduction(tree.value(), node, production, kept, {0, 6}, rng);
    if (!result.ok()) continue;  // a fresh child that derives nothing of length 0..6
    ++changed;
    ASSERT_TRUE(CheckTree(g, result.value()).ok());
    const std::vector<SymbolId> before = tree->Leaves(), after = result->Leaves();
    EXPECT_TRUE(parser.Recognize(after, sa)) << JoinActions(g, after);
    const ParseNode& new_node = result->nodes[node];
    EXPECT_EQ(new_node.symbol, old_node.symbol);
    EXPECT_EQ(new_node.production, static_cast<int32_t>(production));
    EXPECT_EQ(new_node.begin, old_node.begin);
    for (uint32_t i = 0; i < old_node.begin; ++i) EXPECT_EQ(after[i], before[i]);
    for (size_t i = 0; i < before.size() - old_node.end; ++i)
      EXPECT_EQ(after[after.size() - 1 - i], before[before.size() - 1 - i]);
    // Every kept child carries its old leaves and its old shape.
    const auto new_children = result->children_of(node);
    for (size_t d = 0; d < rhs.size(); ++d) {
      if (kept[d] < 0) continue;
      const ParseNode& o = tree->nodes[old_children[static_cast<size_t>(kept[d])]];
      const ParseNode& n = result->nodes[new_children[d]];
      ASSERT_EQ(n.end - n.begin, o.end - o.begin);
      for (uint32_t i = 0; i < n.end - n.begin; ++i)
        EXPECT_EQ(after[n.begin + i], before[o.begin + i]);
      EXPECT_EQ(n.production, o.production);
    }
  }
  EXPECT_GT(changed, 50);
}

TEST(Derivation, ChangeProductionRejectsAMismatchedRequest) {
  Grammar g = Load("basketball.mg");
  RandomDeriver deriver(g, 64);
  std::mt19937_64 rng(3);
  auto tree = deriver.Derive(g.find_symbol("SA"), {4, 12}, rng);
  ASSERT_TRUE(tree.ok());
  // The root with a production of another symbol.
  uint32_t foreign = 0;
  while (g.productions()[foreign].lhs == tree->nodes[0].symbol) ++foreign;
  std::vector<int32_t> none(g.rhs(foreign).size(), -1);
  auto result = deriver.ChangeProduction(tree.value(), 0, foreign, none, {0, 6}, rng);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidInput);
  // The right production with the wrong number of pairings.
  const uint32_t own = static_cast<uint32_t>(tree->nodes[0].production);
  std::vector<int32_t> too_many(g.rhs(own).size() + 1, -1);
  result = deriver.ChangeProduction(tree.value(), 0, own, too_many, {0, 6}, rng);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidInput);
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

// X -> X X | ε derives the empty string through trees of unbounded size (a critical branching
// process). Each derivation either ends with a valid tree or is refused with the bounds in the
// message: never a stack overflow or an unbounded allocation (the grammar fuzzer's finding,
// tests/fuzz/grammar/deep_epsilon_cycle.mg).
TEST(Derivation, AnEmptyCycleIsBoundedNotUnbounded) {
  auto raw = ParseGrammar("S -> X a\nX -> X X | eps\n", "cycle.mg");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  auto g = Grammar::Build(*raw);
  ASSERT_TRUE(g.ok()) << g.error().message;
  RandomDeriver deriver(*g, 8);
  int refused = 0, derived = 0;
  for (uint64_t seed = 1; seed <= 400; ++seed) {
    std::mt19937_64 rng(seed);
    auto tree = deriver.Derive(kNoSymbol, {1, 1}, rng);
    if (tree.ok()) {
      ++derived;
      EXPECT_EQ(JoinActions(*g, tree->Leaves()), "a");
      EXPECT_LE(tree->nodes.size(), 65536u + 4096u * 2u);
    } else {
      ++refused;
      EXPECT_NE(
          tree.error().message.find("kept choosing itself (more than 4096 levels or 65536 nodes)"),
          std::string::npos)
          << tree.error().message;
    }
  }
  // With these seeds, 397 derive and 3 reach the bounds (seeded, so fixed).
  EXPECT_EQ(derived, 397);
  EXPECT_EQ(refused, 3);
}

}  // namespace
}  // namespace mogra
