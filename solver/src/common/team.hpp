#pragma once
// One OpenMP parallel region for a whole solve. Team::run starts the region once; inside it every
// thread gets a Member that hands out its static piece of a range and meets the others at a
// spin-then-yield barrier (team_barrier.hpp). A CG solve with its multigrid cycles is then one
// region instead of one per vector operation, so on a machine whose other core is busy two threads
// are not slower than one, whatever the OpenMP wait policy (libgomp's default spins between
// regions). Pieces are static and every sum has a fixed order: no result depends on the thread count.
//
//   Team(threads).run([&](const Member& m) {
//     const auto [i0, i1] = m.range(0, n);
//     for (std::size_t i = i0; i < i1; ++i) y[i] += a * x[i];
//     m.sync();                                   // y complete on every thread
//     const double yy = m.dot(y.data(), y.data(), 0, n);   // the same value on every thread
//   });
#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include <omp.h>

#include "common/team_barrier.hpp"

namespace poresph::detail {

class Member {
 public:
  int id() const { return id_; }
  int size() const { return size_; }
  bool leader() const { return id_ == 0; }
  /// This thread's piece of [begin, end), each index standing for `grain` elements: one piece per
  /// 2,000 elements at most, all of it to the leader below that.
  std::pair<std::size_t, std::size_t> range(std::size_t begin, std::size_t end, std::size_t grain = 1) const;
  /// Waits until every thread of the team has arrived.
  void sync() const { barrier_->wait(); }
  /// sum_i a_i b_i over [begin, end) in fixed chunks added in chunk order (as chunkedDot), the
  /// same value on every thread. Contains a sync.
  double dot(const double* a, const double* b, std::size_t begin, std::size_t end) const;

  /// sum_i f(i) over [begin, end) in the same fixed chunks, the same value on every thread.
  template <class Fn>
  double sum(std::size_t begin, std::size_t end, Fn&& f) const {
    return chunked(begin, end, [&](std::size_t i0, std::size_t i1) {
      double s = 0.0;
      for (std::size_t i = i0; i < i1; ++i) s += f(i);
      return s;
    });
  }

  /// Elements per chunk of dot and sum.
  static constexpr std::size_t kChunk = 8192;

  /// A team of one, for calls made outside Team::run.
  static const Member& solo();

 private:
  friend class Team;
  struct Shared {
    TeamBarrier barrier;
    std::array<std::vector<double>, 2> part;  // chunk sums, alternating between consecutive dots
  };
  Member(int id, int size, Shared* shared) : id_(id), size_(size), barrier_(&shared->barrier), shared_(shared) {}
  int id_, size_;
  TeamBarrier* barrier_;
  /// The next chunk-sum buffer, at least `chunks` long (contains a sync).
  std::vector<double>& parts(std::size_t chunks) const;
  /// sum over the chunks of [begin, end) of chunk(i0, i1), the chunks split over the team, their
  /// sums added in chunk order by every member.
  template <class Chunk>
  double chunked(std::size_t begin, std::size_t end, Chunk&& chunk) const {
    if (end <= begin) return 0.0;
    const std::size_t chunks = (end - begin + kChunk - 1) / kChunk;
    std::vector<double>& part = parts(chunks);
    const std::size_t n = chunks < 4 ? 1 : std::size_t(size_), id = std::size_t(id_);
    if (id < n)
      for (std::size_t c = chunks * id / n; c < chunks * (id + 1) / n; ++c) {
        const std::size_t i0 = begin + c * kChunk;
        part[c] = chunk(i0, std::min(end, i0 + kChunk));
      }
    sync();
    double total = 0.0;
    for (std::size_t c = 0; c < chunks; ++c) total += part[c];
    return total;
  }
  Shared* shared_;
  mutable int dots_ = 0;
};

class Team {
 public:
  explicit Team(int threads) : threads_(threads < 1 ? 1 : threads) {}
  /// fn(member) on every thread of one parallel region. fn must not throw (an exception cannot
  /// leave an OpenMP region): keep a failure for after run() returns.
  template <class Fn>
  void run(Fn&& fn) const {
    Member::Shared shared;
    if (threads_ == 1) {
      shared.barrier.reset(1);
      const Member m(0, 1, &shared);
      fn(m);
      return;
    }
#pragma omp parallel num_threads(threads_)
    {
#pragma omp single
      shared.barrier.reset(omp_get_num_threads());  // the implicit barrier publishes it
      const Member m(omp_get_thread_num(), omp_get_num_threads(), &shared);
      fn(m);
    }
  }

 private:
  int threads_;
};

}  // namespace poresph::detail
