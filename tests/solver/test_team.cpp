// The one-region team (solver/src/common/team.hpp): its pieces partition a range, its dot products
// and sums equal the fixed-chunk reductions for any team size, its barrier holds across many
// phases, and the general path's CG (run in a team) gives the same bits on one and two threads.
#include <gtest/gtest.h>
#include <gsl/gsl_rng.h>

#include <atomic>
#include <vector>

#include "common/parallel.hpp"
#include "common/team.hpp"
#include "lattice_column.hpp"
#include "poresph/steady.hpp"

namespace {

using poresph::detail::Member;
using poresph::detail::Team;

std::vector<double> randomVector(std::size_t n, unsigned long seed) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  std::vector<double> v(n);
  for (double& x : v) x = gsl_rng_uniform(rng) - 0.5;
  gsl_rng_free(rng);
  return v;
}

}  // namespace

TEST(Team, PiecesPartitionTheRange) {
  for (int threads : {1, 2, 3, 4})
    for (std::size_t n : {std::size_t(0), std::size_t(7), std::size_t(50000), std::size_t(123457)}) {
      std::vector<std::atomic<int>> hits(n);
      Team(threads).run([&](const Member& m) {
        const auto [i0, i1] = m.range(10, 10 + n);
        for (std::size_t i = i0; i < i1; ++i) ++hits[i - 10];
      });
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << threads << " threads, n " << n << ", i " << i;
    }
}

TEST(Team, DotAndSumEqualTheChunkedReductionsOnAnyTeam) {
  const std::size_t n = 100003;
  const std::vector<double> a = randomVector(n, 1), b = randomVector(n, 2);
  const double ref = poresph::detail::chunkedDot(a.data(), b.data(), 3, n, 1);
  for (int threads : {1, 2, 3, 4}) {
    std::vector<double> dots(std::size_t(threads), 0.0), sums(std::size_t(threads), 0.0);
    Team(threads).run([&](const Member& m) {
      for (int k = 0; k < 5; ++k) dots[std::size_t(m.id())] = m.dot(a.data(), b.data(), 3, n);  // reuses both buffers
      sums[std::size_t(m.id())] = m.sum(3, n, [&](std::size_t i) { return a[i] * b[i]; });
    });
    for (int t = 0; t < threads; ++t) {
      EXPECT_EQ(dots[std::size_t(t)], ref) << threads << " threads, member " << t;
      EXPECT_NEAR(sums[std::size_t(t)], ref, 1e-12);
      EXPECT_EQ(sums[std::size_t(t)], sums[0]);
    }
  }
}

TEST(Team, BarrierOrdersManyPhases) {
  // Each phase reads what the other members wrote in the phase before: any missed or early
  // release of the barrier shows as a wrong sum.
  const int threads = 3, phases = 2000;
  std::vector<long> slot(threads, 0);
  std::atomic<int> errors{0};
  Team(threads).run([&](const Member& m) {
    for (int p = 1; p <= phases; ++p) {
      slot[std::size_t(m.id())] = p;
      m.sync();
      long total = 0;
      for (long v : slot) total += v;
      if (total != long(m.size()) * p) ++errors;
      m.sync();
    }
  });
  EXPECT_EQ(errors.load(), 0);
}

TEST(Team, GeneralPathSteadyIsTheSameOnOneAndTwoThreads) {
  const auto p = poresph::test::latticeColumn(3, {40, 40, 30}, 2e-4, 2,
                                              [](int i, int j, int k) { return (i * 7 + j * 3 + k * 5) % 9 < 4; });
  poresph::SteadySettings s;
  s.general_path = true;
  s.threads = 1;
  const auto one = poresph::solveSteady(p, s);
  s.threads = 2;
  const auto two = poresph::solveSteady(p, s);
  ASSERT_TRUE(one.connected);
  EXPECT_FALSE(one.lattice_path);
  EXPECT_EQ(one.tau, two.tau);
  EXPECT_EQ(one.iterations, two.iterations);
}
