#pragma once
// A float sparse matrix in sliced ELLPACK layout (SELL-8-128), for the multigrid's coarse
// operators: rows in slices of 8, each slice padded to its longest row and stored column-major
// (entry k of the 8 rows side by side), so a product runs 8 rows a vector with one gather per
// entry instead of a short reduction per row. Within each window of 128 rows the rows are sorted
// by length before they are sliced, so a slice's rows are alike and little is padding (an
// aggregation's coarse rows vary: unsorted, a third of the entries were padding). Each row's sum
// runs over its entries in CSR order, so the result of a row depends on neither the thread split
// nor its slice.
//
//   SlicedMatrix S(K, 2);                               // K: row-major CSR (double), 2 threads
//   slicedProduct(S, mass, x, y, nullptr, 0, 1, 0, 1, 0, S.slices());   // y = K x
#include <cstddef>
#include <cstdint>
#include <vector>

#include "linear/shifted_product.hpp"

namespace poresph::detail {

class SlicedMatrix {
 public:
  static constexpr std::size_t kLanes = 8;
  static constexpr std::size_t kWindow = 128;  // rows sorted by length within each window (a multiple of kLanes)
  SlicedMatrix() = default;
  /// K's entries rounded to float, the slices filled on `threads` threads.
  SlicedMatrix(const RowMatrix& K, int threads);
  std::size_t rows() const { return rows_; }
  std::size_t slices() const { return start_.empty() ? 0 : start_.size() - 1; }
  /// Stored entries, padding included.
  std::size_t stored() const { return val_.size(); }

 private:
  friend void slicedProduct(const SlicedMatrix&, const float*, const float*, float*, const float*, float, float,
                            float, float, std::size_t, std::size_t);
  std::size_t rows_ = 0;
  std::vector<std::int64_t> start_;  // per slice, its first entry (kLanes entries per column)
  std::vector<int> row_;             // per slice lane, the row it holds (lanes past the last row: unused)
  std::vector<int> col_;             // padding: column 0, value 0
  std::vector<float> val_;
};

/// Rows of slices [slice0, slice1) of y = gamma base + delta (a diag(mass) + s K) x (gamma = 0
/// ignores base; base may be y). Compiled for AVX-512, AVX2 and the baseline, chosen at load time.
void slicedProduct(const SlicedMatrix& K, const float* mass, const float* x, float* y, const float* base, float a,
                   float s, float gamma, float delta, std::size_t slice0, std::size_t slice1);

}  // namespace poresph::detail
