#include "synth/action_alignment.h"

#include <algorithm>

namespace mogra {
namespace {

// Suffix LCS lengths: table[i·(|b|+1) + j] = LCS(a[i..], b[j..]); then a greedy walk from the
// front that matches equal symbols whenever that keeps the length optimal and otherwise steps in
// a fixed preference (a first). The walk is deterministic for an ordered pair (a, b).
uint32_t AlignOrdered(std::span<const SymbolId> a, std::span<const SymbolId> b,
                      std::vector<int32_t>& a_to_b, std::vector<int32_t>& b_to_a,
                      std::vector<uint16_t>& table) {
  const size_t width = b.size() + 1;
  table.assign((a.size() + 1) * width, 0);
  for (size_t i = a.size(); i-- > 0;) {
    for (size_t j = b.size(); j-- > 0;) {
      table[i * width + j] = a[i] == b[j]
                                 ? static_cast<uint16_t>(table[(i + 1) * width + j + 1] + 1)
                                 : std::max(table[(i + 1) * width + j], table[i * width + j + 1]);
    }
  }
  a_to_b.assign(a.size(), -1);
  b_to_a.assign(b.size(), -1);
  uint32_t pairs = 0;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] == b[j] && table[i * width + j] == table[(i + 1) * width + j + 1] + 1) {
      a_to_b[i] = static_cast<int32_t>(j);
      b_to_a[j] = static_cast<int32_t>(i);
      ++pairs, ++i, ++j;
    } else if (table[(i + 1) * width + j] >= table[i * width + j + 1]) {
      ++i;
    } else {
      ++j;
    }
  }
  return pairs;
}

}  // namespace

uint32_t AlignActions(std::span<const SymbolId> a, std::span<const SymbolId> b,
                      std::vector<int32_t>& a_to_b, std::vector<int32_t>& b_to_a,
                      std::vector<uint16_t>& table) {
  if (a.size() > 65535 || b.size() > 65535) {
    a_to_b.assign(a.size(), -1);
    b_to_a.assign(b.size(), -1);
    return 0;
  }
  // A canonical order of the two strings makes the pairing symmetric.
  if (std::lexicographical_compare(b.begin(), b.end(), a.begin(), a.end()))
    return AlignOrdered(b, a, b_to_a, a_to_b, table);
  return AlignOrdered(a, b, a_to_b, b_to_a, table);
}

}  // namespace mogra
