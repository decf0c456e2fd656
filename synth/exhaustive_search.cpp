#include "synth/exhaustive_search.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/symmetric_eigen.h"

namespace mogra {
namespace {
constexpr uint32_t kDim = kBoundaryDimension;

// Lanes as GCC/clang vectors, so the compiler emits packed arithmetic for the target: plain loops
// over j were vectorised over d instead, with the lanes summed one by one. A tile is two 4-float
// vectors (SSE, NEON) or, where the CPU has AVX2, one 8-float vector.
using Lanes4 = float __attribute__((vector_size(4 * sizeof(float))));
using Lanes8 = float __attribute__((vector_size(8 * sizeof(float))));

// The filter pass sums 8 squares in float: within 8 · 2^-24 of the exact sum, so a relative
// margin of 1e-5 covers its rounding (the projections' own error is what Project returns).
constexpr float kFilterMargin = 1.0f + 1e-5f;

// The scan itself, for vectors V (kScanTile / lanes of V per tile). Each lane accumulates
// (q_d − x_d)² over d = 0, 1, … exactly as TransitionCost does.
//
// Two passes. The first computes every tile's lower bound (the least projected distance of its
// lanes) into the scratch, and remembers the kSeedTiles tiles of the smallest bounds; those are
// summed in full first, so the k-th best is near its final value before the second pass, which
// sums in full only the tiles whose bound does not exceed it.
constexpr uint32_t kSeedTiles = 2;

template <class V>
[[gnu::always_inline]] inline size_t ScanWith(const ScanRows& rows, const float* query,
                                              const int64_t* clip_ids, const ScanFilter& filter,
                                              uint32_t last, std::span<Transition> out,
                                              std::vector<float>& tile_bounds) {
  constexpr uint32_t kLanes = sizeof(V) / sizeof(float);
  constexpr uint32_t kVectors = kScanTile / kLanes;
  static_assert(kVectors * kLanes == kScanTile);
  size_t n = 0;
  // Cost of the k-th best so far; a row is offered only when it is not worse. filter_bound is
  // the same as a projected distance, widened for rounding (see the header).
  float bound = std::numeric_limits<float>::infinity();
  float filter_bound = bound;
  float filter_query[kScanFilterDimensions];
  const float error = rows.Project(query, filter_query);

  const size_t tile_first = filter.first / kScanTile;
  const size_t tile_end = (last + kScanTile - 1) / kScanTile;
  if (tile_bounds.size() < tile_end - tile_first) tile_bounds.resize(tile_end - tile_first);
  size_t seeds[kSeedTiles];
  float seed_bounds[kSeedTiles];
  std::fill(std::begin(seeds), std::end(seeds), SIZE_MAX);
  std::fill(std::begin(seed_bounds), std::end(seed_bounds), std::numeric_limits<float>::infinity());
  for (size_t t = tile_first; t < tile_end; ++t) {
    const float* f = rows.filter_tile(t);
    V low[kVectors] = {};
    for (uint32_t i = 0; i < kScanFilterDimensions; ++i) {
      for (uint32_t v = 0; v < kVectors; ++v) {
        V column;
        std::memcpy(&column, f + (size_t{i} * kScanTile) + (size_t{v} * kLanes), sizeof column);
        const V diff = filter_query[i] - column;
        low[v] += diff * diff;
      }
    }
    float lower[kScanTile];
    std::memcpy(lower, low, sizeof lower);
    float least = lower[0];
    for (uint32_t j = 1; j < kScanTile; ++j) least = std::min(least, lower[j]);
    tile_bounds[t - tile_first] = least;
    if (least < seed_bounds[kSeedTiles - 1]) {  // keep the kSeedTiles smallest, sorted
      size_t i = kSeedTiles - 1;
      for (; i > 0 && seed_bounds[i - 1] > least; --i) {
        seed_bounds[i] = seed_bounds[i - 1];
        seeds[i] = seeds[i - 1];
      }
      seed_bounds[i] = least;
      seeds[i] = t;
    }
  }

  const auto sum_tile = [&](size_t t) {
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
    if (best > bound) return;
    const auto base = static_cast<uint32_t>(t * kScanTile);
    for (uint32_t j = 0; j < kScanTile; ++j) {
      const uint32_t row = base + j;
      if (cost[j] > bound || row < filter.first || row >= last || row == filter.excluded_row) {
        continue;
      }
      if (filter.allowed != nullptr && filter.allowed[row] == 0) continue;
      OfferTransition(out, n, {row, clip_ids[row], cost[j]});
      if (n == out.size()) {
        bound = out[n - 1].cost;
        const float reach = std::sqrt(bound) + error;
        filter_bound = reach * reach * kFilterMargin;
      }
    }
  };
  for (const size_t t : seeds)
    if (t != SIZE_MAX) sum_tile(t);
  for (size_t t = tile_first; t < tile_end; ++t) {
    if (tile_bounds[t - tile_first] > filter_bound) continue;
    if (std::find(std::begin(seeds), std::end(seeds), t) != std::end(seeds)) continue;
    sum_tile(t);
  }
  return n;
}

size_t ScanPortable(const ScanRows& rows, const float* query, const int64_t* clip_ids,
                    const ScanFilter& filter, uint32_t last, std::span<Transition> out,
                    std::vector<float>& tile_bounds) {
  return ScanWith<Lanes4>(rows, query, clip_ids, filter, last, out, tile_bounds);
}

#if defined(__x86_64__)
// AVX2 without FMA: products and sums are rounded as in TransitionCost, so costs stay identical.
__attribute__((target("avx2"))) size_t ScanAvx2(const ScanRows& rows, const float* query,
                                                const int64_t* clip_ids, const ScanFilter& filter,
                                                uint32_t last, std::span<Transition> out,
                                                std::vector<float>& tile_bounds) {
  return ScanWith<Lanes8>(rows, query, clip_ids, filter, last, out, tile_bounds);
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
  // The filter's axes: the principal axes of these rows' covariance (in double).
  const double count = std::max<double>(1.0, double(rows_));
  for (size_t r = 0; r < rows_; ++r)
    for (uint32_t d = 0; d < kDim; ++d) mean_[d] += row_major[(r * kDim) + d];
  for (uint32_t d = 0; d < kDim; ++d) mean_[d] /= count;
  std::vector<double> covariance(size_t{kDim} * kDim, 0.0);
  std::array<double, kDim> centred{};
  double largest_norm = 0.0;
  for (size_t r = 0; r < rows_; ++r) {
    double norm = 0.0;
    for (uint32_t d = 0; d < kDim; ++d) {
      centred[d] = row_major[(r * kDim) + d] - mean_[d];
      norm += centred[d] * centred[d];
    }
    largest_norm = std::max(largest_norm, std::sqrt(norm));
    for (uint32_t i = 0; i < kDim; ++i) {
      for (uint32_t j = i; j < kDim; ++j)
        covariance[(size_t{i} * kDim) + j] += centred[i] * centred[j];
    }
  }
  const SymmetricEigen eigen = DecomposeSymmetric(covariance, kDim);
  std::copy_n(eigen.vectors.begin(), axes_.size(), axes_.begin());
  largest_norm_ = static_cast<float>(largest_norm);
  filter_tiles_.assign(tiles * kScanTile * kScanFilterDimensions, 0.0f);
  for (size_t r = 0; r < rows_; ++r) {
    float projected[kScanFilterDimensions];
    Project(&row_major[r * kDim], projected);
    float* tile = filter_tiles_.data() + (r / kScanTile) * kScanTile * kScanFilterDimensions;
    for (uint32_t i = 0; i < kScanFilterDimensions; ++i)
      tile[(size_t{i} * kScanTile) + (r % kScanTile)] = projected[i];
  }
  // Padding rows sit at the mean's projection; they are never reported (the range excludes them).
}

float ScanRows::Project(const float* query, float* projected) const {
  double norm = 0.0;
  for (uint32_t d = 0; d < kDim; ++d) norm += (query[d] - mean_[d]) * (query[d] - mean_[d]);
  for (uint32_t i = 0; i < kScanFilterDimensions; ++i) {
    double p = 0.0;
    for (uint32_t d = 0; d < kDim; ++d) p += axes_[(size_t{i} * kDim) + d] * (query[d] - mean_[d]);
    projected[i] = static_cast<float>(p);
  }
  // Each stored coordinate is a double rounded to float: off by at most 2^-24 of the row's
  // centred norm (|p| <= norm, the axes being unit vectors); the query's the same with its own
  // norm. Over kScanFilterDimensions coordinates a distance moves by at most sqrt(8) times the
  // sum; doubled for the double sums' own rounding and the float difference.
  return static_cast<float>(2.0 * std::sqrt(double{kScanFilterDimensions}) * 0x1p-24 *
                            (double{largest_norm_} + std::sqrt(norm)));
}

size_t ScanNearest(const ScanRows& rows, const float* query, const int64_t* clip_ids,
                   const ScanFilter& filter, std::span<Transition> out, ScanScratch& scratch) {
  const uint32_t last = std::min<uint32_t>(filter.last, static_cast<uint32_t>(rows.rows()));
  if (out.empty() || filter.first >= last) return 0;
#if defined(__x86_64__)
  if (HasAvx2()) return ScanAvx2(rows, query, clip_ids, filter, last, out, scratch.tile_bounds);
#endif
  return ScanPortable(rows, query, clip_ids, filter, last, out, scratch.tile_bounds);
}

}  // namespace mogra
