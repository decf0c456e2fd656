// A parse tree as JSON, for `mogra validate --json`, synthesis's report.json and the annotator:
// {"symbol", "production", "children"} for nonterminals, {"symbol", "index"[, "mark"]} for
// leaves. Header-only so that the grammar engine itself needs no JSON library; includers link
// nlohmann_json.
#pragma once

#include <nlohmann/json.hpp>

#include "grammars/parse_tree.h"

namespace mogra {

inline nlohmann::json ParseTreeJson(const Grammar& grammar, const ParseTree& tree,
                                    uint32_t node = 0) {
  if (tree.nodes.empty()) return nullptr;
  const ParseNode& n = tree.nodes[node];
  if (n.production < 0) {
    nlohmann::json leaf{{"symbol", grammar.symbol_name(n.symbol)}, {"index", n.begin}};
    if (const std::string& mark = tree.LeafMark(grammar, node); !mark.empty()) leaf["mark"] = mark;
    return leaf;
  }
  nlohmann::json children = nlohmann::json::array();
  for (uint32_t child : tree.children_of(node))
    children.push_back(ParseTreeJson(grammar, tree, child));
  return {{"symbol", grammar.symbol_name(n.symbol)},
          {"production", ProductionText(grammar, static_cast<uint32_t>(n.production))},
          {"children", children}};
}

}  // namespace mogra
