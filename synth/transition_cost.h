// The transition cost: the paper's g_smooth term, in one function.
//
// Between clip A (its end feature a) and clip B (its start feature b), both boundary features
// (boundary_features.h):
//
//   cost(A → B) = Σ_d  ( s_d · (a_d − b_d) )²,     s_d = w_block(d) / ( sqrt(n_block(d)) · σ_d )
//
// σ_d is dimension d's standard deviation over every boundary feature of the database (starts
// and ends pooled); w_block is the block's weight (TransitionWeights) and n_block its number of
// dimensions, so each block adds about w² to the cost of two unrelated boundaries, however many
// dimensions it has. A dimension constant over the database (σ_d < 1e-9) gets s_d = 0. The cost
// is dimensionless and >= 0; 0 means the boundaries agree in pose and velocity.
//
// TransitionNormaliser holds the s_d. Features are normalised once (x_d · s_d) when the index is
// built, and TransitionCost is then the squared Euclidean distance of normalised features: the
// index (FLANN's L2 is the same sum), the brute-force path, synthesis and the reports all call
// TransitionCost, and every cost the index returns is recomputed with it.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/result.h"
#include "synth/boundary_features.h"

namespace mogra {

// Relative weights of the blocks (see boundary_features.h), stored with the index.
struct TransitionWeights {
  float pose = 1.0f;
  float joint_velocity = 1.0f;
  float root_velocity = 1.0f;
  float turning = 0.5f;  // one dimension, and mostly hip sway at a strike: a lighter voice
  float Of(BoundaryBlock block) const;
  friend bool operator==(const TransitionWeights&, const TransitionWeights&) = default;
};

class TransitionNormaliser {
 public:
  TransitionNormaliser() = default;
  // Fits σ over `rows` (row-major, n × kBoundaryDimension raw features). Fails (kInvalidInput) on
  // no rows, a ragged size, a non-finite value or a negative weight.
  static Result<TransitionNormaliser> Fit(std::span<const float> rows,
                                          const TransitionWeights& weights);
  // From stored scales (a saved index); fails unless there are kBoundaryDimension finite ones.
  static Result<TransitionNormaliser> FromScales(std::span<const float> scales,
                                                 const TransitionWeights& weights);

  // out_d = raw_d · s_d. Both spans hold kBoundaryDimension values. Allocates nothing.
  void Apply(std::span<const float> raw, std::span<float> out) const;
  // Every row of a row-major matrix in place.
  void ApplyRows(std::span<float> rows) const;

  std::span<const float> scales() const { return scales_; }
  const TransitionWeights& weights() const { return weights_; }

 private:
  std::array<float, kBoundaryDimension> scales_{};
  TransitionWeights weights_;
};

// THE transition cost of normalised features: A's end, B's start (kBoundaryDimension floats
// each). No allocation, no branches on the data; safe to call millions of times from any thread.
inline float TransitionCost(const float* end_a, const float* start_b) {
  float sum = 0.0f;
  for (uint32_t d = 0; d < kBoundaryDimension; ++d) {
    const float diff = end_a[d] - start_b[d];
    sum += diff * diff;
  }
  return sum;
}
inline float TransitionCost(std::span<const float> end_a, std::span<const float> start_b) {
  return TransitionCost(end_a.data(), start_b.data());
}

}  // namespace mogra
