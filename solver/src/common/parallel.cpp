#include "common/parallel.hpp"

#include <algorithm>
#include <vector>

namespace poresph::detail {

int resolveThreads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

int threadsFor(std::size_t n, int threads) {
  return std::max(1, std::min(resolveThreads(threads), int(1 + n / 20000)));
}

double chunkedDot(const double* a, const double* b, std::size_t begin, std::size_t end, int threads) {
  constexpr std::size_t kChunk = 8192;
  if (end <= begin) return 0.0;
  const long chunks = long((end - begin + kChunk - 1) / kChunk);
  std::vector<double> part(static_cast<std::size_t>(chunks));
  const int nt = chunks < 4 ? 1 : threads;
#pragma omp parallel for num_threads(nt) schedule(static)
  for (long c = 0; c < chunks; ++c) {
    const std::size_t i0 = begin + std::size_t(c) * kChunk, i1 = std::min(end, i0 + kChunk);
    double sum = 0.0;
#pragma omp simd reduction(+ : sum)
    for (std::size_t i = i0; i < i1; ++i) sum += a[i] * b[i];
    part[std::size_t(c)] = sum;
  }
  double sum = 0.0;
  for (double p : part) sum += p;
  return sum;
}

}  // namespace poresph::detail
