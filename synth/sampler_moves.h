// Helpers shared by the sampler's moves (sampler.cpp) and bootstrapping (sampler_bootstrap.cpp):
// uniform draws, the Metropolis acceptance, length bounds, tree queries. Internal to synth/.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "grammars/derivation.h"
#include "grammars/parse_tree.h"
#include "synth/clip_library.h"

namespace mogra::sampler_moves {

inline double Uniform01(std::mt19937_64& rng) {
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng);
}

inline uint32_t UniformIndex(std::mt19937_64& rng, size_t n) {
  return static_cast<uint32_t>(std::uniform_int_distribution<uint64_t>(0, n - 1)(rng));
}

inline bool Accept(double log_ratio, std::mt19937_64& rng) {
  return log_ratio >= 0.0 || std::log(Uniform01(rng)) < log_ratio;
}

inline LengthBounds Slack(uint32_t length, uint32_t slack, uint32_t max_length) {
  return {length > slack ? length - slack : 0, std::min(length + slack, max_length)};
}

// Whether every action of the tree has at least one clip to instantiate it with.
inline bool Instantiable(const ParseTree& tree, const ClipLibrary& library) {
  for (const ParseNode& node : tree.nodes) {
    if (node.production < 0 && library.clips_of_symbol[node.symbol].empty()) return false;
  }
  return true;
}

inline uint32_t LeafCount(const ParseTree& tree) {
  uint32_t n = 0;
  for (const ParseNode& node : tree.nodes) n += node.production < 0;
  return n;
}

}  // namespace mogra::sampler_moves
