#pragma once
// The solver's one parallel-loop and reduction utility. Every loop splits its range statically
// and every sum has a fixed order, so a result never depends on the number of threads.
//
//   const int nt = threadsFor(n, resolveThreads(settings.threads));
//   forRange(0, n, nt, [&](std::size_t i0, std::size_t i1) { for (auto i = i0; i < i1; ++i) y[i] += a * x[i]; });
//   const double xy = chunkedDot(x, y, 0, n, nt);
#include <cstddef>

#include <omp.h>

namespace poresph::detail {

/// Resolves a `threads` setting: 0 = every core OpenMP offers.
int resolveThreads(int threads);

/// Threads worth using on `n` elements: at most `threads`, one per 20,000 elements, because a pass
/// over a small range is shorter than the fork and barrier that split it.
int threadsFor(std::size_t n, int threads);

/// fn(i0, i1) on one contiguous piece of [begin, end) per thread (threadsFor(end - begin, threads) of them).
template <class Fn>
void forRange(std::size_t begin, std::size_t end, int threads, Fn&& fn) {
  if (end <= begin) return;
  const std::size_t len = end - begin;
  const int nt = threadsFor(len, threads);
  if (nt == 1) {
    fn(begin, end);
    return;
  }
#pragma omp parallel num_threads(nt)
  {
    const std::size_t id = std::size_t(omp_get_thread_num()), n = std::size_t(omp_get_num_threads());
    fn(begin + len * id / n, begin + len * (id + 1) / n);
  }
}

/// sum_i a_i b_i over [begin, end) in fixed chunks: chunk sums in any thread, added in chunk order.
double chunkedDot(const double* a, const double* b, std::size_t begin, std::size_t end, int threads);

}  // namespace poresph::detail
