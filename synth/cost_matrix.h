// The clip-to-clip transition cost matrix, for people to look at (`mogra transitions --matrix`).
//
// Row i is "from" clip i (its end), column j is "to" clip j (its start); value = TransitionCost.
// Written as a single-channel FLOAT OpenEXR image (channel "Y", ZIP; width = height = clips, the
// clip ids in the header attribute "mogra.clips", comma-separated, row order = column order) and
// as an 8-bit RGB PNG heat map (dark blue = smooth, yellow = rough; the colour scale runs from
// 0 to the 95th percentile of the costs, higher costs saturate).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"
#include "synth/transition_index.h"

namespace mogra {

struct CostMatrix {
  std::vector<int64_t> clip_ids;  // one per row and per column
  std::vector<float> costs;       // clip_ids.size()², row-major
  size_t size() const { return clip_ids.size(); }
};

// Every pair of rows of `symbol` (kAnySymbol: every row of the index). Fails (kInvalidInput) for
// a symbol out of range, or (kUnsupported) beyond 16384 clips (a 1 GiB matrix).
Result<CostMatrix> ComputeCostMatrix(const TransitionIndex& index, int32_t symbol);

// Both write atomically. The PNG's colour scale is returned through `scale_max` when given.
Status WriteCostMatrixExr(const CostMatrix& matrix, const std::string& path);
Status WriteCostMatrixPng(const CostMatrix& matrix, const std::string& path,
                          float* scale_max = nullptr);

}  // namespace mogra
