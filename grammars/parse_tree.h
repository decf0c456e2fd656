// Parse trees: built from an Earley chart (BuildParseTree), produced by random derivation
// (derivation.h), printed for people (FormatTree) and walked by synthesis (issue 6).
//
// A tree is a flat array of nodes; node 0 is the root. A nonterminal node records the production
// it expanded with and its children (contiguous in `children`); a terminal leaf records the
// position of its action in the string and its occurrence mark. Trees own their data.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"
#include "grammars/earley.h"
#include "grammars/grammar.h"

namespace mogra {

struct ParseNode {
  SymbolId symbol = kNoSymbol;
  int32_t production = -1;                         // nonterminals; -1 for terminal leaves
  uint32_t parent = 0xffffffffu;                   // root: none
  uint32_t children_begin = 0, children_size = 0;  // into ParseTree::children
  uint32_t begin = 0, end = 0;                     // the span of the action string the node derives
  uint32_t rhs_index = 0;                          // position in the parent's production
};

struct ParseTree {
  std::vector<ParseNode> nodes;
  std::vector<uint32_t> children;

  std::span<const uint32_t> children_of(uint32_t node) const {
    return {children.data() + nodes[node].children_begin, nodes[node].children_size};
  }
  // The action string (the leaves, left to right).
  std::vector<SymbolId> Leaves() const;
  // The same into a caller-owned buffer (reused: no allocation once it has grown).
  void Leaves(std::vector<SymbolId>& out) const;
  // The occurrence mark of a leaf ("" when unmarked or for the root).
  const std::string& LeafMark(const Grammar& grammar, uint32_t leaf) const;
};

// Number of parse trees, saturating: `infinite` for cyclic grammars with infinitely many.
struct TreeCount {
  uint64_t count = 0;
  bool saturated = false;  // more than 2^63 trees, or infinitely many
};

struct ParseResult {
  bool valid = false;
  ParseTree tree;  // valid: one tree (the first alternative in production order)
  TreeCount trees;
  Diagnostic diagnostic;  // !valid: why
};

// Parses `input` from `start` (kNoSymbol: any start symbol) and extracts a tree and the number
// of trees. Tree extraction uses a chart without Leo's shortcut, so it costs O(n²) memory on
// long right-recursive strings; validation alone should use EarleyParser::Recognize.
ParseResult ParseWithTree(EarleyParser& parser, std::span<const SymbolId> input,
                          SymbolId start = kNoSymbol);

// Indented text, one node per line ("SA -> Attacks", then the children, leaves as "catch [1]").
std::string FormatTree(const Grammar& grammar, const ParseTree& tree);

// Checks a tree against the grammar: every node's children match its production's right-hand
// side, leaves' spans are consecutive. For tests and for trees read back from files.
Status CheckTree(const Grammar& grammar, const ParseTree& tree);

}  // namespace mogra
