// SlicedMatrix: the SELL-8 copy of a CSR matrix, and its cloned product kernel.
#include "linear/sliced_matrix.hpp"

#include <algorithm>
#include <numeric>

#include "common/parallel.hpp"

namespace poresph::detail {

SlicedMatrix::SlicedMatrix(const RowMatrix& K, int threads) : rows_(std::size_t(K.rows())) {
  static_assert(kWindow % kLanes == 0);
  const int* outer = K.outerIndexPtr();
  const int* inner = K.innerIndexPtr();
  const double* value = K.valuePtr();
  const std::size_t n = rows_, slices = (n + kLanes - 1) / kLanes;
  auto length = [&](int i) { return outer[i + 1] - outer[i]; };
  row_.resize(slices * kLanes);
  std::iota(row_.begin(), row_.end(), 0);
  for (std::size_t w = 0; w < n; w += kWindow)  // longest first; ties keep row order
    std::stable_sort(row_.begin() + long(w), row_.begin() + long(std::min(n, w + kWindow)),
                     [&](int i, int j) { return length(i) > length(j); });
  start_.assign(slices + 1, 0);
  for (std::size_t c = 0; c < slices; ++c) {
    int width = 0;
    for (std::size_t l = c * kLanes; l < std::min(n, (c + 1) * kLanes); ++l) width = std::max(width, length(row_[l]));
    start_[c + 1] = start_[c] + std::int64_t(width) * std::int64_t(kLanes);
  }
  col_.assign(std::size_t(start_[slices]), 0);
  val_.assign(std::size_t(start_[slices]), 0.0f);
  forRange(0, slices, threads, [&](std::size_t c0, std::size_t c1) {
    for (std::size_t c = c0; c < c1; ++c)
      for (std::size_t l = 0; l < kLanes && c * kLanes + l < n; ++l) {
        const int i = row_[c * kLanes + l];
        for (int p = outer[i]; p < outer[i + 1]; ++p) {
          const std::size_t at = std::size_t(start_[c]) + std::size_t(p - outer[i]) * kLanes + l;
          col_[at] = inner[p];
          val_[at] = float(value[p]);
        }
      }
  });
}

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define PORESPH_SLICED_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PORESPH_SLICED_CLONES
#endif

PORESPH_SLICED_CLONES
void slicedProduct(const SlicedMatrix& K, const float* mass, const float* x, float* y, const float* base, float a,
                   float s, float gamma, float delta, std::size_t slice0, std::size_t slice1) {
  constexpr std::size_t L = SlicedMatrix::kLanes;
  const bool keep = gamma != 0.0f;
  for (std::size_t c = slice0; c < slice1; ++c) {
    const std::size_t at = std::size_t(K.start_[c]), width = (std::size_t(K.start_[c + 1]) - at) / L;
    const int* col = K.col_.data() + at;
    const float* val = K.val_.data() + at;
    float sum[L] = {};
    for (std::size_t k = 0; k < width; ++k) {
#pragma omp simd
      for (std::size_t l = 0; l < L; ++l) sum[l] += val[k * L + l] * x[col[k * L + l]];
    }
    const std::size_t n = std::min(L, K.rows_ - c * L);
    for (std::size_t l = 0; l < n; ++l) {
      const std::size_t i = std::size_t(K.row_[c * L + l]);
      const float v = delta * (a * mass[i] * x[i] + s * sum[l]);
      y[i] = keep ? gamma * base[i] + v : v;
    }
  }
}

}  // namespace poresph::detail
