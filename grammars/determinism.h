// Determinism report: is the grammar LL(1), is it LR(1), and if not, which productions conflict
// on which lookahead. The paper (§7) states that its basketball grammar is deterministic and
// LR(1); `mogra grammar check` prints what this analysis finds.
//
// LL(1): for each nonterminal, two alternatives conflict when their FIRST sets intersect, or when
// one is nullable and the other's FIRST meets FOLLOW of the nonterminal.
// LR(1): the canonical LR(1) collection (Knuth) of the grammar augmented with S' -> S for one
// start symbol; a state conflicts when a lookahead both shifts and reduces (shift/reduce) or
// reduces by two productions (reduce/reduce). A grammar with several start symbols is analysed
// once per start symbol; the analysis of "any start" is reported too, because validation of a
// take whose role is unknown parses from all of them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "grammars/grammar.h"

namespace mogra {

struct GrammarConflict {
  enum class Kind { kFirstFirst, kFirstFollow, kShiftReduce, kReduceReduce } kind;
  std::vector<uint32_t> productions;  // the conflicting productions (indices into productions())
  std::vector<SymbolId> lookaheads;   // terminals; terminal_count() stands for end of input
  std::string text;                   // one line for people
};

struct DeterminismReport {
  bool ll1 = true;
  std::vector<GrammarConflict> ll1_conflicts;
  struct LrResult {
    SymbolId start = kNoSymbol;  // kNoSymbol: any start symbol
    bool lr1 = true;
    uint32_t states = 0;
    std::vector<GrammarConflict> conflicts;
  };
  std::vector<LrResult> lr1;  // one per start symbol, then "any start"
};

// `max_states` bounds the canonical collection (it can grow exponentially for large grammars);
// when exceeded, the LR(1) result says so in its conflicts' text and lr1 is false.
DeterminismReport AnalyzeDeterminism(const Grammar& grammar, uint32_t max_states = 20000);

// FOLLOW sets of the grammar's own nonterminals over all start symbols, as a mask over
// terminal_count() + 1 columns (the last is end of input).
std::vector<uint8_t> FollowSets(const Grammar& grammar);

}  // namespace mogra
