// Determinism report: is the grammar LL(1), is it LR(1), and if not, which productions conflict
// on which lookahead. The paper (§7) states that its basketball grammar is deterministic and
// LR(1); `mogra grammar check` prints what this analysis finds.
//
// LL(1): the prediction table M[A, t] lists the alternatives of A predicted on lookahead t (t in
// FIRST of the alternative, or in FOLLOW(A) when the alternative derives ε); a cell with two or
// more alternatives is a conflict. Cells with the same alternatives are reported as one conflict
// on several lookaheads.
// LR(1): the canonical LR(1) collection (Knuth) of the grammar augmented with S' -> S for one
// start symbol; a state conflicts when a lookahead both shifts and reduces (shift/reduce) or
// reduces by two productions (reduce/reduce). A grammar with several start symbols is analysed
// once per start symbol; the analysis of "any start" is reported too, because validation of a
// take whose role is unknown parses from all of them.
//
// Bounded work on any grammar: the LL(1) table costs O(alternatives × terminals / 64); the LR(1)
// collection can grow exponentially, so it stops at DeterminismLimits and says so (`skipped`),
// which leaves validation (Earley, earley.h) unaffected. At most kMaxListedConflicts conflicts
// are listed per analysis and kMaxListedProductions productions per conflict; the counts cover
// all of them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "grammars/grammar.h"

namespace mogra {

inline constexpr size_t kMaxListedConflicts = 100;
inline constexpr size_t kMaxListedProductions = 20;

struct GrammarConflict {
  enum class Kind { kFirstFirst, kFirstFollow, kShiftReduce, kReduceReduce } kind;
  std::vector<uint32_t> productions;  // the conflicting productions (indices into productions())
  std::vector<SymbolId> lookaheads;   // terminals; terminal_count() stands for end of input
  uint32_t more_productions = 0;      // conflicting productions beyond the listed ones
  std::string text;                   // one line for people
};

// Per start symbol. Time: states, and items (a dotted production with its set of lookaheads)
// over all closures, each costing its lookahead set's words. Memory: the lookahead sets of one
// closure, and of all kernels, are each at most max_item_words 64-bit words (128 MB).
struct DeterminismLimits {
  uint32_t max_states = 20000;
  uint64_t max_items = 10000000;
  uint64_t max_item_word_operations = 200000000;
  uint64_t max_item_words = 16u << 20;
};

struct DeterminismReport {
  bool ll1 = true;
  std::vector<GrammarConflict> ll1_conflicts;  // the first kMaxListedConflicts
  uint64_t ll1_conflict_count = 0;
  struct LrResult {
    SymbolId start = kNoSymbol;  // kNoSymbol: any start symbol
    bool lr1 = true;             // false when skipped: not decided
    std::string skipped;         // why the collection was not finished ("more than 20000 states")
    uint32_t states = 0;         // built (when skipped: before stopping)
    std::vector<GrammarConflict> conflicts;  // the first kMaxListedConflicts
    uint64_t conflict_count = 0;
  };
  std::vector<LrResult> lr1;  // one per start symbol, then "any start"
};

DeterminismReport AnalyzeDeterminism(const Grammar& grammar, const DeterminismLimits& limits = {});

// FOLLOW sets of the grammar's own nonterminals over all start symbols, as bit sets of
// FollowWords(grammar) 64-bit words per nonterminal over terminal_count() + 1 columns (the last
// is end of input).
std::vector<uint64_t> FollowSets(const Grammar& grammar);
uint32_t FollowWords(const Grammar& grammar);

}  // namespace mogra
