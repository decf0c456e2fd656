#include "grammars/derivation.h"

#include <cmath>
#include <limits>

namespace mogra {
namespace {

constexpr uint32_t kNoParent = 0xffffffffu;
// A derivation deeper than this is a unit or ε cycle that keeps choosing itself. Expand recurses
// once per level, so the bound is also what keeps it within the stack: 4,096 levels are far more
// than a string of max_length (256) symbols needs through chains of unit and empty productions,
// and a few hundred kB of stack even under ASan (100,000 levels overflowed the 8 MB stack: the
// fuzzer's crash tests/fuzz/grammar/deep_epsilon_cycle.mg).
constexpr uint32_t kMaxDepth = 4096;
// Likewise for the tree's size: with a production like X -> X X | ε, a derivation of length 0
// is a critical branching process whose size has no finite mean (the fuzzer's case reached a 2 GB
// node vector within the depth bound). 65,536 nodes are ~250 per symbol of the longest string.
constexpr size_t kMaxNodes = 65536;

uint32_t Uniform(std::mt19937_64& rng, uint32_t count) {
  return static_cast<uint32_t>(std::uniform_int_distribution<uint64_t>(0, count - 1)(rng));
}

}  // namespace

RandomDeriver::RandomDeriver(const Grammar& grammar, uint32_t max_length)
    : grammar_(grammar), max_length_(max_length) {
  const uint32_t width = max_length + 1;
  auto productions = grammar.productions();
  for (uint32_t p = 0; p < productions.size(); ++p) {
    dotted_base_.push_back(static_cast<uint32_t>(suffix_.size() / width));
    suffix_.resize(suffix_.size() + static_cast<size_t>(productions[p].rhs_size + 1) * width, 0);
    suffix_[(static_cast<size_t>(dotted_base_[p]) + productions[p].rhs_size) * width + 0] = 1;
  }
  feasible_.assign(static_cast<size_t>(grammar.symbol_count()) * width, 0);
  for (SymbolId t = 0; t < grammar.terminal_count() && max_length >= 1; ++t) {
    feasible_[static_cast<size_t>(t) * width + 1] = 1;
  }
  // Length by length. At a fixed L a symbol's feasibility can depend on others' at the same L
  // (through nullable siblings and unit productions): one pass over every production, then a
  // worklist of the symbols that became feasible at L re-evaluates only the productions they
  // occur in. A round-robin fixpoint would instead repeat the pass once per link of a chain of
  // unit productions.
  std::vector<std::vector<std::pair<uint32_t, uint32_t>>> occurrences(grammar.symbol_count());
  for (uint32_t p = 0; p < productions.size(); ++p) {
    auto rhs = grammar.rhs(p);
    for (uint32_t d = 0; d < rhs.size(); ++d) {
      if (!grammar.is_terminal(rhs[d])) occurrences[rhs[d]].emplace_back(p, d);
    }
  }
  std::vector<SymbolId> ready;
  // Suffix cells of production p at `length` for positions upto-1 .. 0; marks its left-hand side.
  const auto evaluate = [&](uint32_t p, uint32_t upto, uint32_t length) {
    auto rhs = grammar.rhs(p);
    for (uint32_t d = upto; d-- > 0;) {
      uint8_t& cell = suffix_[(static_cast<size_t>(dotted_base_[p]) + d) * width + length];
      if (cell) continue;
      for (uint32_t l = 0; l <= length; ++l) {
        if (feasible_[static_cast<size_t>(rhs[d]) * width + l] &&
            suffix_[(static_cast<size_t>(dotted_base_[p]) + d + 1) * width + length - l]) {
          cell = 1;
          break;
        }
      }
    }
    uint8_t& symbol = feasible_[static_cast<size_t>(productions[p].lhs) * width + length];
    if (!symbol && suffix_[static_cast<size_t>(dotted_base_[p]) * width + length]) {
      symbol = 1;
      ready.push_back(productions[p].lhs);
    }
  };
  for (uint32_t length = 0; length <= max_length; ++length) {
    for (uint32_t p = 0; p < productions.size(); ++p) evaluate(p, productions[p].rhs_size, length);
    while (!ready.empty()) {
      const SymbolId s = ready.back();
      ready.pop_back();
      for (const auto& [p, d] : occurrences[s]) evaluate(p, d + 1, length);
    }
  }
}

bool RandomDeriver::Feasible(SymbolId symbol, uint32_t length) const {
  return length <= max_length_ &&
         feasible_[static_cast<size_t>(symbol) * (max_length_ + 1) + length];
}

bool RandomDeriver::SuffixFeasible(uint32_t production, uint32_t position, uint32_t length) const {
  return length <= max_length_ &&
         suffix_[(static_cast<size_t>(dotted_base_[production]) + position) * (max_length_ + 1) +
                 length];
}

uint32_t RandomDeriver::CountLengths(SymbolId symbol, LengthBounds bounds) const {
  uint32_t count = 0;
  for (uint32_t l = bounds.min; l <= std::min(bounds.max, max_length_); ++l)
    count += Feasible(symbol, l);
  return count;
}

void RandomDeriver::Expand(SymbolId symbol, uint32_t length, std::mt19937_64& rng, ParseTree& tree,
                           uint32_t parent, uint32_t rhs_index, uint32_t begin, double& log_p,
                           uint32_t depth) const {
  const uint32_t node = static_cast<uint32_t>(tree.nodes.size());
  tree.nodes.push_back(ParseNode{symbol, -1, parent, 0, 0, begin, begin + length, rhs_index});
  if (grammar_.is_terminal(symbol)) return;
  // Past either bound the tree is left incomplete, which the caller's CheckTree catches.
  if (depth > kMaxDepth || tree.nodes.size() > kMaxNodes) return;
  // Production: uniform over those that derive exactly `length`.
  uint32_t options = 0;
  for (uint32_t p : grammar_.productions_of(symbol)) options += SuffixFeasible(p, 0, length);
  uint32_t pick = Uniform(rng, options);
  uint32_t production = 0;
  for (uint32_t p : grammar_.productions_of(symbol)) {
    if (SuffixFeasible(p, 0, length) && pick-- == 0) {
      production = p;
      break;
    }
  }
  log_p -= std::log(static_cast<double>(options));
  auto rhs = grammar_.rhs(production);
  tree.nodes[node].production = static_cast<int32_t>(production);
  tree.nodes[node].children_begin = static_cast<uint32_t>(tree.children.size());
  tree.nodes[node].children_size = static_cast<uint32_t>(rhs.size());
  tree.children.resize(tree.children.size() + rhs.size());
  // Split the length left to right.
  uint32_t remaining = length, position = begin;
  for (uint32_t d = 0; d < rhs.size(); ++d) {
    uint32_t choices = 0;
    for (uint32_t l = 0; l <= remaining; ++l)
      choices += Feasible(rhs[d], l) && SuffixFeasible(production, d + 1, remaining - l);
    uint32_t choice = Uniform(rng, choices), part = 0;
    for (uint32_t l = 0; l <= remaining; ++l) {
      if (Feasible(rhs[d], l) && SuffixFeasible(production, d + 1, remaining - l) &&
          choice-- == 0) {
        part = l;
        break;
      }
    }
    log_p -= std::log(static_cast<double>(choices));
    tree.children[tree.nodes[node].children_begin + d] = static_cast<uint32_t>(tree.nodes.size());
    Expand(rhs[d], part, rng, tree, node, d, position, log_p, depth + 1);
    position += part;
    remaining -= part;
  }
}

Error RandomDeriver::NoLengthError(SymbolId symbol, LengthBounds bounds) const {
  return MakeError(ErrorCode::kInvalidInput,
                   "'" + grammar_.symbol_name(symbol) + "' derives no string of length " +
                       std::to_string(bounds.min) + ".." + std::to_string(bounds.max) +
                       " (tabulated up to " + std::to_string(max_length_) + ")");
}

bool RandomDeriver::DeriveInto(SymbolId symbol, LengthBounds bounds, std::mt19937_64& rng,
                               ParseTree& out, double& log_p) const {
  out.nodes.clear();
  out.children.clear();
  const uint32_t lengths = CountLengths(symbol, bounds);
  if (lengths == 0) return false;
  uint32_t pick = Uniform(rng, lengths), length = 0;
  for (uint32_t l = bounds.min; l <= std::min(bounds.max, max_length_); ++l) {
    if (Feasible(symbol, l) && pick-- == 0) {
      length = l;
      break;
    }
  }
  log_p = -std::log(static_cast<double>(lengths));
  Expand(symbol, length, rng, out, kNoParent, 0, 0, log_p, 0);
  return CheckTree(grammar_, out).ok();  // fails only for a cycle past kMaxDepth or kMaxNodes
}

Result<ParseTree> RandomDeriver::Derive(SymbolId symbol, LengthBounds bounds, std::mt19937_64& rng,
                                        double* log_probability) const {
  if (symbol == kNoSymbol) symbol = grammar_.starts()[0];
  if (symbol >= grammar_.symbol_count() || grammar_.is_terminal(symbol)) {
    return MakeError(ErrorCode::kInvalidInput, "random derivation needs a nonterminal");
  }
  if (CountLengths(symbol, bounds) == 0) return NoLengthError(symbol, bounds);
  ParseTree tree;
  double log_p = 0.0;
  if (!DeriveInto(symbol, bounds, rng, tree, log_p)) {
    return MakeError(
        ErrorCode::kInternal,
        "random derivation did not terminate: a cycle of unit or empty productions of '" +
            grammar_.symbol_name(symbol) + "' kept choosing itself (more than " +
            std::to_string(kMaxDepth) + " levels or " + std::to_string(kMaxNodes) + " nodes)");
  }
  if (log_probability) *log_probability = log_p;
  return tree;
}

namespace {

// Appends the subtree at `node` of `from` to `to` in preorder, replacing the node `replaced` of
// `from` by the root of `replacement`. Spans are left for AssignSpans.
void CopyReplacing(const ParseTree& from, uint32_t node, uint32_t replaced,
                   const ParseTree& replacement, ParseTree& to, uint32_t parent) {
  const bool swap = node == replaced;
  const ParseTree& source_tree = swap ? replacement : from;
  const uint32_t source_node = swap ? 0 : node;
  const ParseNode& source = source_tree.nodes[source_node];
  const uint32_t copy = static_cast<uint32_t>(to.nodes.size());
  ParseNode n = source;
  n.parent = parent;
  n.rhs_index = from.nodes[node].rhs_index;
  n.children_begin = static_cast<uint32_t>(to.children.size());
  to.nodes.push_back(n);
  to.children.resize(to.children.size() + source.children_size);
  for (uint32_t i = 0; i < source.children_size; ++i) {
    to.children[to.nodes[copy].children_begin + i] = static_cast<uint32_t>(to.nodes.size());
    const uint32_t child = source_tree.children[source.children_begin + i];
    if (swap) {
      CopyReplacing(replacement, child, kNoParent, replacement, to, copy);
    } else {
      CopyReplacing(from, child, replaced, replacement, to, copy);
    }
  }
}

uint32_t AssignSpans(ParseTree& tree, uint32_t node, uint32_t position) {
  ParseNode& n = tree.nodes[node];
  n.begin = position;
  if (n.production < 0) {
    n.end = position + 1;
    return n.end;
  }
  for (uint32_t i = 0; i < n.children_size; ++i) {
    position = AssignSpans(tree, tree.children[tree.nodes[node].children_begin + i], position);
  }
  tree.nodes[node].end = position;
  return position;
}

// `out` = `tree` with node `node` replaced by the root of `replacement`, spans recomputed.
bool Splice(const Grammar& grammar, const ParseTree& tree, uint32_t node,
            const ParseTree& replacement, ParseTree& out) {
  out.nodes.clear();
  out.children.clear();
  CopyReplacing(tree, 0, node, replacement, out, kNoParent);
  AssignSpans(out, 0, 0);
  return CheckTree(grammar, out).ok();
}

}  // namespace

bool RandomDeriver::RegenerateInto(const ParseTree& tree, uint32_t node, LengthBounds bounds,
                                   std::mt19937_64& rng, Scratch& scratch, ParseTree& out,
                                   double* log_probability) const {
  double log_p = 0.0;
  if (!DeriveInto(tree.nodes[node].symbol, bounds, rng, scratch.fresh, log_p)) return false;
  if (!Splice(grammar_, tree, node, scratch.fresh, out)) return false;
  if (log_probability) *log_probability = log_p;
  return true;
}

Result<ParseTree> RandomDeriver::Regenerate(const ParseTree& tree, uint32_t node,
                                            LengthBounds bounds, std::mt19937_64& rng,
                                            double* log_probability) const {
  if (node >= tree.nodes.size() || tree.nodes[node].production < 0) {
    return MakeError(ErrorCode::kInvalidInput, "regeneration needs a nonterminal node of the tree");
  }
  const SymbolId symbol = tree.nodes[node].symbol;
  if (CountLengths(symbol, bounds) == 0) return NoLengthError(symbol, bounds);
  Scratch scratch;
  ParseTree out;
  if (!RegenerateInto(tree, node, bounds, rng, scratch, out, log_probability)) {
    return MakeError(ErrorCode::kInternal, "regeneration produced an inconsistent tree");
  }
  return out;
}

bool RandomDeriver::ChangeProductionInto(const ParseTree& tree, uint32_t node, uint32_t production,
                                         std::span<const int32_t> kept_from, LengthBounds fresh,
                                         std::mt19937_64& rng, Scratch& scratch,
                                         ParseTree& out) const {
  const auto rhs = grammar_.rhs(production);
  const auto old_children = tree.children_of(node);
  // The node with its new children, as a tree of its own, then spliced in like a regeneration.
  ParseTree& replacement = scratch.replacement;
  replacement.nodes.clear();
  replacement.children.assign(rhs.size(), 0);
  ParseNode root = tree.nodes[node];
  root.production = static_cast<int32_t>(production);
  root.parent = kNoParent;
  root.children_begin = 0;
  root.children_size = static_cast<uint32_t>(rhs.size());
  replacement.nodes.push_back(root);
  for (uint32_t d = 0; d < rhs.size(); ++d) {
    const uint32_t copy = static_cast<uint32_t>(replacement.nodes.size());
    replacement.children[d] = copy;
    if (kept_from[d] >= 0) {
      const uint32_t old_child = old_children[static_cast<size_t>(kept_from[d])];
      CopyReplacing(tree, old_child, kNoParent, tree, replacement, 0);
    } else if (grammar_.is_terminal(rhs[d])) {
      ParseNode leaf;
      leaf.symbol = rhs[d];
      replacement.nodes.push_back(leaf);
    } else {
      double log_p = 0.0;
      if (!DeriveInto(rhs[d], fresh, rng, scratch.fresh, log_p)) return false;
      CopyReplacing(scratch.fresh, 0, kNoParent, scratch.fresh, replacement, 0);
    }
    replacement.nodes[copy].parent = 0;
    replacement.nodes[copy].rhs_index = d;
  }
  return Splice(grammar_, tree, node, replacement, out);
}

Result<ParseTree> RandomDeriver::ChangeProduction(const ParseTree& tree, uint32_t node,
                                                  uint32_t production,
                                                  std::span<const int32_t> kept_from,
                                                  LengthBounds fresh, std::mt19937_64& rng) const {
  if (node >= tree.nodes.size() || tree.nodes[node].production < 0 ||
      production >= grammar_.productions().size() ||
      grammar_.productions()[production].lhs != tree.nodes[node].symbol) {
    return MakeError(ErrorCode::kInvalidInput,
                     "a production change needs a nonterminal node and a production of its symbol");
  }
  const auto rhs = grammar_.rhs(production);
  const auto old_children = tree.children_of(node);
  if (kept_from.size() != rhs.size()) {
    return MakeError(ErrorCode::kInvalidInput, "a production change needs one entry per child");
  }
  for (uint32_t d = 0; d < rhs.size(); ++d) {
    if (kept_from[d] >= static_cast<int32_t>(old_children.size()) ||
        (kept_from[d] >= 0 &&
         tree.nodes[old_children[static_cast<size_t>(kept_from[d])]].symbol != rhs[d])) {
      return MakeError(ErrorCode::kInvalidInput,
                       "a kept child must be an old child with the new child's symbol");
    }
    if (kept_from[d] < 0 && !grammar_.is_terminal(rhs[d]) && CountLengths(rhs[d], fresh) == 0)
      return NoLengthError(rhs[d], fresh);
  }
  Scratch scratch;
  ParseTree out;
  if (!ChangeProductionInto(tree, node, production, kept_from, fresh, rng, scratch, out)) {
    return MakeError(ErrorCode::kInternal, "a production change produced an inconsistent tree");
  }
  return out;
}

double RandomDeriver::SubtreeLogProbability(const ParseTree& tree, uint32_t node) const {
  const ParseNode& n = tree.nodes[node];
  if (n.production < 0) return 0.0;
  const uint32_t length = n.end - n.begin, production = static_cast<uint32_t>(n.production);
  uint32_t options = 0;
  for (uint32_t p : grammar_.productions_of(n.symbol)) options += SuffixFeasible(p, 0, length);
  if (!SuffixFeasible(production, 0, length)) return -std::numeric_limits<double>::infinity();
  double log_p = -std::log(static_cast<double>(options));
  auto rhs = grammar_.rhs(production);
  auto children = tree.children_of(node);
  uint32_t remaining = length;
  for (uint32_t d = 0; d < rhs.size(); ++d) {
    uint32_t choices = 0;
    for (uint32_t l = 0; l <= remaining; ++l)
      choices += Feasible(rhs[d], l) && SuffixFeasible(production, d + 1, remaining - l);
    log_p -= std::log(static_cast<double>(choices));
    const ParseNode& child = tree.nodes[children[d]];
    log_p += SubtreeLogProbability(tree, children[d]);
    remaining -= child.end - child.begin;
  }
  return log_p;
}

double RandomDeriver::LogProbability(const ParseTree& tree, uint32_t node,
                                     LengthBounds bounds) const {
  const ParseNode& n = tree.nodes[node];
  const uint32_t length = n.end - n.begin;
  if (n.production < 0 || length < bounds.min || length > bounds.max ||
      !Feasible(n.symbol, length)) {
    return -std::numeric_limits<double>::infinity();
  }
  return -std::log(static_cast<double>(CountLengths(n.symbol, bounds))) +
         SubtreeLogProbability(tree, node);
}

}  // namespace mogra
