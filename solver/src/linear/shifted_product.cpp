// floatRowsProduct: the multigrid's float CSR rows (shifted_product.hpp), compiled for AVX-512,
// AVX2 and the baseline and chosen at load time (as the lattice sweeps). Each row's sum is
// reduced in the lanes of the clone's width: a fixed order on one machine whatever the thread
// count; the clones may differ in the last bits, as float preconditioner arithmetic may.
#include "linear/shifted_product.hpp"

namespace poresph::detail {

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define PORESPH_ROWS_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PORESPH_ROWS_CLONES
#endif

PORESPH_ROWS_CLONES
void floatRowsProduct(const int* outer, const int* inner, const float* val, const float* mass, const float* x,
                      float* y, const float* base, float a, float s, float gamma, float delta, std::size_t i0,
                      std::size_t i1) {
  const bool keep = gamma != 0.0f;
  for (std::size_t i = i0; i < i1; ++i) {
    float sum = 0.0f;
#pragma omp simd reduction(+ : sum)
    for (int p = outer[i]; p < outer[i + 1]; ++p) sum += val[p] * x[inner[p]];
    const float v = delta * (a * mass[i] * x[i] + s * sum);
    y[i] = keep ? gamma * base[i] + v : v;
  }
}

}  // namespace poresph::detail
