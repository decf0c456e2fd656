// Eigenvectors of a small symmetric matrix (cyclic Jacobi rotations), in double precision.
//
// For the principal axes of feature sets of a few dozen dimensions (synth/exhaustive_search.h
// projects boundary features on their first axes). Jacobi is slow for large matrices (O(n³) per
// sweep) and exact to rounding for small ones, which is the case here: 34 × 34 converges in
// under ten sweeps. No dependency of the project offers an eigen solver (GLM stops at 4 × 4).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace mogra {

struct SymmetricEigen {
  std::vector<double> values;   // n eigenvalues, largest first
  std::vector<double> vectors;  // n × n, row i = the unit eigenvector of values[i]
};

// The eigen decomposition of the symmetric n × n matrix `a` (row-major; only its upper triangle
// is read). Ties keep the order of the Jacobi result; the sign of each vector makes its largest
// component positive, so the result is deterministic. An empty span gives an empty result.
SymmetricEigen DecomposeSymmetric(std::span<const double> a, size_t n);

}  // namespace mogra
