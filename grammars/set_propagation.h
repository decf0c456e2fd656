// Least solutions of set inclusions over a graph, for the grammar tables (FIRST in grammar.cpp,
// FOLLOW in determinism.cpp): set(v) ⊇ set(u) for every edge v → u, on top of each node's seed.
//
// Nodes of one strongly connected component end with the same set, and Tarjan's algorithm
// finishes every component after the components it reaches, so each set is computed once:
// O(edges × words) word operations. Tarjan runs with an explicit stack: a chain of 100,000
// nonterminals costs no call stack. A round-robin fixpoint would instead repeat a pass over the
// whole grammar once per link of such a chain.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace mogra {

// `sets` holds `words` 64-bit words per node, seeded by the caller; edges are a CSR: the
// targets of node v are targets[offsets[v] .. offsets[v + 1]).
void PropagateSets(std::span<const uint32_t> offsets, std::span<const uint32_t> targets,
                   uint32_t words, std::vector<uint64_t>& sets);

}  // namespace mogra
