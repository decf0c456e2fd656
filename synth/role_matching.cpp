// Role matching: the action string X against the diagram's role X̂ (g_user's LCS, with the
// rightmost alignment that steers path ends), and whether the grammar lets X go on.
#include "synth/role_matching.h"

#include <algorithm>

namespace mogra {

std::vector<SymbolId> RoleIds(const Grammar& grammar, std::span<const std::string> role) {
  std::vector<SymbolId> ids;
  for (const std::string& name : role) ids.push_back(grammar.find_symbol(name));
  return ids;
}

bool CanContinue(EarleyParser& parser, std::span<const SymbolId> actions, SymbolId start) {
  const uint32_t consumed = parser.BuildChart(actions, start, true);
  if (consumed != actions.size()) return false;
  const Grammar& grammar = parser.grammar();
  for (const EarleyParser::Item& item : parser.set(consumed)) {
    const SymbolId next = parser.dotted_next(item.dotted);
    if (next != kNoSymbol && grammar.is_terminal(next)) return true;
  }
  return false;
}

uint32_t MatchRole(const Grammar& grammar, std::span<const SymbolId> actions,
                   std::span<const std::string> role, std::vector<int32_t>& match) {
  std::vector<uint16_t> table;
  return MatchRole(actions, RoleIds(grammar, role), match, table);
}

// LCS with the rightmost alignment: each role element is matched to the latest action that
// still lets the elements before it match. A diagram's path end then lands on the last move
// before the next role action ("run run run catch": the third run ends at the path's end), so
// that adding moves lets a player cover a long path.
uint32_t MatchRole(std::span<const SymbolId> actions, std::span<const SymbolId> role,
                   std::vector<int32_t>& match, std::vector<uint16_t>& table) {
  const size_t n = actions.size(), m = role.size();
  table.assign((n + 1) * (m + 1), 0);
  auto at = [&](size_t i, size_t j) -> uint16_t& { return table[i * (m + 1) + j]; };
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      at(i, j) = actions[i - 1] == role[j - 1] ? at(i - 1, j - 1) + 1
                                               : std::max(at(i - 1, j), at(i, j - 1));
    }
  }
  match.assign(m, -1);
  for (size_t i = n, j = m; i > 0 && j > 0;) {
    if (actions[i - 1] == role[j - 1]) {
      match[--j] = static_cast<int32_t>(--i);
    } else if (at(i - 1, j) >= at(i, j - 1)) {
      --i;
    } else {
      --j;
    }
  }
  return at(n, m);
}

}  // namespace mogra
