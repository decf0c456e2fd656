#include "grammars/set_propagation.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace mogra {

void PropagateSets(std::span<const uint32_t> offsets, std::span<const uint32_t> targets,
                   uint32_t words, std::vector<uint64_t>& sets) {
  const uint32_t n = static_cast<uint32_t>(offsets.size() - 1);
  const auto row = [&](uint32_t v) { return sets.data() + static_cast<size_t>(v) * words; };
  constexpr uint32_t kUnvisited = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> index(n, kUnvisited), low(n, 0);
  std::vector<uint8_t> on_stack(n, 0);
  std::vector<uint32_t> stack;                      // Tarjan's stack of open nodes
  std::vector<std::pair<uint32_t, uint32_t>> call;  // the depth-first search: node, next edge
  std::vector<uint64_t> merged(words);
  uint32_t counter = 0;
  const auto open = [&](uint32_t v) {
    index[v] = low[v] = counter++;
    stack.push_back(v);
    on_stack[v] = 1;
    call.emplace_back(v, offsets[v]);
  };
  for (uint32_t root = 0; root < n; ++root) {
    if (index[root] != kUnvisited) continue;
    open(root);
    while (!call.empty()) {
      const uint32_t v = call.back().first;
      if (call.back().second < offsets[v + 1]) {
        const uint32_t w = targets[call.back().second++];
        if (index[w] == kUnvisited) {
          open(w);
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      call.pop_back();
      if (!call.empty()) low[call.back().first] = std::min(low[call.back().first], low[v]);
      if (low[v] != index[v]) continue;
      // v roots a component: the nodes above it on the stack. Targets outside it are final;
      // members contribute their seeds and their outside targets.
      const size_t begin =
          static_cast<size_t>(std::find(stack.rbegin(), stack.rend(), v).base() - stack.begin()) -
          1;
      std::fill(merged.begin(), merged.end(), 0);
      for (size_t k = begin; k < stack.size(); ++k) {
        const uint32_t member = stack[k];
        const uint64_t* seed = row(member);
        for (uint32_t i = 0; i < words; ++i) merged[i] |= seed[i];
        for (uint32_t e = offsets[member]; e < offsets[member + 1]; ++e) {
          const uint32_t target = targets[e];
          if (on_stack[target]) continue;  // a member (or open): contributes through its seed
          const uint64_t* from = row(target);
          for (uint32_t i = 0; i < words; ++i) merged[i] |= from[i];
        }
      }
      for (size_t k = begin; k < stack.size(); ++k) {
        on_stack[stack[k]] = 0;
        std::copy(merged.begin(), merged.end(), row(stack[k]));
      }
      stack.resize(begin);
    }
  }
}

}  // namespace mogra
