// Tree extraction from an Earley chart: count the derivations of each (item, end) with a memo,
// then build one tree top-down, always choosing a decomposition with a non-zero count.
#include "grammars/parse_tree.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace mogra {
namespace {

constexpr uint32_t kNoNode = 0xffffffffu;

TreeCount Add(TreeCount a, TreeCount b) {
  TreeCount out{a.count + b.count, a.saturated || b.saturated};
  if (out.count < a.count || out.count > (1ULL << 63)) out.saturated = true;
  return out;
}

TreeCount Multiply(TreeCount a, TreeCount b) {
  if ((a.count == 0 && !a.saturated) || (b.count == 0 && !b.saturated)) return {};
  TreeCount out{0, a.saturated || b.saturated};
  if (__builtin_mul_overflow(a.count, b.count, &out.count) || out.count > (1ULL << 63))
    out.saturated = true;
  return out;
}

bool NonZero(TreeCount c) {
  return c.count > 0 || c.saturated;
}

// Tree extraction over a finished chart (without Leo's shortcut, so every completed item is
// there). Two memos over items (dotted, origin, end):
//   Count: the number of derivations, saturating; a cycle (A =>+ A over an empty or unit chain)
//          means infinitely many.
//   Height: the height of the lowest derivation. Building a tree always descends to parts of
//          smaller height, so extraction terminates even in cyclic grammars.
class TreeBuilder {
 public:
  TreeBuilder(EarleyParser& parser, std::span<const SymbolId> input)
      : parser_(parser), grammar_(parser.grammar()), input_(input) {
    completed_.resize(parser.set_count());
    for (uint32_t i = 0; i < parser.set_count(); ++i) {
      for (const EarleyParser::Item& item : parser.set(i)) {
        chart_.insert(Key(i, item.dotted, item.origin));
        if (parser.dotted_next(item.dotted) == kNoSymbol) {
          const uint32_t p = parser.dotted_production(item.dotted);
          completed_[i].push_back(Completed{grammar_.productions()[p].lhs, p, item.origin});
        }
      }
    }
    ComputeHeights();
  }

  // Derivations of the augmented start over the whole input, summed over its productions.
  TreeCount CountRoot(SymbolId start, std::vector<uint32_t>& productions) {
    TreeCount total;
    const uint32_t n = static_cast<uint32_t>(input_.size());
    for (uint32_t p : grammar_.productions_of(grammar_.augmented_start(start))) {
      if (!Has(n, Complete(p), 0)) continue;
      TreeCount c = Count(Complete(p), 0, n);
      if (NonZero(c)) productions.push_back(p);
      total = Add(total, c);
    }
    return total;
  }

  // Builds the tree under the augmented production `p`; the augmented node itself is dropped,
  // so the root is the user's start symbol.
  void BuildRoot(uint32_t p, ParseTree& tree) {
    tree_ = &tree;
    const uint32_t n = static_cast<uint32_t>(input_.size());
    Part root = LowestPart(grammar_.rhs(p)[0], 0, n, kInfinite);
    BuildNonterminal(root.production, 0, n, kNoNode, 0);
  }

 private:
  static constexpr uint32_t kInfinite = 0xffffffffu;
  struct Completed {
    SymbolId lhs;
    uint32_t production, origin;
  };
  struct Part {
    SymbolId symbol;
    uint32_t production;  // kNoNode for a terminal
    uint32_t begin, end;
  };

  uint64_t Key(uint64_t set, uint64_t dotted, uint64_t origin) const {
    return (set * (input_.size() + 1) + origin) * 0x100000ULL + dotted;
  }
  bool Has(uint32_t set, uint32_t dotted, uint32_t origin) const {
    return chart_.count(Key(set, dotted, origin)) != 0;
  }
  uint32_t Complete(uint32_t production) const {
    return parser_.dotted_base(production) + grammar_.productions()[production].rhs_size;
  }
  uint32_t Height(uint32_t dotted, uint32_t origin, uint32_t end) const {
    if (parser_.dotted_position(dotted) == 0) return origin == end ? 0 : kInfinite;
    auto it = heights_.find(Key(end, dotted, origin));
    return it == heights_.end() ? kInfinite : it->second;
  }

  // The lowest derivation of item (dotted, origin, end) by its last symbol, given that item.
  uint32_t RelaxHeight(uint32_t dotted, uint32_t origin, uint32_t end) const {
    const uint32_t production = parser_.dotted_production(dotted);
    const SymbolId symbol = grammar_.rhs(production)[parser_.dotted_position(dotted) - 1];
    const uint32_t prev = dotted - 1;
    if (grammar_.is_terminal(symbol)) {
      if (end == origin || input_[end - 1] != symbol) return kInfinite;
      uint32_t h = Height(prev, origin, end - 1);
      return h == kInfinite ? kInfinite : h + 1;
    }
    uint32_t best = kInfinite;
    for (const Completed& c : completed_[end]) {
      if (c.lhs != symbol || c.origin < origin) continue;
      uint32_t left = Height(prev, origin, c.origin),
               right = Height(Complete(c.production), c.origin, end);
      if (left != kInfinite && right != kInfinite) best = std::min(best, std::max(left, right) + 1);
    }
    return best;
  }

  void ComputeHeights() {
    // By span length; within a length, relax to a fixpoint (ε parts give same-length dependencies).
    std::vector<std::vector<std::pair<uint32_t, uint32_t>>> by_length(input_.size() +
                                                                      1);  // (end, item)
    for (uint32_t e = 0; e < parser_.set_count(); ++e) {
      auto items = parser_.set(e);
      for (uint32_t k = 0; k < items.size(); ++k) {
        if (parser_.dotted_position(items[k].dotted) > 0 && items[k].origin <= e) {
          by_length[e - items[k].origin].emplace_back(e, k);
        }
      }
    }
    for (const auto& group : by_length) {
      for (bool changed = true; changed;) {
        changed = false;
        for (auto [e, k] : group) {
          const EarleyParser::Item item = parser_.set(e)[k];
          const uint32_t h = RelaxHeight(item.dotted, item.origin, e);
          if (h == kInfinite) continue;
          auto [it, inserted] = heights_.emplace(Key(e, item.dotted, item.origin), h);
          if (inserted || h < it->second) {
            it->second = h;
            changed = true;
          }
        }
      }
    }
  }

  TreeCount Count(uint32_t dotted, uint32_t origin, uint32_t end) {
    const uint32_t position = parser_.dotted_position(dotted);
    if (position == 0) return {origin == end ? 1u : 0u, false};
    const uint64_t key = Key(end, dotted, origin);
    if (auto it = memo_.find(key); it != memo_.end()) {
      if (it->second.in_progress) return {0, true};  // a cycle: infinitely many trees
      return it->second.count;
    }
    memo_[key].in_progress = true;
    TreeCount total;
    const uint32_t production = parser_.dotted_production(dotted);
    const SymbolId symbol = grammar_.rhs(production)[position - 1];
    const uint32_t prev = dotted - 1;
    if (grammar_.is_terminal(symbol)) {
      if (end > origin && input_[end - 1] == symbol && Has(end - 1, prev, origin)) {
        total = Count(prev, origin, end - 1);
      }
    } else {
      for (const Completed& c : completed_[end]) {
        if (c.lhs != symbol || c.origin < origin || !Has(c.origin, prev, origin)) continue;
        TreeCount left = Count(prev, origin, c.origin);
        if (NonZero(left))
          total = Add(total, Multiply(left, Count(Complete(c.production), c.origin, end)));
      }
    }
    Memo& memo = memo_[key];
    memo.in_progress = false;
    memo.count = total;
    return total;
  }

  // The completed production of `symbol` over [begin, end) of least height below `limit`.
  Part LowestPart(SymbolId symbol, uint32_t begin, uint32_t end, uint32_t limit) const {
    Part best{symbol, kNoNode, begin, end};
    uint32_t best_height = limit;
    for (uint32_t q : grammar_.productions_of(symbol)) {
      const uint32_t h = Height(Complete(q), begin, end);
      if (h < best_height) {
        best_height = h;
        best.production = q;
      }
    }
    return best;
  }

  void BuildNonterminal(uint32_t p, uint32_t begin, uint32_t end, uint32_t parent,
                        uint32_t rhs_index) {
    std::vector<Part> parts;
    uint32_t dotted = Complete(p), right = end;
    while (parser_.dotted_position(dotted) > 0) {
      const SymbolId symbol = grammar_.rhs(p)[parser_.dotted_position(dotted) - 1];
      const uint32_t prev = dotted - 1, limit = Height(dotted, begin, right);
      if (grammar_.is_terminal(symbol)) {
        parts.push_back(Part{symbol, kNoNode, right - 1, right});
        --right;
      } else {
        // A split whose both parts are lower than this item: exists by the definition of Height.
        Part chosen{symbol, kNoNode, right, right};
        for (const Completed& c : completed_[right]) {
          if (c.lhs != symbol || c.origin < begin) continue;
          const uint32_t left = Height(prev, begin, c.origin);
          const uint32_t mine = Height(Complete(c.production), c.origin, right);
          if (left < limit && mine < limit &&
              (chosen.production == kNoNode || c.origin > chosen.begin)) {
            chosen = Part{symbol, c.production, c.origin, right};
          }
        }
        parts.push_back(chosen);
        right = chosen.begin;
      }
      dotted = prev;
    }
    std::reverse(parts.begin(), parts.end());
    const uint32_t node = static_cast<uint32_t>(tree_->nodes.size());
    tree_->nodes.push_back(ParseNode{grammar_.productions()[p].lhs, static_cast<int32_t>(p), parent,
                                     static_cast<uint32_t>(tree_->children.size()),
                                     static_cast<uint32_t>(parts.size()), begin, end, rhs_index});
    tree_->children.resize(tree_->children.size() + parts.size());
    for (uint32_t i = 0; i < parts.size(); ++i) {
      const Part& part = parts[i];
      const uint32_t child = static_cast<uint32_t>(tree_->nodes.size());
      tree_->children[tree_->nodes[node].children_begin + i] = child;
      if (part.production == kNoNode) {
        tree_->nodes.push_back(ParseNode{part.symbol, -1, node, 0, 0, part.begin, part.end, i});
      } else {
        BuildNonterminal(part.production, part.begin, part.end, node, i);
      }
    }
  }

  struct Memo {
    TreeCount count;
    bool in_progress = false;
  };

  EarleyParser& parser_;
  const Grammar& grammar_;
  std::span<const SymbolId> input_;
  std::unordered_set<uint64_t> chart_;
  std::vector<std::vector<Completed>> completed_;  // per set
  std::unordered_map<uint64_t, uint32_t> heights_;
  std::unordered_map<uint64_t, Memo> memo_;
  ParseTree* tree_ = nullptr;
};

}  // namespace

std::vector<SymbolId> ParseTree::Leaves() const {
  std::vector<SymbolId> leaves;
  Leaves(leaves);
  return leaves;
}

void ParseTree::Leaves(std::vector<SymbolId>& out) const {
  out.clear();
  // Nodes are in preorder, so leaves come out left to right.
  for (const ParseNode& node : nodes) {
    if (node.production < 0) out.push_back(node.symbol);
  }
}

const std::string& ParseTree::LeafMark(const Grammar& grammar, uint32_t leaf) const {
  static const std::string kNoMark;
  const ParseNode& node = nodes[leaf];
  if (node.parent == 0xffffffffu) return kNoMark;
  return grammar.mark(static_cast<uint32_t>(nodes[node.parent].production), node.rhs_index);
}

ParseResult ParseWithTree(EarleyParser& parser, std::span<const SymbolId> input, SymbolId start) {
  ParseResult result;
  result.diagnostic = parser.Diagnose(input, start);
  if (!result.diagnostic.valid) return result;
  parser.BuildChart(input, start, false);
  TreeBuilder builder(parser, input);
  std::vector<uint32_t> roots;
  result.trees = builder.CountRoot(start, roots);
  result.valid = true;
  if (!roots.empty()) builder.BuildRoot(roots.front(), result.tree);
  return result;
}

std::string FormatTree(const Grammar& grammar, const ParseTree& tree) {
  std::string text;
  if (tree.nodes.empty()) return text;
  std::vector<std::pair<uint32_t, uint32_t>> stack{{0, 0}};  // node, depth
  while (!stack.empty()) {
    auto [node, depth] = stack.back();
    stack.pop_back();
    const ParseNode& n = tree.nodes[node];
    text.append(size_t{2} * depth, ' ');
    if (n.production >= 0) {
      text += ProductionText(grammar, static_cast<uint32_t>(n.production)) + "\n";
      auto children = tree.children_of(node);
      for (size_t i = children.size(); i-- > 0;) stack.emplace_back(children[i], depth + 1);
    } else {
      const std::string& mark = tree.LeafMark(grammar, node);
      text += grammar.symbol_name(n.symbol) +
              (mark == "dagger"    ? "†"
               : mark == "ddagger" ? "‡"
                                   : "") +
              "  [" + std::to_string(n.begin + 1) + "]\n";
    }
  }
  return text;
}

Status CheckTree(const Grammar& grammar, const ParseTree& tree) {
  auto fail = [](const std::string& message) {
    return Status(MakeError(ErrorCode::kInvalidInput, "parse tree: " + message));
  };
  if (tree.nodes.empty()) return fail("empty");
  uint32_t next_leaf = 0;
  for (uint32_t i = 0; i < tree.nodes.size(); ++i) {
    const ParseNode& node = tree.nodes[i];
    if (node.production < 0) {
      if (!grammar.is_terminal(node.symbol))
        return fail("leaf " + std::to_string(i) + " is a nonterminal");
      if (node.begin != next_leaf || node.end != node.begin + 1)
        return fail("leaf spans are not consecutive");
      ++next_leaf;
      continue;
    }
    const Production& p = grammar.productions()[static_cast<uint32_t>(node.production)];
    if (p.lhs != node.symbol)
      return fail("node " + std::to_string(i) + " does not match its production");
    auto rhs = grammar.rhs(p);
    auto children = tree.children_of(i);
    if (children.size() != rhs.size())
      return fail("node " + std::to_string(i) + " has the wrong number of children");
    uint32_t position = node.begin;
    for (size_t c = 0; c < children.size(); ++c) {
      const ParseNode& child = tree.nodes[children[c]];
      if (child.symbol != rhs[c] || child.parent != i)
        return fail("child mismatch under node " + std::to_string(i));
      if (child.begin != position)
        return fail("child spans are not contiguous under node " + std::to_string(i));
      position = child.end;
    }
    if (position != node.end) return fail("children do not cover node " + std::to_string(i));
  }
  return Status::Ok();
}

}  // namespace mogra
