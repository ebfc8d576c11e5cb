#include "common/parallel.hpp"

#include "common/team.hpp"

#include <algorithm>
#include <vector>

namespace poresph::detail {

int resolveThreads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

int threadsFor(std::size_t n, int threads) {
  return std::max(1, std::min(resolveThreads(threads), int(1 + n / 20000)));
}

namespace {
constexpr std::size_t kChunk = Member::kChunk;

/// One chunk's sum; every dot product of the solver adds these in chunk order.
__attribute__((noinline)) double chunkDot(const double* a, const double* b, std::size_t i0, std::size_t i1) {
  double sum = 0.0;
#pragma omp simd reduction(+ : sum)
  for (std::size_t i = i0; i < i1; ++i) sum += a[i] * b[i];
  return sum;
}
}  // namespace

double chunkedDot(const double* a, const double* b, std::size_t begin, std::size_t end, int threads) {
  if (end <= begin) return 0.0;
  const long chunks = long((end - begin + kChunk - 1) / kChunk);
  std::vector<double> part(static_cast<std::size_t>(chunks));
  const int nt = chunks < 4 ? 1 : threads;
#pragma omp parallel for num_threads(nt) schedule(static)
  for (long c = 0; c < chunks; ++c) {
    const std::size_t i0 = begin + std::size_t(c) * kChunk, i1 = std::min(end, i0 + kChunk);
    part[std::size_t(c)] = chunkDot(a, b, i0, i1);
  }
  double sum = 0.0;
  for (double p : part) sum += p;
  return sum;
}

std::pair<std::size_t, std::size_t> Member::range(std::size_t begin, std::size_t end, std::size_t grain) const {
  if (end <= begin) return {begin, begin};
  const std::size_t len = end - begin;
  // Inside a team every phase ends with a sync whether or not it is split, so a range is worth
  // splitting from far fewer elements than a new parallel region (threadsFor's 20,000).
  constexpr std::size_t kPerThread = 2000;
  const std::size_t n = std::min(std::size_t(size_), 1 + len * grain / kPerThread);
  const std::size_t id = std::size_t(id_);
  if (id >= n) return {end, end};
  return {begin + len * id / n, begin + len * (id + 1) / n};
}

std::vector<double>& Member::parts(std::size_t chunks) const {
  std::vector<double>& part = shared_->part[std::size_t(dots_++ & 1)];
  if (leader() && part.size() < chunks) part.resize(chunks);
  sync();  // part is sized, and every thread has finished reading the sum before last
  return part;
}

double Member::dot(const double* a, const double* b, std::size_t begin, std::size_t end) const {
  return chunked(begin, end, [&](std::size_t i0, std::size_t i1) { return chunkDot(a, b, i0, i1); });
}

const Member& Member::solo() {
  static thread_local Shared shared;  // a default barrier is one thread's: wait() returns at once
  static thread_local const Member m(0, 1, &shared);
  return m;
}

}  // namespace poresph::detail
