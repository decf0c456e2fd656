#include "brute_force.h"

#include <gtest/gtest.h>

#include "grammars/mg_reader.h"

namespace mogra::test {

bool BruteForceRecognize(const Grammar& g, std::span<const SymbolId> input, SymbolId start) {
  const size_t n = input.size(), width = n + 1;
  std::vector<uint8_t> derives(static_cast<size_t>(g.symbol_count()) * width * width, 0);
  auto at = [&](SymbolId s, size_t i, size_t j) -> uint8_t& {
    return derives[(s * width + i) * width + j];
  };
  for (size_t i = 0; i < n; ++i) {
    if (input[i] != kNoSymbol) at(input[i], i, i + 1) = 1;
  }
  // Whether rhs can derive input[i, j): positions reachable after each symbol.
  auto production_derives = [&](uint32_t p, size_t i, size_t j) {
    std::vector<uint8_t> reach(width, 0), next(width, 0);
    reach[i] = 1;
    for (SymbolId s : g.rhs(p)) {
      std::fill(next.begin(), next.end(), 0);
      for (size_t a = i; a <= j; ++a) {
        if (!reach[a]) continue;
        for (size_t b = a; b <= j; ++b) {
          if (at(s, a, b)) next[b] = 1;
        }
      }
      reach.swap(next);
    }
    return reach[j] != 0;
  };
  for (size_t length = 0; length <= n; ++length) {
    for (bool changed = true; changed;) {
      changed = false;
      for (size_t i = 0; i + length <= n; ++i) {
        for (uint32_t p = 0; p < g.productions().size(); ++p) {
          uint8_t& cell = at(g.productions()[p].lhs, i, i + length);
          if (!cell && production_derives(p, i, i + length)) cell = 1, changed = true;
        }
      }
    }
  }
  return at(g.augmented_start(start), 0, n) != 0;
}

Grammar GrammarFromText(const char* text) {
  auto raw = ParseGrammar(text, "test.mg");
  EXPECT_TRUE(raw.ok()) << (raw.ok() ? "" : raw.error().message);
  auto grammar = Grammar::Build(raw.value());
  EXPECT_TRUE(grammar.ok()) << (grammar.ok() ? "" : grammar.error().message);
  return std::move(grammar.value());
}

}  // namespace mogra::test
