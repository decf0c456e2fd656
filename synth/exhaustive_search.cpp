#include "synth/exhaustive_search.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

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

// Padding lanes and boxes past the last leaf: far from any query, yet 34 squares of it stay
// finite in float.
constexpr float kFar = 1e18f;

constexpr uint32_t kLeafTiles = kScanLeafRows / kScanTile;
static_assert(kLeafTiles * kScanTile == kScanLeafRows);

// Lambdas are functions of their own: always inlined, they are compiled for the caller's target
// (AVX2 in SearchAvx2), not the baseline.
#define MOGRA_INLINE __attribute__((always_inline))

// The search, for vectors V (kScanTile / lanes of V per tile). Each lane accumulates
// (q_d − x_d)² over d = 0, 1, … exactly as TransitionCost does.
template <class V>
[[gnu::always_inline]] inline size_t SearchWith(const ScanRows& rows, const float* query,
                                                const int64_t* clip_ids, const ScanFilter& filter,
                                                uint32_t last, std::span<Transition> out,
                                                LeafPruning pruning) {
  constexpr uint32_t kLanes = sizeof(V) / sizeof(float);
  constexpr uint32_t kVectors = kScanTile / kLanes;
  static_assert(kVectors * kLanes == kScanTile);
  // Loads through memcpy into a named vector: a function returning V would change the ABI.
  const auto load = [](V& v, const float* at) MOGRA_INLINE { std::memcpy(&v, at, sizeof v); };
  size_t n = 0;
  // Cost of the k-th best so far; a row is offered only when it is not worse. filter_bound is
  // the same as a projected distance, widened for rounding (see the header).
  float bound = std::numeric_limits<float>::infinity();
  float filter_bound = bound;
  float filter_query[kScanFilterDimensions];
  const float error = rows.Project(query, filter_query);

  const auto sum_tile = [&](size_t t) MOGRA_INLINE {
    const float* x = rows.tile(t);
    V acc[kVectors] = {};
    for (uint32_t d = 0; d < kDim; ++d) {
      const float q = query[d];
      for (uint32_t v = 0; v < kVectors; ++v) {
        V column;
        load(column, x + (size_t{d} * kScanTile) + (size_t{v} * kLanes));
        const V diff = q - column;
        acc[v] += diff * diff;
      }
    }
    float cost[kScanTile];
    std::memcpy(cost, acc, sizeof cost);
    float best = cost[0];
    for (uint32_t j = 1; j < kScanTile; ++j) best = std::min(best, cost[j]);
    if (best > bound) return;
    for (uint32_t j = 0; j < kScanTile; ++j) {
      const uint32_t row = rows.lane_row(t, j);  // kNoRow fails the range test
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
  // A leaf: every tile's bound (the least projected distance of its lanes), then the tile of the
  // least summed first, then the others that may still enter the k best.
  const auto visit = [&](uint32_t leaf) MOGRA_INLINE {
    const uint32_t first_tile = rows.leaf_first_tile(leaf);
    const uint32_t tiles = rows.leaf_first_tile(leaf + 1) - first_tile;
    float tile_bounds[kLeafTiles];
    std::fill(std::begin(tile_bounds), std::end(tile_bounds),
              std::numeric_limits<float>::infinity());
    uint32_t seed = 0;
    for (uint32_t t = 0; t < tiles; ++t) {
      const float* f = rows.filter_tile(first_tile + t);
      V low[kVectors] = {};
      for (uint32_t i = 0; i < kScanFilterDimensions; ++i) {
        for (uint32_t v = 0; v < kVectors; ++v) {
          V column;
          load(column, f + (size_t{i} * kScanTile) + (size_t{v} * kLanes));
          const V diff = filter_query[i] - column;
          low[v] += diff * diff;
        }
      }
      float lower[kScanTile];
      std::memcpy(lower, low, sizeof lower);
      float least = lower[0];
      for (uint32_t j = 1; j < kScanTile; ++j) least = std::min(least, lower[j]);
      tile_bounds[t] = least;
      if (least < tile_bounds[seed]) seed = t;
    }
    if (tile_bounds[seed] > filter_bound) return;
    sum_tile(first_tile + seed);
    for (uint32_t t = 0; t < tiles; ++t) {
      if (t != seed && tile_bounds[t] <= filter_bound) sum_tile(first_tile + t);
    }
  };

  const auto [segment_first, segment_end] = rows.SegmentsOf(filter.first, last);
  // The bounds of one group of 8 boxes: the squared distance of the projected query to each.
  const auto group_bounds = [&](uint32_t group, float* bounds) MOGRA_INLINE {
    const float* box = rows.box_group(group);
    V acc[kVectors] = {};
    for (uint32_t i = 0; i < kScanFilterDimensions; ++i) {
      const float* low = box + (size_t{i} * 2 * kScanTile);
      for (uint32_t v = 0; v < kVectors; ++v) {
        // max(below, above, 0) lane by lane, as masks: clang has no vector ternary in C++.
        V lower_corner, upper_corner;
        load(lower_corner, low + (size_t{v} * kLanes));
        load(upper_corner, low + kScanTile + (size_t{v} * kLanes));
        const V below = lower_corner - filter_query[i];
        const V above = filter_query[i] - upper_corner;
        // (A C-style cast between vectors of one size reinterprets the bits, in GCC and clang.)
        using Mask = decltype(below > above);
        const Mask pick = below > above;
        const Mask larger = ((Mask)below & pick) | ((Mask)above & ~pick);  // NOLINT
        const V d = (V)(larger & ((V)larger > V{}));                       // NOLINT
        acc[v] += d * d;
      }
    }
    std::memcpy(bounds, acc, sizeof acc);
  };
  // The boxes of group `g` of `level` that exist, by increasing bound.
  const auto children = [&](const ScanRows::BoxLevel& level, uint32_t g, float* bounds,
                            uint32_t* order) MOGRA_INLINE {
    group_bounds(level.first_group + g, bounds);
    const uint32_t count = std::min(kScanTile, level.boxes - (g * kScanTile));
    for (uint32_t j = 0; j < count; ++j) {
      uint32_t i = j;
      for (; i > 0 && bounds[order[i - 1]] > bounds[j]; --i) order[i] = order[i - 1];
      order[i] = j;
    }
    return count;
  };

  // Seed: down the box tree of the nearest segment, by the least box, to one leaf; visited first,
  // so that the k-th best is near its final value before other boxes are tested.
  uint32_t seed = ScanRows::kNoRow;
  {
    float least = std::numeric_limits<float>::infinity();
    uint32_t seed_segment = segment_first;
    for (uint32_t s = segment_first; s < segment_end; ++s) {
      const std::span<const ScanRows::BoxLevel> levels = rows.segment_levels(s);
      float bounds[kScanTile];
      uint32_t order[kScanTile];
      if (children(levels.back(), 0, bounds, order) > 0 && bounds[order[0]] < least) {
        least = bounds[order[0]];
        seed_segment = s;
      }
    }
    const std::span<const ScanRows::BoxLevel> levels = rows.segment_levels(seed_segment);
    uint32_t box = 0;  // in the top level, then down
    for (size_t level = levels.size(); level-- > 0;) {
      float bounds[kScanTile];
      uint32_t order[kScanTile];
      const uint32_t group = level + 1 == levels.size() ? 0 : box;
      if (children(levels[level], group, bounds, order) == 0) break;
      box = (group * kScanTile) + order[0];
      if (level == 0) seed = rows.segment_first_leaf(seed_segment) + box;
    }
    if (seed != ScanRows::kNoRow) visit(seed);
  }
  if (pruning == LeafPruning::kEveryLeaf) {
    for (uint32_t leaf = rows.segment_first_leaf(segment_first);
         leaf < rows.segment_first_leaf(segment_end); ++leaf) {
      if (leaf != seed) visit(leaf);
    }
    return n;
  }
  // Then every box that may hold one of the k best, depth first, nearest first. Iterative, so
  // that everything inlines into the caller compiled for its vector width: one frame per level.
  struct Frame {
    float bounds[kScanTile];
    uint32_t order[kScanTile];
    uint32_t group, count, next;
  };
  Frame stack[ScanRows::kMaxLevels];
  for (uint32_t s = segment_first; s < segment_end; ++s) {
    const std::span<const ScanRows::BoxLevel> levels = rows.segment_levels(s);
    const uint32_t first_leaf = rows.segment_first_leaf(s);
    const auto open = [&](size_t level, uint32_t group) MOGRA_INLINE {
      Frame& f = stack[level];
      f.group = group;
      f.next = 0;
      f.count = children(levels[level], group, f.bounds, f.order);
    };
    size_t level = levels.size() - 1;
    open(level, 0);
    while (true) {
      Frame& f = stack[level];
      if (f.next == f.count || f.bounds[f.order[f.next]] > filter_bound) {
        if (++level == levels.size()) break;
        continue;
      }
      const uint32_t box = (f.group * kScanTile) + f.order[f.next++];
      if (level > 0) {
        open(--level, box);
      } else if (first_leaf + box != seed) {
        visit(first_leaf + box);
      }
    }
  }
  return n;
}

size_t SearchPortable(const ScanRows& rows, const float* query, const int64_t* clip_ids,
                      const ScanFilter& filter, uint32_t last, std::span<Transition> out,
                      LeafPruning pruning) {
  return SearchWith<Lanes4>(rows, query, clip_ids, filter, last, out, pruning);
}

#if defined(__x86_64__)
// AVX2 without FMA: products and sums are rounded as in TransitionCost, so costs stay identical.
__attribute__((target("avx2"))) size_t SearchAvx2(const ScanRows& rows, const float* query,
                                                  const int64_t* clip_ids, const ScanFilter& filter,
                                                  uint32_t last, std::span<Transition> out,
                                                  LeafPruning pruning) {
  return SearchWith<Lanes8>(rows, query, clip_ids, filter, last, out, pruning);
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

namespace {

// Splits order[begin, end) (rows of one segment) into leaves of at most kScanLeafRows rows, close
// together in the projected space: a kd split at the median of the axis of the widest spread,
// rounded down to whole tiles so that only a segment's last leaf has padding lanes. Appends
// each leaf's end (a position in `order`) to `leaf_ends`.
void SplitIntoLeaves(std::vector<uint32_t>& order, uint32_t begin, uint32_t end,
                     const std::vector<float>& projected, std::vector<uint32_t>& leaf_ends) {
  constexpr uint32_t kF = kScanFilterDimensions;
  const uint32_t size = end - begin;
  if (size <= kScanLeafRows) {
    if (size > 0) leaf_ends.push_back(end);
    return;
  }
  uint32_t axis = 0;
  float widest = -1.0f;
  for (uint32_t i = 0; i < kF; ++i) {
    float low = std::numeric_limits<float>::infinity(), high = -low;
    for (uint32_t p = begin; p < end; ++p) {
      const float x = projected[(size_t{order[p]} * kF) + i];
      low = std::min(low, x);
      high = std::max(high, x);
    }
    if (high - low > widest) {
      widest = high - low;
      axis = i;
    }
  }
  const uint32_t middle = begin + (size / 2 / kScanTile * kScanTile);  // >= 32 rows each side
  std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
                   [&](uint32_t a, uint32_t b) {
                     const float xa = projected[(size_t{a} * kF) + axis];
                     const float xb = projected[(size_t{b} * kF) + axis];
                     return xa < xb || (xa == xb && a < b);
                   });
  SplitIntoLeaves(order, begin, middle, projected, leaf_ends);
  SplitIntoLeaves(order, middle, end, projected, leaf_ends);
}

}  // namespace

ScanRows::ScanRows(std::span<const float> row_major, std::span<const uint32_t> segment_starts)
    : rows_(row_major.size() / kDim) {
  constexpr uint32_t kF = kScanFilterDimensions;
  // The filter's axes: the principal axes of these rows' covariance (in double).
  const double row_count = std::max<double>(1.0, double(rows_));
  for (size_t r = 0; r < rows_; ++r)
    for (uint32_t d = 0; d < kDim; ++d) mean_[d] += row_major[(r * kDim) + d];
  for (uint32_t d = 0; d < kDim; ++d) mean_[d] /= row_count;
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
  std::vector<float> projected(rows_ * kF);
  for (size_t r = 0; r < rows_; ++r) Project(&row_major[r * kDim], &projected[r * kF]);

  // Segments (the starts that are not ascending inside (0, rows) are ignored), then leaves.
  const auto rows = static_cast<uint32_t>(rows_);
  segment_rows_.assign(1, 0);
  for (const uint32_t start : segment_starts) {
    if (start > segment_rows_.back() && start < rows) segment_rows_.push_back(start);
  }
  segment_rows_.push_back(rows);
  std::vector<uint32_t> order(rows_);
  std::iota(order.begin(), order.end(), 0u);
  std::vector<uint32_t> leaf_ends;
  segment_leaves_.assign(1, 0);
  for (size_t s = 0; s + 1 < segment_rows_.size(); ++s) {
    SplitIntoLeaves(order, segment_rows_[s], segment_rows_[s + 1], projected, leaf_ends);
    segment_leaves_.push_back(static_cast<uint32_t>(leaf_ends.size()));
  }

  // Tiles in leaf order, each leaf's box beside.
  leaf_tiles_.assign(1, 0);
  uint32_t leaf_begin = 0;
  for (const uint32_t leaf_end : leaf_ends) {
    leaf_tiles_.push_back(leaf_tiles_.back() +
                          ((leaf_end - leaf_begin + kScanTile - 1) / kScanTile));
    leaf_begin = leaf_end;
  }
  const size_t tiles = leaf_tiles_.back();
  tiles_.assign(tiles * kScanTile * kDim, kFar);
  filter_tiles_.assign(tiles * kScanTile * kF, kFar);
  lane_rows_.assign(tiles * kScanTile, kNoRow);
  std::vector<float> leaf_boxes(leaf_ends.size() * 2 * kF);  // per leaf: low[kF], high[kF]
  leaf_begin = 0;
  for (size_t l = 0; l < leaf_ends.size(); ++l) {
    float* low = leaf_boxes.data() + (l * 2 * kF);
    float* high = low + kF;
    std::fill_n(low, kF, std::numeric_limits<float>::infinity());
    std::fill_n(high, kF, -std::numeric_limits<float>::infinity());
    for (uint32_t p = leaf_begin; p < leaf_ends[l]; ++p) {
      const uint32_t row = order[p];
      const size_t t = leaf_tiles_[l] + ((p - leaf_begin) / kScanTile);
      const uint32_t lane = (p - leaf_begin) % kScanTile;
      lane_rows_[(t * kScanTile) + lane] = row;
      float* tile = tiles_.data() + (t * kScanTile * kDim);
      for (uint32_t d = 0; d < kDim; ++d)
        tile[(size_t{d} * kScanTile) + lane] = row_major[(size_t{row} * kDim) + d];
      float* filter = filter_tiles_.data() + (t * kScanTile * kF);
      for (uint32_t i = 0; i < kF; ++i) {
        const float x = projected[(size_t{row} * kF) + i];
        filter[(size_t{i} * kScanTile) + lane] = x;
        low[i] = std::min(low[i], x);
        high[i] = std::max(high[i], x);
      }
    }
    leaf_begin = leaf_ends[l];
  }

  // Each segment's box tree: level 0 its leaves' boxes, each level above the union of 8 boxes of
  // the one below, up to a level of at most 8. A level is stored as groups of 8 boxes (the
  // box_group layout), padded with far boxes.
  segment_levels_.assign(1, 0);
  std::vector<float> level_boxes, above;
  for (size_t s = 0; s + 1 < segment_leaves_.size(); ++s) {
    level_boxes.assign(leaf_boxes.begin() + (ptrdiff_t{segment_leaves_[s]} * 2 * kF),
                       leaf_boxes.begin() + (ptrdiff_t{segment_leaves_[s + 1]} * 2 * kF));
    while (true) {
      const auto count = static_cast<uint32_t>(level_boxes.size() / (size_t{2} * kF));
      const uint32_t groups = (count + kScanTile - 1) / kScanTile;
      levels_.push_back(
          {static_cast<uint32_t>(boxes_.size() / (size_t{2} * kScanTile * kF)), count});
      boxes_.resize(boxes_.size() + (size_t{groups} * 2 * kScanTile * kF), kFar);
      float* stored = boxes_.data() + (size_t{levels_.back().first_group} * 2 * kScanTile * kF);
      for (uint32_t b = 0; b < count; ++b) {
        float* group = stored + (size_t{b / kScanTile} * 2 * kScanTile * kF) + (b % kScanTile);
        for (uint32_t i = 0; i < kF; ++i) {
          group[size_t{i} * 2 * kScanTile] = level_boxes[(size_t{b} * 2 * kF) + i];
          group[(size_t{i} * 2 * kScanTile) + kScanTile] =
              level_boxes[(size_t{b} * 2 * kF) + kF + i];
        }
      }
      if (count <= kScanTile) break;
      above.assign(size_t{groups} * 2 * kF, 0.0f);
      for (uint32_t g = 0; g < groups; ++g) {
        float* low = above.data() + (size_t{g} * 2 * kF);
        float* high = low + kF;
        std::fill_n(low, kF, std::numeric_limits<float>::infinity());
        std::fill_n(high, kF, -std::numeric_limits<float>::infinity());
        for (uint32_t b = g * kScanTile; b < std::min(count, (g + 1) * kScanTile); ++b) {
          for (uint32_t i = 0; i < kF; ++i) {
            low[i] = std::min(low[i], level_boxes[(size_t{b} * 2 * kF) + i]);
            high[i] = std::max(high[i], level_boxes[(size_t{b} * 2 * kF) + kF + i]);
          }
        }
      }
      level_boxes.swap(above);
    }
    segment_levels_.push_back(static_cast<uint32_t>(levels_.size()));
  }
}

std::pair<uint32_t, uint32_t> ScanRows::SegmentsOf(uint32_t first_row, uint32_t end_row) const {
  if (first_row >= end_row || segment_rows_.size() < 2) return {0, 0};
  const auto segment_of = [&](uint32_t row) {
    return static_cast<uint32_t>(std::upper_bound(segment_rows_.begin(), segment_rows_.end(), row) -
                                 segment_rows_.begin() - 1);
  };
  const auto segments = static_cast<uint32_t>(segment_rows_.size() - 1);
  const uint32_t last = std::min(segment_of(end_row - 1), segments - 1);
  return {std::min(segment_of(first_row), last), last + 1};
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
                   const ScanFilter& filter, std::span<Transition> out, LeafPruning pruning) {
  const uint32_t last = std::min<uint32_t>(filter.last, static_cast<uint32_t>(rows.rows()));
  if (out.empty() || filter.first >= last) return 0;
#if defined(__x86_64__)
  if (HasAvx2()) return SearchAvx2(rows, query, clip_ids, filter, last, out, pruning);
#endif
  return SearchPortable(rows, query, clip_ids, filter, last, out, pruning);
}

}  // namespace mogra
