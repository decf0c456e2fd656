// Random derivation: strings, with their parse trees, drawn from a grammar with length bounds
// and a seeded RNG. Synthesis's structural proposal Q_S (paper §5) regenerates a subtree with
// Regenerate and needs the probability of the move and of its reverse: LogProbability gives the
// exact probability that Derive (or Regenerate) produces a given subtree.
//
// The process, for a nonterminal A and bounds [min, max]:
//   1. choose the length L uniformly among the lengths in [min, max] that A can derive;
//   2. choose a production of A uniformly among those that can derive exactly L symbols;
//   3. split L over the production's right-hand side left to right: for each symbol, choose its
//      length uniformly among the values that leave the rest of the right-hand side feasible;
//   4. recurse into each nonterminal child with its exact length.
// Every choice is uniform over feasible options, so the probability of a tree is the product of
// 1 / (number of options) over the choices that produced it.
//
// Lengths are tabulated up to `max_length` at construction (O(dotted rules × max_length²)).
#pragma once

#include <cstdint>
#include <random>
#include <span>

#include "core/result.h"
#include "grammars/grammar.h"
#include "grammars/parse_tree.h"

namespace mogra {

struct LengthBounds {
  uint32_t min = 0, max = 32;  // terminals in the derived string
};

class RandomDeriver {
 public:
  // `grammar` must outlive the deriver. Lengths above `max_length` are never generated.
  RandomDeriver(const Grammar& grammar, uint32_t max_length = 256);

  uint32_t max_length() const { return max_length_; }
  // Whether `symbol` derives a string of exactly `length` terminals.
  bool Feasible(SymbolId symbol, uint32_t length) const;

  // A random tree rooted at `symbol` (any nonterminal; kNoSymbol: the first start symbol) whose
  // string length lies in `bounds`. Fails (kInvalidInput) when no such length exists.
  // `log_probability`, when given, receives the natural log of the tree's probability.
  Result<ParseTree> Derive(SymbolId symbol, LengthBounds bounds, std::mt19937_64& rng,
                           double* log_probability = nullptr) const;

  // A copy of `tree` with the subtree at nonterminal `node` replaced by a fresh derivation of
  // the same symbol, of a length in `bounds` (the subtree's own length). Spans, parents and
  // preorder are recomputed. `log_probability` receives log P(new subtree).
  Result<ParseTree> Regenerate(const ParseTree& tree, uint32_t node, LengthBounds bounds,
                               std::mt19937_64& rng, double* log_probability = nullptr) const;

  // A copy of `tree` in which nonterminal `node` takes `production` (a production of the same
  // symbol). Child d of the new right-hand side keeps the subtree of old child kept_from[d] when
  // that is >= 0 (the caller pairs children of the same symbol); every other child is derived
  // afresh: a terminal as itself, a nonterminal by Derive with a length in `fresh`. Spans,
  // parents and preorder are recomputed (the node keeps its preorder index). The probability of
  // the fresh children is Σ LogProbability(result, child, fresh) over the unkept nonterminal
  // children. Fails (kInvalidInput) when a fresh child cannot be derived within `fresh`.
  Result<ParseTree> ChangeProduction(const ParseTree& tree, uint32_t node, uint32_t production,
                                     std::span<const int32_t> kept_from, LengthBounds fresh,
                                     std::mt19937_64& rng) const;

  // Allocation-free forms of Regenerate and ChangeProduction for samplers that call them per
  // step: the result goes into `out` (which must not be `tree`) and temporaries into `scratch`,
  // both caller-owned and reused, so that nothing is allocated once their buffers have grown to
  // the largest trees seen. The arguments must be valid (as the Result forms check); they
  // return false, leaving `out` unspecified, when no derivation exists within the bounds.
  struct Scratch {
    ParseTree fresh, replacement;
  };
  bool RegenerateInto(const ParseTree& tree, uint32_t node, LengthBounds bounds,
                      std::mt19937_64& rng, Scratch& scratch, ParseTree& out,
                      double* log_probability = nullptr) const;
  bool ChangeProductionInto(const ParseTree& tree, uint32_t node, uint32_t production,
                            std::span<const int32_t> kept_from, LengthBounds fresh,
                            std::mt19937_64& rng, Scratch& scratch, ParseTree& out) const;

  // log P(Derive(symbol at `node`, bounds) == the subtree at `node`); -infinity when the
  // subtree's length is outside `bounds` or it cannot be produced.
  double LogProbability(const ParseTree& tree, uint32_t node, LengthBounds bounds) const;

 private:
  bool SuffixFeasible(uint32_t production, uint32_t position, uint32_t length) const;
  uint32_t CountLengths(SymbolId symbol, LengthBounds bounds) const;
  // Derive into `out` (cleared first); false when no length in `bounds` is feasible or the
  // derivation did not terminate.
  bool DeriveInto(SymbolId symbol, LengthBounds bounds, std::mt19937_64& rng, ParseTree& out,
                  double& log_p) const;
  Error NoLengthError(SymbolId symbol, LengthBounds bounds) const;
  void Expand(SymbolId symbol, uint32_t length, std::mt19937_64& rng, ParseTree& tree,
              uint32_t parent, uint32_t rhs_index, uint32_t begin, double& log_p,
              uint32_t depth) const;
  double SubtreeLogProbability(const ParseTree& tree, uint32_t node) const;

  const Grammar& grammar_;
  uint32_t max_length_;
  // feasible_[symbol * (max+1) + L]; suffix_[(dotted) * (max+1) + L] for the dotted rule with the
  // dot before position d of production p (dotted_base_[p] + d; the end position is ε).
  std::vector<uint8_t> feasible_, suffix_;
  std::vector<uint32_t> dotted_base_;
};

}  // namespace mogra
