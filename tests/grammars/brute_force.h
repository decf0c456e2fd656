// A brute-force recogniser for the tests, independent of the Earley parser: a CYK-style table
// derives[symbol][i][j] over every span, filled by increasing span length with a fixpoint per
// length (ε and unit productions let a symbol's span depend on others' of the same length).
// O(n³·|G|); only for short strings.
#pragma once

#include <span>
#include <vector>

#include "grammars/grammar.h"

namespace mogra::test {

bool BruteForceRecognize(const Grammar& grammar, std::span<const SymbolId> input, SymbolId start);

// A grammar from inline .mg text; fails the test on error.
Grammar GrammarFromText(const char* text);

}  // namespace mogra::test
