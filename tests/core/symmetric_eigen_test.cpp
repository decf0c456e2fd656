#include "core/symmetric_eigen.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace mogra {
namespace {

TEST(SymmetricEigen, DiagonalMatrixGivesItsEntriesLargestFirst) {
  const std::vector<double> a = {1, 0, 0, 0, 3, 0, 0, 0, 2};
  const SymmetricEigen e = DecomposeSymmetric(a, 3);
  ASSERT_EQ(e.values.size(), 3u);
  EXPECT_DOUBLE_EQ(e.values[0], 3.0);
  EXPECT_DOUBLE_EQ(e.values[1], 2.0);
  EXPECT_DOUBLE_EQ(e.values[2], 1.0);
  EXPECT_DOUBLE_EQ(e.vectors[1], 1.0);  // row 0 = the y axis, sign made positive
  EXPECT_DOUBLE_EQ(e.vectors[(1 * 3) + 2], 1.0);
}

// A random 34 × 34 covariance (the boundary features' size): A v = λ v for every pair, the
// vectors orthonormal, the values sorted and their sum the trace.
TEST(SymmetricEigen, RandomCovarianceIsDecomposedToRounding) {
  constexpr size_t kN = 34;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> x(200 * kN);
  for (double& v : x) v = noise(rng);
  std::vector<double> a(kN * kN, 0.0);
  for (size_t r = 0; r < 200; ++r) {
    for (size_t i = 0; i < kN; ++i) {
      for (size_t j = 0; j < kN; ++j) {
        a[(i * kN) + j] += x[(r * kN) + i] * x[(r * kN) + j] * double(i + 1) / 200.0;
      }
    }
  }
  for (size_t i = 0; i < kN; ++i) {  // make it symmetric (the scaling by i + 1 above was not)
    for (size_t j = i + 1; j < kN; ++j) a[(j * kN) + i] = a[(i * kN) + j];
  }
  const SymmetricEigen e = DecomposeSymmetric(a, kN);
  ASSERT_EQ(e.values.size(), kN);
  double trace = 0.0, sum = 0.0;
  for (size_t i = 0; i < kN; ++i) {
    trace += a[(i * kN) + i];
    sum += e.values[i];
    if (i > 0) {
      EXPECT_GE(e.values[i - 1], e.values[i]);
    }
    for (size_t r = 0; r < kN; ++r) {
      double av = 0.0;
      for (size_t c = 0; c < kN; ++c) av += a[(r * kN) + c] * e.vectors[(i * kN) + c];
      EXPECT_NEAR(av, e.values[i] * e.vectors[(i * kN) + r], 1e-9) << i << " " << r;
    }
    for (size_t j = 0; j < kN; ++j) {
      double dot = 0.0;
      for (size_t c = 0; c < kN; ++c) dot += e.vectors[(i * kN) + c] * e.vectors[(j * kN) + c];
      EXPECT_NEAR(dot, i == j ? 1.0 : 0.0, 1e-12);
    }
  }
  EXPECT_NEAR(sum, trace, 1e-9);
}

TEST(SymmetricEigen, EmptyOrShortInputGivesNothing) {
  EXPECT_TRUE(DecomposeSymmetric({}, 0).values.empty());
  const std::vector<double> short_input = {1, 2, 3};
  EXPECT_TRUE(DecomposeSymmetric(short_input, 2).values.empty());
}

}  // namespace
}  // namespace mogra
