// Role matching: a character's action string X against its role X̂ from the diagram (g_user =
// |X̂| − LCS(X, X̂), paper §4), and whether the grammar lets X go on after its last action.
// Free functions on the grammar's symbol ids; SceneEvaluator (scene.h) calls them when it
// instantiates a character, the bootstrap (sampler_bootstrap.cpp) while it grows X.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "grammars/earley.h"
#include "grammars/grammar.h"

namespace mogra {

// X̂'s terminal ids (kNoSymbol for a name the grammar lacks).
std::vector<SymbolId> RoleIds(const Grammar& grammar, std::span<const std::string> role);

// LCS of `actions` with `role` (terminal names resolved through `grammar`); fills `match` with
// the action matched to each role element (-1 when unmatched) and returns the LCS length.
uint32_t MatchRole(const Grammar& grammar, std::span<const SymbolId> actions,
                   std::span<const std::string> role, std::vector<int32_t>& match);
// The same with the role's terminal ids, and the LCS table in a caller-owned buffer (reused:
// no allocation once it has grown).
uint32_t MatchRole(std::span<const SymbolId> actions, std::span<const SymbolId> role,
                   std::vector<int32_t>& match, std::vector<uint16_t>& table);

// Whether the grammar lets `actions` (a valid string of `start`) go on with another action: a
// shooter's string ends with the shot. Allocation-free after the parser's first calls.
bool CanContinue(EarleyParser& parser, std::span<const SymbolId> actions, SymbolId start);

}  // namespace mogra
