// The multigrid's float coarse operator (SELL-8 with rows sorted by length in windows of 128):
// its product is the CSR product in float row by row, in CSR order, to the last bit, whatever the
// rows' lengths and the split of the slices; the base, the mass and the scalars enter as documented.
#include <gtest/gtest.h>
#include <gsl/gsl_rng.h>

#include <vector>

#include "linear/sliced_matrix.hpp"

namespace {

using poresph::detail::RowMatrix;
using poresph::detail::SlicedMatrix;

/// n rows of lengths 1 to 40 (the last row empty), random columns and values.
RowMatrix randomMatrix(int n, unsigned long seed) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i + 1 < n; ++i) {
    const int len = 1 + int(gsl_rng_uniform_int(rng, 40));
    for (int k = 0; k < len; ++k) t.emplace_back(i, int(gsl_rng_uniform_int(rng, unsigned(n))), gsl_rng_uniform(rng) - 0.5);
  }
  gsl_rng_free(rng);
  RowMatrix K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

}  // namespace

TEST(SlicedMatrix, ProductEqualsTheRowByRowFloatSumInCsrOrder) {
  for (int n : {1, 7, 130, 1000}) {
    const RowMatrix K = randomMatrix(n, 3 + unsigned(n));
    const SlicedMatrix S(K, 2);
    EXPECT_EQ(S.rows(), std::size_t(n));
    EXPECT_GE(S.stored(), std::size_t(K.nonZeros()));
    std::vector<float> x(static_cast<std::size_t>(n)), mass(x), base(x);
    for (int i = 0; i < n; ++i) {
      x[std::size_t(i)] = float(0.25 + 0.001 * i);
      mass[std::size_t(i)] = float(1.0 + 0.01 * (i % 7));
      base[std::size_t(i)] = float(-0.5 + 0.002 * i);
    }
    const float a = 0.75f, s = 1.5f, gamma = 2.0f, delta = -1.0f;
    std::vector<float> y(static_cast<std::size_t>(n), 99.0f);
    // Two pieces of the slices, as two threads would take them.
    const std::size_t half = S.slices() / 2;
    poresph::detail::slicedProduct(S, mass.data(), x.data(), y.data(), base.data(), a, s, gamma, delta, 0, half);
    poresph::detail::slicedProduct(S, mass.data(), x.data(), y.data(), base.data(), a, s, gamma, delta, half,
                                   S.slices());
    for (int i = 0; i < n; ++i) {
      float sum = 0.0f;
      for (RowMatrix::InnerIterator it(K, i); it; ++it) sum += float(it.value()) * x[std::size_t(it.col())];
      const float v = delta * (a * mass[std::size_t(i)] * x[std::size_t(i)] + s * sum);
      EXPECT_EQ(y[std::size_t(i)], gamma * base[std::size_t(i)] + v) << "row " << i << " of " << n;
    }
  }
}

TEST(SlicedMatrix, SortedRowsPadLittle) {
  // Lengths 1 to 40 at random: unsorted slices of 8 would pad to about 36 entries a row.
  const RowMatrix K = randomMatrix(4096, 5);
  const SlicedMatrix S(K, 1);
  EXPECT_LT(double(S.stored()), 1.15 * double(K.nonZeros()));
}
