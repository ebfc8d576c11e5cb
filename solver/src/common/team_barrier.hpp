#pragma once
// A barrier for the threads of one team (an OpenMP region, team.hpp) that spins for a while and
// then sleeps in the kernel (a Linux futex) until the last thread arrives. The time loops
// synchronise twice per Heun step and a CG iteration a few dozen times. The spin adapts: it grows
// while waits end within it (a quiet machine, where the others arrive in microseconds and a sleep
// and wake-up would cost more than the wait) and halves each time a wait outlasts it (a machine
// shared with other jobs, more runnable threads than cores, where the thread waited for may not
// even be running: sleeping gives it the core instead of spinning on it). Sequentially consistent operations on the generation
// counter and the sleeper count publish every write made before wait() to the threads leaving it
// and make a lost wake-up impossible (a sleeper either is seen by the last thread or sees the new
// generation; the futex itself rechecks the generation in the kernel).
#include <algorithm>
#include <atomic>
#include <climits>

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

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
    const unsigned gen = generation_.load();
    if (count_.fetch_add(1) + 1 == threads_) {
      count_.store(0, std::memory_order_relaxed);
      generation_.fetch_add(1);
      if (sleepers_.load() > 0) futex(FUTEX_WAKE_PRIVATE, INT_MAX);
      return;
    }
    const int limit = spin_.load(std::memory_order_relaxed);
    for (int spin = 0; spin < limit; ++spin) {
      if (generation_.load(std::memory_order_acquire) != gen) {
        if (limit < kMaxSpin) spin_.store(std::min(kMaxSpin, limit + limit / 8 + 16), std::memory_order_relaxed);
        return;
      }
      pause();
    }
    spin_.store(std::max(kMinSpin, limit / 2), std::memory_order_relaxed);
    sleepers_.fetch_add(1);
    while (generation_.load() == gen) futex(FUTEX_WAIT_PRIVATE, int(gen));
    sleepers_.fetch_sub(1);
  }

 private:
  static constexpr int kMinSpin = 250, kMaxSpin = 20000;  // pause instructions: about 5 us to 0.4 ms

  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  void futex(int op, int value) {
    syscall(SYS_futex, reinterpret_cast<unsigned*>(&generation_), op, value, nullptr, nullptr, 0);
  }

  int threads_ = 1;
  std::atomic<int> count_{0};
  std::atomic<unsigned> generation_{0};
  std::atomic<int> sleepers_{0};
  std::atomic<int> spin_{kMaxSpin};
  static_assert(sizeof(std::atomic<unsigned>) == sizeof(unsigned), "the futex word is the counter itself");
};

}  // namespace poresph::detail
