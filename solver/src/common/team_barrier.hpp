#pragma once
// A barrier for the threads of one OpenMP team that spins briefly and then yields the core.
// The time loops synchronise twice per Heun step; OpenMP's own barriers spin hard, which on a
// machine shared with other jobs (more runnable threads than cores) makes a two-thread run many
// times slower than a one-thread run. Yielding keeps both cases fast. Release/acquire ordering on
// the generation counter publishes every write made before wait() to the threads leaving it.
#include <atomic>
#include <thread>

namespace poresph::detail {

class TeamBarrier {
 public:
  /// Call from one thread (e.g. inside `omp single`) before the team first waits.
  void reset(int threads) {
    threads_ = threads;
    count_.store(0, std::memory_order_relaxed);
  }

  void wait() {
    if (threads_ <= 1) return;
    const unsigned gen = generation_.load(std::memory_order_acquire);
    if (count_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
      count_.store(0, std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_release);
      return;
    }
    for (int spin = 0; generation_.load(std::memory_order_acquire) == gen; ++spin)
      if (spin > 256) std::this_thread::yield();
  }

 private:
  int threads_ = 1;
  std::atomic<int> count_{0};
  std::atomic<unsigned> generation_{0};
};

}  // namespace poresph::detail
