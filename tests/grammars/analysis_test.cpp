// The grammar tables (nullable, FIRST, shortest lengths, FOLLOW) and the determinism report
// against naive reference implementations on random grammars, and the bounds on hostile ones
// (issue 16): `a | a | …` ×200,000, 8,000 distinct recursive alternatives, a chain of 20,000
// nonterminals, size limits, repeated start symbols.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>

#include "grammars/determinism.h"
#include "grammars/mg_reader.h"
#include "tests/grammars/brute_force.h"

namespace mogra {
namespace {

// ---- naive references: round-robin fixpoints and the textbook canonical LR(1) ------------

struct NaiveTables {
  std::vector<uint8_t> nullable;
  std::vector<std::set<SymbolId>> first, follow;  // follow: per nonterminal, terminal_count() = end
  std::vector<uint64_t> min_length;
};

NaiveTables Naive(const Grammar& g) {
  const uint32_t n = g.symbol_count(), t0 = g.terminal_count();
  NaiveTables t{std::vector<uint8_t>(n, 0), std::vector<std::set<SymbolId>>(n),
                std::vector<std::set<SymbolId>>(n), std::vector<uint64_t>(n, UINT64_MAX)};
  for (SymbolId s = 0; s < t0; ++s) t.first[s] = {s}, t.min_length[s] = 1;
  for (bool changed = true; changed;) {
    changed = false;
    for (const Production& p : g.productions()) {
      bool all = true;
      uint64_t length = 0;
      for (SymbolId s : g.rhs(p)) {
        if (all) {
          for (SymbolId f : t.first[s]) changed |= t.first[p.lhs].insert(f).second;
        }
        all = all && t.nullable[s];
        length = t.min_length[s] == UINT64_MAX || length == UINT64_MAX ? UINT64_MAX
                                                                       : length + t.min_length[s];
      }
      if (all && !t.nullable[p.lhs]) t.nullable[p.lhs] = 1, changed = true;
      if (length < t.min_length[p.lhs]) t.min_length[p.lhs] = length, changed = true;
    }
  }
  for (SymbolId s : g.starts()) t.follow[s].insert(t0);
  for (bool changed = true; changed;) {
    changed = false;
    for (uint32_t q = 0; q < g.user_production_count(); ++q) {
      auto rhs = g.rhs(q);
      for (size_t d = 0; d < rhs.size(); ++d) {
        if (g.is_terminal(rhs[d])) continue;
        bool nullable_rest = true;
        for (size_t e = d + 1; e < rhs.size() && nullable_rest; ++e) {
          for (SymbolId f : t.first[rhs[e]]) changed |= t.follow[rhs[d]].insert(f).second;
          nullable_rest = t.nullable[rhs[e]];
        }
        if (nullable_rest) {
          for (SymbolId f : std::set<SymbolId>(t.follow[g.productions()[q].lhs]))
            changed |= t.follow[rhs[d]].insert(f).second;
        }
      }
    }
  }
  return t;
}

// (kind, productions, lookaheads) of a conflict, for comparing reports.
using ConflictKey = std::tuple<int, std::vector<uint32_t>, std::vector<SymbolId>>;
std::set<ConflictKey> Keys(const std::vector<GrammarConflict>& conflicts) {
  std::set<ConflictKey> keys;
  for (const GrammarConflict& c : conflicts)
    keys.insert({static_cast<int>(c.kind), c.productions, c.lookaheads});
  return keys;
}

// LL(1) table cells with two or more alternatives, merged over lookaheads with equal sets.
std::set<ConflictKey> NaiveLl1(const Grammar& g, const NaiveTables& t) {
  std::map<std::tuple<int, std::vector<uint32_t>>, std::vector<SymbolId>> cells;
  for (SymbolId a = g.terminal_count(); a < g.user_symbol_count(); ++a) {
    for (SymbolId la = 0; la <= g.terminal_count(); ++la) {
      std::vector<uint32_t> predicted;
      bool via_follow = false;
      for (uint32_t q : g.productions_of(a)) {
        bool nullable = true, predicts = false;
        for (SymbolId s : g.rhs(q)) {
          predicts |= t.first[s].count(la) > 0;
          nullable = nullable && t.nullable[s];
          if (!nullable) break;
        }
        if (nullable && t.follow[a].count(la)) predicts = true, via_follow = true;
        if (predicts) predicted.push_back(q);
      }
      if (predicted.size() > 1) cells[{via_follow ? 1 : 0, predicted}].push_back(la);
    }
  }
  std::set<ConflictKey> keys;
  for (const auto& [key, lookaheads] : cells)
    keys.insert({std::get<0>(key), std::get<1>(key), lookaheads});
  return keys;
}

// The textbook canonical LR(1) collection over (dotted production, lookahead) items.
struct NaiveLr1 {
  size_t states = 0;
  std::set<ConflictKey> conflicts;
};
NaiveLr1 NaiveCanonical(const Grammar& g, SymbolId start, const NaiveTables& t) {
  using Item = std::tuple<uint32_t, uint32_t, SymbolId>;  // production, dot, lookahead
  const SymbolId end = g.terminal_count();
  const auto next = [&](const Item& i) {
    auto rhs = g.rhs(std::get<0>(i));
    return std::get<1>(i) < rhs.size() ? rhs[std::get<1>(i)] : kNoSymbol;
  };
  const auto closure = [&](std::set<Item> items) {
    for (bool changed = true; changed;) {
      changed = false;
      for (const Item& i : std::set<Item>(items)) {
        const SymbolId b = next(i);
        if (b == kNoSymbol || g.is_terminal(b)) continue;
        auto rhs = g.rhs(std::get<0>(i));
        std::set<SymbolId> lookaheads;
        bool nullable = true;
        for (size_t e = std::get<1>(i) + 1; e < rhs.size() && nullable; ++e) {
          lookaheads.insert(t.first[rhs[e]].begin(), t.first[rhs[e]].end());
          nullable = t.nullable[rhs[e]];
        }
        if (nullable) lookaheads.insert(std::get<2>(i));
        for (uint32_t q : g.productions_of(b))
          for (SymbolId la : lookaheads) changed |= items.insert({q, 0u, la}).second;
      }
    }
    return items;
  };
  std::set<Item> first;
  for (uint32_t p : g.productions_of(g.augmented_start(start))) first.insert({p, 0u, end});
  std::vector<std::set<Item>> kernels{first};
  std::set<std::set<Item>> seen{first};
  std::map<std::tuple<int, std::vector<uint32_t>>, std::set<SymbolId>> found;
  for (size_t s = 0; s < kernels.size(); ++s) {
    const std::set<Item> state = closure(kernels[s]);
    for (SymbolId la = 0; la <= end; ++la) {
      std::set<uint32_t> reduces, shifts;
      for (const Item& i : state) {
        if (next(i) == kNoSymbol && std::get<2>(i) == la) reduces.insert(std::get<0>(i));
        if (la < end && next(i) == la) shifts.insert(std::get<0>(i));
      }
      if (reduces.size() > 1)
        found[{static_cast<int>(GrammarConflict::Kind::kReduceReduce),
               std::vector<uint32_t>(reduces.begin(), reduces.end())}]
            .insert(la);
      if (!reduces.empty() && !shifts.empty()) {
        std::set<uint32_t> both = reduces;
        both.insert(shifts.begin(), shifts.end());
        found[{static_cast<int>(GrammarConflict::Kind::kShiftReduce),
               std::vector<uint32_t>(both.begin(), both.end())}]
            .insert(la);
      }
    }
    std::map<SymbolId, std::set<Item>> gotos;
    for (const Item& i : state) {
      if (next(i) != kNoSymbol)
        gotos[next(i)].insert({std::get<0>(i), std::get<1>(i) + 1, std::get<2>(i)});
    }
    for (auto& [symbol, kernel] : gotos) {
      if (seen.insert(kernel).second) kernels.push_back(kernel);
    }
  }
  NaiveLr1 out{kernels.size(), {}};
  for (const auto& [key, lookaheads] : found)
    out.conflicts.insert({std::get<0>(key), std::get<1>(key),
                          std::vector<SymbolId>(lookaheads.begin(), lookaheads.end())});
  return out;
}

// A random grammar: nonterminals N0…, terminals a, b, c…; every nonterminal gets a terminal-only
// alternative so that most grammars build.
std::string RandomGrammarText(std::mt19937& random) {
  std::uniform_int_distribution<int> nonterminals(1, 5), terminals(1, 4), alternatives(1, 4),
      length(0, 3);
  const int n = nonterminals(random), t = terminals(random);
  std::string text = "start N0" + std::string(n > 2 && random() % 3 == 0 ? " N1" : "") + "\n";
  for (int a = 0; a < n; ++a) {
    text += "N" + std::to_string(a) + " ->";
    const int alts = alternatives(random);
    for (int k = 0; k < alts; ++k) {
      if (k) text += " |";
      const int len = length(random);
      if (len == 0) text += " ε";
      for (int i = 0; i < len; ++i) {
        if (random() % 2) {
          text += " N" + std::to_string(random() % n);
        } else {
          text += " " + std::string(1, static_cast<char>('a' + random() % t));
        }
      }
    }
    text += " | " + std::string(1, static_cast<char>('a' + random() % t)) + "\n";
  }
  return text;
}

TEST(GrammarTables, AgreeWithNaiveFixpointsOnRandomGrammars) {
  std::mt19937 random(16);
  int built = 0;
  for (int round = 0; round < 400; ++round) {
    const std::string text = RandomGrammarText(random);
    auto raw = ParseGrammar(text, "random.mg");
    ASSERT_TRUE(raw.ok()) << text << raw.error().message;
    auto g = Grammar::Build(*raw);
    if (!g.ok()) continue;  // unreachable symbols and the like
    ++built;
    const NaiveTables t = Naive(*g);
    const std::vector<uint64_t> follow = FollowSets(*g);
    const uint32_t words = FollowWords(*g);
    for (SymbolId s = 0; s < g->symbol_count(); ++s) {
      EXPECT_EQ(g->nullable(s), t.nullable[s] != 0) << text << g->symbol_name(s);
      EXPECT_EQ(g->min_length(s), t.min_length[s]) << text << g->symbol_name(s);
      for (SymbolId a = 0; a < g->terminal_count(); ++a)
        EXPECT_EQ(g->first_contains(s, a), t.first[s].count(a) > 0) << text << g->symbol_name(s);
      if (g->is_terminal(s) || s >= g->user_symbol_count()) continue;
      for (SymbolId a = 0; a <= g->terminal_count(); ++a) {
        const uint64_t* row = &follow[static_cast<size_t>(s - g->terminal_count()) * words];
        EXPECT_EQ(((row[a / 64] >> (a % 64)) & 1) != 0, t.follow[s].count(a) > 0)
            << text << g->symbol_name(s);
      }
    }
    const DeterminismReport report = AnalyzeDeterminism(*g);
    EXPECT_EQ(Keys(report.ll1_conflicts), NaiveLl1(*g, t)) << text;
    EXPECT_EQ(report.ll1_conflict_count, report.ll1_conflicts.size());
    for (const auto& lr : report.lr1) {
      if (lr.start == kNoSymbol) continue;
      const NaiveLr1 naive = NaiveCanonical(*g, lr.start, t);
      EXPECT_EQ(lr.states, naive.states) << text;
      EXPECT_EQ(Keys(lr.conflicts), naive.conflicts) << text;
      EXPECT_EQ(lr.lr1, naive.conflicts.empty()) << text;
    }
  }
  EXPECT_GT(built, 150);
}

std::string Alternatives(size_t n, const std::string& each, const std::string& last = "") {
  std::string text = "start S\nS -> ";
  for (size_t i = 0; i < n; ++i) text += (i ? " | " : "") + each;
  return text + last + "\n";
}

TEST(Determinism, TwoHundredThousandEqualAlternativesAreOneConflict) {
  const std::string text = Alternatives(200000, "a");
  auto raw = ParseGrammar(text, "same.mg");
  ASSERT_TRUE(raw.ok());
  auto g = Grammar::Build(*raw);
  ASSERT_TRUE(g.ok()) << g.error().message;
  const DeterminismReport report = AnalyzeDeterminism(*g);
  ASSERT_EQ(report.ll1_conflicts.size(), 1u);
  EXPECT_EQ(report.ll1_conflicts[0].productions.size(), kMaxListedProductions);
  EXPECT_EQ(report.ll1_conflicts[0].more_productions, 200000u - kMaxListedProductions);
  EXPECT_NE(report.ll1_conflicts[0].text.find("and 199980 more all start with a"),
            std::string::npos)
      << report.ll1_conflicts[0].text;
  ASSERT_EQ(report.lr1.size(), 1u);
  EXPECT_TRUE(report.lr1[0].skipped.empty()) << report.lr1[0].skipped;
  EXPECT_EQ(report.lr1[0].conflict_count, 1u);
  EXPECT_EQ(report.lr1[0].conflicts[0].kind, GrammarConflict::Kind::kReduceReduce);
  EXPECT_EQ(report.lr1[0].conflicts[0].more_productions, 200000u - kMaxListedProductions);
}

TEST(Determinism, AnExplodingCollectionIsSkippedAndSaysSo) {
  std::string text = "start S\nS -> ε";
  for (int i = 0; i < 8000; ++i) text += " | t" + std::to_string(i) + " S";
  auto raw = ParseGrammar(text + "\n", "distinct.mg");
  ASSERT_TRUE(raw.ok());
  auto g = Grammar::Build(*raw);
  ASSERT_TRUE(g.ok()) << g.error().message;
  const DeterminismReport report = AnalyzeDeterminism(*g);
  EXPECT_TRUE(report.ll1);
  ASSERT_EQ(report.lr1.size(), 1u);
  EXPECT_FALSE(report.lr1[0].lr1);
  EXPECT_NE(report.lr1[0].skipped.find("items"), std::string::npos) << report.lr1[0].skipped;
  // Small limits stop early on states too.
  DeterminismLimits tight;
  tight.max_states = 100;
  const DeterminismReport stopped = AnalyzeDeterminism(*g, tight);
  EXPECT_EQ(stopped.lr1[0].skipped, "more than 100 states");
}

TEST(GrammarBuild, ALongChainOfNonterminalsIsLinear) {
  std::string text = "start N0\n";
  for (int i = 0; i < 20000; ++i)
    text += "N" + std::to_string(i) + " -> a N" + std::to_string(i + 1) + " | b\n";
  text += "N20000 -> a\n";
  auto raw = ParseGrammar(text, "chain.mg");
  ASSERT_TRUE(raw.ok());
  auto g = Grammar::Build(*raw);
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_EQ(g->min_length(g->find_symbol("N0")), 1u);
  EXPECT_EQ(g->min_length(g->find_symbol("N20000")), 1u);
  const DeterminismReport report = AnalyzeDeterminism(*g);
  EXPECT_TRUE(report.ll1);
}

TEST(GrammarBuild, ExponentialShortestLengthsSaturate) {
  // N_i -> N_{i+1} N_{i+1}: N0 derives 2^40 symbols at the least.
  std::string text = "start N0\n";
  for (int i = 0; i < 40; ++i)
    text += "N" + std::to_string(i) + " -> N" + std::to_string(i + 1) + " N" +
            std::to_string(i + 1) + "\n";
  text += "N40 -> a\n";
  auto g = Grammar::Build(*ParseGrammar(text, "doubling.mg"));
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->min_length(g->find_symbol("N0")), UINT32_MAX - 1);
  EXPECT_EQ(g->min_length(g->find_symbol("N40")), 1u);
}

TEST(GrammarBuild, SizeLimitsAreErrorsWithTheirLine) {
  std::string text = "start S\nS -> ε";
  for (uint32_t i = 0; i <= kMaxGrammarTerminals; ++i) text += " | t" + std::to_string(i);
  auto g = Grammar::Build(*ParseGrammar(text + "\n", "many.mg"));
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().message.find("many.mg:2:"), std::string::npos) << g.error().message;
  EXPECT_NE(g.error().message.find("more than 8192 terminals"), std::string::npos)
      << g.error().message;
}

TEST(GrammarBuild, RepeatedStartSymbolIsAnError) {
  auto g = Grammar::Build(*ParseGrammar("start SA SD\nstart SA\nSA -> a\nSD -> b\n", "dup.mg"));
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error().message,
            "dup.mg:2:7: start symbol 'SA' listed twice (first at line 1, column 7)");
}

}  // namespace
}  // namespace mogra
