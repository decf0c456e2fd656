#include "core/symmetric_eigen.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mogra {

SymmetricEigen DecomposeSymmetric(std::span<const double> a, size_t n) {
  SymmetricEigen out;
  if (n == 0 || a.size() < n * n) return out;
  std::vector<double> m(n * n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) m[(i * n) + j] = i <= j ? a[(i * n) + j] : a[(j * n) + i];
  std::vector<double> v(n * n, 0.0);  // columns: the eigenvectors
  for (size_t i = 0; i < n; ++i) v[(i * n) + i] = 1.0;
  // Cyclic sweeps until the off-diagonal mass is rounding noise (50 sweeps is far beyond what a
  // symmetric matrix needs: convergence is quadratic once the rotations are small).
  for (int sweep = 0; sweep < 50; ++sweep) {
    double off = 0.0, diagonal = 0.0;
    for (size_t i = 0; i < n; ++i) {
      diagonal += m[(i * n) + i] * m[(i * n) + i];
      for (size_t j = i + 1; j < n; ++j) off += m[(i * n) + j] * m[(i * n) + j];
    }
    if (off <= 1e-30 * std::max(diagonal, 1e-300)) break;
    for (size_t p = 0; p < n; ++p) {
      for (size_t q = p + 1; q < n; ++q) {
        const double apq = m[(p * n) + q];
        if (apq == 0.0) continue;
        const double theta = (m[(q * n) + q] - m[(p * n) + p]) / (2.0 * apq);
        const double t = std::copysign(1.0, theta) / (std::fabs(theta) + std::hypot(theta, 1.0));
        const double c = 1.0 / std::hypot(t, 1.0), s = t * c;
        for (size_t k = 0; k < n; ++k) {  // columns p and q of m
          const double mkp = m[(k * n) + p], mkq = m[(k * n) + q];
          m[(k * n) + p] = (c * mkp) - (s * mkq);
          m[(k * n) + q] = (s * mkp) + (c * mkq);
        }
        for (size_t k = 0; k < n; ++k) {  // rows p and q
          const double mpk = m[(p * n) + k], mqk = m[(q * n) + k];
          m[(p * n) + k] = (c * mpk) - (s * mqk);
          m[(q * n) + k] = (s * mpk) + (c * mqk);
        }
        for (size_t k = 0; k < n; ++k) {
          const double vkp = v[(k * n) + p], vkq = v[(k * n) + q];
          v[(k * n) + p] = (c * vkp) - (s * vkq);
          v[(k * n) + q] = (s * vkp) + (c * vkq);
        }
      }
    }
  }
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t x, size_t y) { return m[(x * n) + x] > m[(y * n) + y]; });
  out.values.resize(n);
  out.vectors.resize(n * n);
  for (size_t r = 0; r < n; ++r) {
    const size_t col = order[r];
    out.values[r] = m[(col * n) + col];
    size_t largest = 0;
    for (size_t k = 1; k < n; ++k)
      if (std::fabs(v[(k * n) + col]) > std::fabs(v[(largest * n) + col])) largest = k;
    const double sign = v[(largest * n) + col] < 0.0 ? -1.0 : 1.0;
    for (size_t k = 0; k < n; ++k) out.vectors[(r * n) + k] = sign * v[(k * n) + col];
  }
  return out;
}

}  // namespace mogra
