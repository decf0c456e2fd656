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
// The k best are kept in the caller's span, sorted by (cost, clip id), by OfferTransition: the
// one ordering rule of every transition query (the FLANN path re-ranks its candidates with it).
// A candidate is only offered when its cost is at most the current k-th best, so after the
// first k rows the scan's work per row is the cost and one comparison. Nothing is allocated.
#pragma once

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

// The normalised features of every row, tiled: tile t holds rows [t·8, t·8 + 8), as
// kBoundaryDimension groups of 8 floats (dimension-major). The last tile is padded with zeros
// (padding rows are never reported).
class ScanRows {
 public:
  ScanRows() = default;
  // From a row-major rows × kBoundaryDimension matrix.
  explicit ScanRows(std::span<const float> row_major);
  size_t rows() const { return rows_; }
  const float* tile(size_t t) const { return tiles_.data() + t * kScanTile * kBoundaryDimension; }
  size_t bytes() const { return tiles_.size() * sizeof(float); }

 private:
  std::vector<float> tiles_;
  size_t rows_ = 0;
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
                   const ScanFilter& filter, std::span<Transition> out);

}  // namespace mogra
