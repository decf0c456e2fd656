// The alignment of two action strings that Q_S uses to keep clips across a re-derived subtree.
//
// AlignActions pairs the symbols of a longest common subsequence of `a` and `b`. The pairing is
// a function of the unordered pair {a, b}: AlignActions(b, a) returns the same pairs, mirrored.
// Q_S needs that, because its reverse move aligns the same two strings the other way round and
// must reproduce the forward move's pairs for the Hastings ratio to be exact.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "grammars/grammar.h"

namespace mogra {

// Fills a_to_b[i] with the index in b paired with a[i] (or -1) and b_to_a likewise; returns the
// number of pairs. `table` is scratch ((|a|+1)·(|b|+1) entries), kept by the caller so that
// repeated calls allocate nothing once it has grown. Strings longer than 65,535 are not aligned.
uint32_t AlignActions(std::span<const SymbolId> a, std::span<const SymbolId> b,
                      std::vector<int32_t>& a_to_b, std::vector<int32_t>& b_to_a,
                      std::vector<uint16_t>& table);

}  // namespace mogra
