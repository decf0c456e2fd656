// Subsequence dynamic time warping: where, anywhere in a long target sequence, a short query
// sequence occurs, allowing it to be performed faster or slower.
//
// Both sequences are row-major arrays of `dimension` floats per row. The query is matched at
// half the target's row rate: query row i is compared with target row j(i), where
//   j(i) - j(i - 1) ∈ {1, 2, …, max_step}
// so a step of 2 is the query's own tempo and the whole match may last from half the query's
// duration to max_step / 2 times it (with the default 6: a wave twice as fast, a bow three
// times as slow). The match may start at any target row
// (that is what makes it a subsequence match). A path's cost is
//   (Σ_i |q_i − t_j(i)| + step_penalty · Σ_i |j(i) − j(i − 1) − 2|) / query_rows
// with |·| the Euclidean distance: the mean distance per query row, so costs of queries of
// different lengths compare, plus a small price for every change of tempo that keeps the path
// from wandering when two rows are about as close.
//
// For every target row j, SubsequenceDtw writes the cost of the best path whose last query row
// sits at j, and the target row where that path starts. Rows where no path can end (fewer than
// query_rows target rows before them) get +infinity. Time O(query_rows · target_rows ·
// (dimension + max_step)); memory: the workspace holds two target-length rows of costs and starts,
// sized on first use and reused afterwards (no allocation per cell or per call once warm).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace mogra {

struct SubsequenceDtwOptions {
  // Cost per unit of tempo change per query row, in the features' distance units. Feature
  // distances between two performances of one gesture are about 0.2–0.5 (motion_features.h
  // units); 0.02 only decides between near ties.
  float step_penalty = 0.02f;
  // The longest step (>= 1; 2 is the query's tempo). 6: up to three times as slow. Performers
  // of one gesture differ that much (Bandai Namco's bows last 2.3 s to 7.4 s); with 4 (twice as
  // slow) a slow performance is matched in two halves (docs/benchmarks.md).
  uint32_t max_step = 6;
  // The path must start on target row 0 (a whole-segment alignment, not a subsequence search):
  // cost[target_rows - 1] is then the cost of the query performed over the whole target.
  bool anchored_start = false;
};

// Scratch space of SubsequenceDtw; keep one per thread and pass it to every call.
struct DtwWorkspace {
  std::vector<float> previous, current;
  std::vector<uint32_t> previous_start, current_start;
};

// `query` holds query_rows × dimension values, `target` target_rows × dimension; `cost` and
// `start` must hold target_rows elements each. A query of no rows, or a dimension of 0, leaves
// every cost at +infinity.
void SubsequenceDtw(std::span<const float> query, std::span<const float> target, uint32_t dimension,
                    const SubsequenceDtwOptions& options, DtwWorkspace& workspace,
                    std::span<float> cost, std::span<uint32_t> start);

}  // namespace mogra
