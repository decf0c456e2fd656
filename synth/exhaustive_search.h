// The exact transition search: the k best candidate rows, exactly (issue 21).
//
// Every cost is computed on a tiled structure-of-arrays copy of the normalised features: rows are
// grouped in tiles of kScanTile, and inside a tile dimension d of the tile's rows is contiguous,
// so the inner loop computes kScanTile costs at once with plain vector arithmetic and no
// horizontal sums. Each cost accumulates (q_d − x_d)² over d = 0, 1, … in the same order as
// TransitionCost, so the costs are bit-identical to TransitionCost's (the unit tests compare them
// with ==; no FMA contraction happens in the baseline x86-64 build).
//
// Most rows are never summed in full: three lower bounds of the cost, each cheaper than the
// last, decide which rows can still enter the k best.
//  1. Leaves. The rows of each segment (one symbol's rows: a query never splits one) are
//     partitioned into leaves of at most kScanLeafRows rows, close together in the projected
//     space below (a kd split on it, median by median). Each leaf keeps the bounding box of its
//     rows' projections; the distance from the projected query to the box is a lower bound of
//     the cost of every row in it. The search sums every box bound (8 leaves at a time), visits
//     the leaf of the least first, then only the leaves whose bound does not exceed the k-th best.
//  2. Tiles. Inside a visited leaf, each tile's projected distances (8 floats per row) give a
//     bound per tile; only a tile with a lane that may still enter the k best is summed in full.
//  3. The full 34-dimension cost, offered to the k best.
// Skipping is exact: every bound is compared with the k-th best widened by the projection's
// rounding error, so a row that belongs to the k best is never skipped and the answers are the
// naive loop's (same rows, same costs, same order).
//
// The k best are kept in the caller's span, sorted by (cost, clip id), by OfferTransition: the
// one ordering rule of every transition query (the FLANN path re-ranks its candidates with it).
// A candidate is only offered when its cost is at most the current k-th best. Nothing is
// allocated once the scratch has grown to the range.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "synth/boundary_features.h"

namespace mogra {

// One answer of a transition query.
struct Transition {
  uint32_t row = 0;  // the candidate's row
  int64_t clip_id = 0;
  float cost = 0.0f;  // TransitionCost
};

// Inserts `t` into out[0 .. n), kept sorted by (cost, clip id) ascending and at most out.size()
// long; drops `t` when the span is full and `t` is not better than its last entry. Inline: the
// search calls it from its inner loop.
inline void OfferTransition(std::span<Transition> out, size_t& n, const Transition& t) {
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

inline constexpr uint32_t kScanTile = 8;

// How many dimensions the scan's first pass sums (see ScanRows).
inline constexpr uint32_t kScanFilterDimensions = 16;

// Rows per leaf (a multiple of kScanTile): measured by mogra_bench_transitions
// (docs/benchmarks.md).
inline constexpr uint32_t kScanLeafRows = 64;

// The normalised features of every row, tiled and grouped in leaves. Rows are stored in leaf
// order, not row order: tile t holds the rows lane_row(t, 0 … 7), as kBoundaryDimension groups of
// 8 floats (dimension-major). A leaf starts on a tile; lanes past its last row are padding
// (kNoRow), never reported, and hold a value far from every query.
//
// Beside it, the filter tiles: the same rows projected on the kScanFilterDimensions principal
// axes of all the rows (the largest eigenvalues of their covariance, core/symmetric_eigen.h),
// 8 floats per axis. An orthonormal projection never lengthens a vector, so the squared
// distance of the projections is a lower bound of the cost, and so is the squared distance of
// the projected query to a box that holds the projections. The first 8 axes hold about 73% of
// the variance of the corpus' features (the 8 largest raw dimensions 45%).
//
// Segments: `segment_starts` lists the first row of every segment after the first (ascending,
// each in (0, rows)); rows [0, s0), [s0, s1), …, [s_last, rows) are the segments. A leaf never
// crosses a segment, so a query over one segment visits only its leaves. Any range of rows can
// be asked (rows outside it are not reported), but one that splits a segment visits all of the
// segment's leaves.
class ScanRows {
 public:
  static constexpr uint32_t kNoRow = std::numeric_limits<uint32_t>::max();
  // Box levels per segment at most: 8-way over 2^32 rows in leaves of one row needs 12.
  static constexpr size_t kMaxLevels = 16;

  ScanRows() = default;
  // From a row-major rows × kBoundaryDimension matrix. Building sorts each segment into leaves:
  // O(rows · log rows).
  explicit ScanRows(std::span<const float> row_major,
                    std::span<const uint32_t> segment_starts = {});
  size_t rows() const { return rows_; }
  const float* tile(size_t t) const { return tiles_.data() + t * kScanTile * kBoundaryDimension; }
  const float* filter_tile(size_t t) const {
    return filter_tiles_.data() + t * kScanTile * kScanFilterDimensions;
  }
  uint32_t lane_row(size_t t, uint32_t lane) const { return lane_rows_[t * kScanTile + lane]; }
  // Leaf l holds tiles [leaf_first_tile(l), leaf_first_tile(l + 1)).
  uint32_t leaf_first_tile(size_t l) const { return leaf_tiles_[l]; }

  // A segment's box tree. Level 0 holds a box per leaf of the segment (in leaf order), each level
  // above a box per 8 boxes of the level below (their union), and the top level at most 8 boxes.
  // Box b of a level is lane b % 8 of group first_group + b / 8; the children of box b are the
  // boxes of group b of the level below.
  struct BoxLevel {
    uint32_t first_group = 0;
    uint32_t boxes = 0;
  };
  // Group g: for axis i, 8 boxes' lower corners, then their upper corners
  // (kScanFilterDimensions · 2 · 8 floats). Lanes past a level's last box are far away.
  const float* box_group(size_t g) const {
    return boxes_.data() + g * 2 * kScanTile * kScanFilterDimensions;
  }
  // Segments [first, end) that hold rows of [first_row, end_row).
  std::pair<uint32_t, uint32_t> SegmentsOf(uint32_t first_row, uint32_t end_row) const;
  uint32_t segment_first_leaf(uint32_t s) const { return segment_leaves_[s]; }
  std::span<const BoxLevel> segment_levels(uint32_t s) const {
    return {levels_.data() + segment_levels_[s], levels_.data() + segment_levels_[s + 1]};
  }
  // `query` (kBoundaryDimension floats) on the filter's axes, as the filter tiles hold rows
  // (kScanFilterDimensions floats). Returns how far, as a distance, the projected distance of
  // `query` to any row may be from its exact value through float rounding: the search widens
  // its bounds by it.
  float Project(const float* query, float* projected) const;
  size_t bytes() const {
    return (tiles_.size() + filter_tiles_.size() + boxes_.size()) * sizeof(float) +
           (lane_rows_.size() + leaf_tiles_.size() + segment_rows_.size() + segment_leaves_.size() +
            segment_levels_.size() + (2 * levels_.size())) *
               sizeof(uint32_t);
  }

 private:
  std::vector<float> tiles_;
  std::vector<float> filter_tiles_;
  std::vector<uint32_t> lane_rows_;       // per lane: its row, or kNoRow
  std::vector<uint32_t> leaf_tiles_;      // leaves() + 1 tile offsets
  std::vector<float> boxes_;              // box_group layout, every level of every segment
  std::vector<BoxLevel> levels_;          // each segment's, from level 0 up
  std::vector<uint32_t> segment_rows_;    // segments + 1 row offsets
  std::vector<uint32_t> segment_leaves_;  // segments + 1 leaf offsets
  std::vector<uint32_t> segment_levels_;  // segments + 1 offsets into levels_
  std::array<double, size_t{kScanFilterDimensions} * kBoundaryDimension> axes_{};  // row i = axis i
  std::array<double, kBoundaryDimension> mean_{};
  float largest_norm_ = 0.0f;  // of the centred rows
  size_t rows_ = 0;
};

// Leaves: kUseLeaves prunes whole leaves by their boxes. kEveryLeaf visits every leaf after the
// seed (every tile's projected bound computed, every row that may still enter the k best summed
// in full): the flat scan of session 7, the baseline the bench measures the tree against. The
// answers are the same.
enum class LeafPruning : uint8_t { kUseLeaves, kEveryLeaf };

// Which rows may be reported.
struct ScanFilter {
  uint32_t first = 0, last = 0;                                  // candidate rows [first, last)
  uint32_t excluded_row = std::numeric_limits<uint32_t>::max();  // e.g. the query itself
  const uint8_t* allowed = nullptr;  // per row, nonzero = may be reported; null: every row
};

// The k = out.size() rows of `filter`'s range with the smallest cost to `query`
// (kBoundaryDimension normalised floats), best first, ties by clip id (`clip_ids`: one per row);
// returns how many were written (min(k, rows allowed)). An empty range or span returns 0.
size_t ScanNearest(const ScanRows& rows, const float* query, const int64_t* clip_ids,
                   const ScanFilter& filter, std::span<Transition> out,
                   LeafPruning pruning = LeafPruning::kUseLeaves);

}  // namespace mogra
