// The exact transition search: every candidate row scanned, k best kept (issue 21).
//
// Below a measured size (TransitionIndexOptions::exhaustive_threshold) scanning every candidate
// beats any tree, and it is exact. The scan works on a tiled structure-of-arrays copy of the
// normalised features: rows are grouped in tiles of kScanTile, and inside a tile dimension d of
// the tile's rows is contiguous, so the inner loop computes kScanTile costs at once with plain
// vector arithmetic and no horizontal sums. Each cost accumulates (q_d − x_d)² over d = 0, 1, …
// in the same order as TransitionCost, so the costs are bit-identical to TransitionCost's (the
// unit tests compare them with ==; no FMA contraction happens in the baseline x86-64 build).
//
// First pass: the projections (see ScanRows) of a whole tile; only a tile with a lane that may
// still enter the k best is summed in full. Skipping is exact: the projected distance is
// compared with the k-th best widened by the projection's rounding error, so a row that belongs
// to the k best is never skipped.
//
// The k best are kept in the caller's span, sorted by (cost, clip id), by OfferTransition: the
// one ordering rule of every transition query (the FLANN path re-ranks its candidates with it).
// A candidate is only offered when its cost is at most the current k-th best, so after the
// first k rows the scan's work per row is the cost and one comparison. Nothing is allocated once
// the scratch has grown to the range.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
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
// long; drops `t` when the span is full and `t` is not better than its last entry.
void OfferTransition(std::span<Transition> out, size_t& n, const Transition& t);

inline constexpr uint32_t kScanTile = 8;

// How many dimensions the scan's first pass sums (see ScanRows).
inline constexpr uint32_t kScanFilterDimensions = 8;

// The normalised features of every row, tiled: tile t holds rows [t·8, t·8 + 8), as
// kBoundaryDimension groups of 8 floats (dimension-major). The last tile is padded with zeros
// (padding rows are never reported).
//
// Beside it, the filter tiles: the same rows projected on the kScanFilterDimensions principal
// axes of these rows (the largest eigenvalues of their covariance, core/symmetric_eigen.h),
// 8 floats per axis. An orthonormal projection never lengthens a vector, so the squared
// distance of the projections is a lower bound of the cost: the scan sums it first, and a tile
// whose every lane is already above the k-th best is skipped without reading its 34
// dimensions. The first 8 axes hold about 73% of the variance of the corpus' features (the
// 8 largest raw dimensions 45%), and the pass reads a quarter of the memory: a scan over a
// large range is memory-bound (docs/transitions.md).
class ScanRows {
 public:
  ScanRows() = default;
  // From a row-major rows × kBoundaryDimension matrix.
  explicit ScanRows(std::span<const float> row_major);
  size_t rows() const { return rows_; }
  const float* tile(size_t t) const { return tiles_.data() + t * kScanTile * kBoundaryDimension; }
  const float* filter_tile(size_t t) const {
    return filter_tiles_.data() + t * kScanTile * kScanFilterDimensions;
  }
  // `query` (kBoundaryDimension floats) on the filter's axes, as the filter tiles hold rows
  // (kScanFilterDimensions floats). Returns how far, as a distance, the projected distance of
  // `query` to any row may be from its exact value through float rounding: the scan widens its
  // bound by it.
  float Project(const float* query, float* projected) const;
  size_t bytes() const { return (tiles_.size() + filter_tiles_.size()) * sizeof(float); }

 private:
  std::vector<float> tiles_;
  std::vector<float> filter_tiles_;
  std::array<double, size_t{kScanFilterDimensions} * kBoundaryDimension> axes_{};  // row i = axis i
  std::array<double, kBoundaryDimension> mean_{};
  float largest_norm_ = 0.0f;  // of the centred rows
  size_t rows_ = 0;
};

// Per-thread buffers of the scan (one lower bound per tile), grown on demand and never shrunk.
struct ScanScratch {
  std::vector<float> tile_bounds;
};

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
                   const ScanFilter& filter, std::span<Transition> out, ScanScratch& scratch);

}  // namespace mogra
