#include "synth/exhaustive_search.h"

#include <algorithm>
#include <cstring>

namespace mogra {
namespace {
constexpr uint32_t kDim = kBoundaryDimension;

// Lanes as GCC/clang vectors, so the compiler emits packed arithmetic for the target: plain loops
// over j were vectorised over d instead, with the lanes summed one by one. A tile is two 4-float
// vectors (SSE, NEON) or, where the CPU has AVX2, one 8-float vector.
using Lanes4 = float __attribute__((vector_size(4 * sizeof(float))));
using Lanes8 = float __attribute__((vector_size(8 * sizeof(float))));

// The scan itself, for vectors V (kScanTile / lanes of V per tile). Each lane accumulates
// (q_d − x_d)² over d = 0, 1, … exactly as TransitionCost does.
template <class V>
[[gnu::always_inline]] inline size_t ScanWith(const ScanRows& rows, const float* query,
                                              const int64_t* clip_ids, const ScanFilter& filter,
                                              uint32_t last, std::span<Transition> out) {
  constexpr uint32_t kLanes = sizeof(V) / sizeof(float);
  constexpr uint32_t kVectors = kScanTile / kLanes;
  static_assert(kVectors * kLanes == kScanTile);
  size_t n = 0;
  // Cost of the k-th best so far; a row is offered only when it is not worse.
  float bound = std::numeric_limits<float>::infinity();
  const size_t tile_end = (last + kScanTile - 1) / kScanTile;
  for (size_t t = filter.first / kScanTile; t < tile_end; ++t) {
    const float* x = rows.tile(t);
    V acc[kVectors] = {};
    for (uint32_t d = 0; d < kDim; ++d) {
      const float q = query[d];
      for (uint32_t v = 0; v < kVectors; ++v) {
        V column;
        std::memcpy(&column, x + (size_t{d} * kScanTile) + (size_t{v} * kLanes), sizeof column);
        const V diff = q - column;
        acc[v] += diff * diff;
      }
    }
    float cost[kScanTile];
    std::memcpy(cost, acc, sizeof cost);
    float best = cost[0];
    for (uint32_t j = 1; j < kScanTile; ++j) best = std::min(best, cost[j]);
    if (best > bound) continue;
    const auto base = static_cast<uint32_t>(t * kScanTile);
    for (uint32_t j = 0; j < kScanTile; ++j) {
      const uint32_t row = base + j;
      if (cost[j] > bound || row < filter.first || row >= last || row == filter.excluded_row) {
        continue;
      }
      if (filter.allowed != nullptr && filter.allowed[row] == 0) continue;
      OfferTransition(out, n, {row, clip_ids[row], cost[j]});
      if (n == out.size()) bound = out[n - 1].cost;
    }
  }
  return n;
}

size_t ScanPortable(const ScanRows& rows, const float* query, const int64_t* clip_ids,
                    const ScanFilter& filter, uint32_t last, std::span<Transition> out) {
  return ScanWith<Lanes4>(rows, query, clip_ids, filter, last, out);
}

#if defined(__x86_64__)
// AVX2 without FMA: products and sums are rounded as in TransitionCost, so costs stay identical.
__attribute__((target("avx2"))) size_t ScanAvx2(const ScanRows& rows, const float* query,
                                                const int64_t* clip_ids, const ScanFilter& filter,
                                                uint32_t last, std::span<Transition> out) {
  return ScanWith<Lanes8>(rows, query, clip_ids, filter, last, out);
}
#endif

bool HasAvx2() {
#if defined(__x86_64__)
  static const bool kHas = __builtin_cpu_supports("avx2") != 0;
  return kHas;
#else
  return false;
#endif
}

}  // namespace

void OfferTransition(std::span<Transition> out, size_t& n, const Transition& t) {
  const auto worse = [](const Transition& a, const Transition& b) {
    return a.cost > b.cost || (a.cost == b.cost && a.clip_id > b.clip_id);
  };
  if (n == out.size()) {
    if (n == 0 || !worse(out[n - 1], t)) return;
    --n;
  }
  size_t i = n++;
  while (i > 0 && worse(out[i - 1], t)) {
    out[i] = out[i - 1];
    --i;
  }
  out[i] = t;
}

ScanRows::ScanRows(std::span<const float> row_major) : rows_(row_major.size() / kDim) {
  const size_t tiles = (rows_ + kScanTile - 1) / kScanTile;
  tiles_.assign(tiles * kScanTile * kDim, 0.0f);
  for (size_t r = 0; r < rows_; ++r) {
    float* tile = tiles_.data() + (r / kScanTile) * kScanTile * kDim;
    const size_t lane = r % kScanTile;
    for (uint32_t d = 0; d < kDim; ++d)
      tile[(size_t{d} * kScanTile) + lane] = row_major[(r * kDim) + d];
  }
}

size_t ScanNearest(const ScanRows& rows, const float* query, const int64_t* clip_ids,
                   const ScanFilter& filter, std::span<Transition> out) {
  const uint32_t last = std::min<uint32_t>(filter.last, static_cast<uint32_t>(rows.rows()));
  if (out.empty() || filter.first >= last) return 0;
#if defined(__x86_64__)
  if (HasAvx2()) return ScanAvx2(rows, query, clip_ids, filter, last, out);
#endif
  return ScanPortable(rows, query, clip_ids, filter, last, out);
}

}  // namespace mogra
