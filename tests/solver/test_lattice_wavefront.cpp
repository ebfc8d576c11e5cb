// The 3-D lattice stepper's fused wavefront (one sweep per Heun step, per-thread plane rings, halo
// planes recomputed at the thread blocks' ends) against the general sparse stepper, and its
// invariances: any thread count and any batching of steps give the same bits, mass is conserved.
// Driven through the internal Stepper interface, so held particles can carry non-zero values and
// the initial state can be arbitrary.
#include <gtest/gtest.h>
#include <gsl/gsl_rng.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "poresph/discretisation.hpp"
#include "time/stepper.hpp"
#include "lattice_column.hpp"

namespace {

using poresph::detail::Stepper;

// A porous column of nx x ny x nz sites (x widths deliberately not multiples of the vector length),
// random solid sites, random initial C in [0, 1] on the fluid and held values 0.25 (inlet) and
// 0.75 (outlet) on the boundary layers.
struct Case {
  poresph::ParticleSet set;
  std::vector<double> c;
};

/// The cases' discretisation settings: every fluid particle dynamic, closed pores included.
poresph::DiscretisationSettings settings(int threads, bool general) {
  poresph::DiscretisationSettings s;
  s.threads = threads;
  s.general_path = general;
  s.exclude_closed = false;
  return s;
}

Case porousCase(int nx, int ny, int nz, unsigned long seed, bool all_dynamic = false) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  Case k;
  k.set = poresph::test::latticeColumn(3, {nx, ny, nz}, 2e-4, 2,
                                       [rng](int, int, int) { return gsl_rng_uniform(rng) < 0.35; });
  k.c.resize(k.set.size());
  for (std::size_t i = 0; i < k.set.size(); ++i) {
    const auto kind = k.set.kind[i];
    k.c[i] = kind == poresph::Kind::Fluid ? gsl_rng_uniform(rng) : kind == poresph::Kind::Inlet ? 0.25 : 0.75;
    if (all_dynamic) k.set.kind[i] = poresph::Kind::Fluid;
  }
  gsl_rng_free(rng);
  return k;
}

/// A stepper and the discretisation it runs on (which must outlive it).
struct Run {
  std::unique_ptr<poresph::Discretisation> disc;
  std::unique_ptr<Stepper> stepper;
  Stepper& operator*() const { return *stepper; }
  Stepper* operator->() const { return stepper.get(); }
};

Run lattice(const Case& k, int threads, bool single = false) {
  Run r{std::make_unique<poresph::Discretisation>(k.set, settings(threads, false)), nullptr};
  EXPECT_TRUE(r.disc->onLattice());
  r.stepper = poresph::detail::makeLatticeStepper(*r.disc, k.c, single);
  return r;
}

Run sparse(const Case& k, int threads) {
  Run r{std::make_unique<poresph::Discretisation>(k.set, settings(threads, true)), nullptr};
  r.stepper = poresph::detail::makeSparseStepper(*r.disc, k.c);
  return r;
}

std::vector<double> run(Stepper& s, const Case& k, long steps, double dt, double dt_last) {
  s.advance(steps, dt, dt_last);
  std::vector<double> out = k.c;
  s.gather(out);
  return out;
}

const double kDt = 0.125 * 2e-4 * 2e-4 / 1e-9;  // beta = 0.125 at h = dx
// The library runs one thread per 20,000 particles at most, so the cases below are sized for the
// thread counts they ask for.

}  // namespace

TEST(LatticeWavefront, EqualsSparseStepperWithHeldValues) {
  // Row strides of 32, 48 and 72 doubles: the plane sums walk groups of four vectors and single
  // vectors for the rest of a row (none, two, one), and take the x neighbours across the joins.
  for (int nx : {30, 45, 70}) {
    const Case k = porousCase(nx, 27, 40, 3);  // 26,000 to 76,000 particles: two threads
    auto general = sparse(k, 1);
    auto fast = lattice(k, 2);
    ASSERT_EQ(fast->interactions(), general->interactions());
    const auto a = run(*fast, k, 40, kDt, 0.3 * kDt), b = run(*general, k, 40, kDt, 0.3 * kDt);
    double moved = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_NEAR(a[i], b[i], 1e-12) << "nx " << nx << ", particle " << i;
      moved = std::max(moved, std::abs(a[i] - k.c[i]));
    }
    EXPECT_GT(moved, 0.05);  // the comparison is not trivial
  }
}

TEST(LatticeWavefront, FloatStateStaysCloseToDouble) {
  const Case k = porousCase(30, 27, 40, 4);
  auto d = lattice(k, 2), f = lattice(k, 2, true);
  const auto a = run(*d, k, 40, kDt, kDt), b = run(*f, k, 40, kDt, kDt);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-5) << "particle " << i;
}

TEST(LatticeWavefront, AnyThreadCountGivesTheSameBits) {
  // 3 and 4 threads put block ends on other planes (56 x 57 x 24: 68,000 particles, 30 planes);
  // the single fluid plane (130 x 131 x 1 plus 6 boundary planes, 112,000 particles) leaves room
  // for three blocks of at least two planes only.
  for (std::array<int, 3> n : {std::array<int, 3>{56, 57, 24}, std::array<int, 3>{130, 131, 1}}) {
    const int nz = n[2];
    const Case k = porousCase(n[0], n[1], nz, 5);
    const auto ref = run(*lattice(k, 1), k, 25, kDt, 0.5 * kDt);
    for (int threads : {2, 3, 4}) {
      const auto other = run(*lattice(k, threads), k, 25, kDt, 0.5 * kDt);
      for (std::size_t i = 0; i < ref.size(); ++i)
        ASSERT_EQ(ref[i], other[i]) << "nz " << nz << ", " << threads << " threads, particle " << i;
    }
  }
}

TEST(LatticeWavefront, BatchingDoesNotChangeTheResult) {
  const Case k = porousCase(30, 27, 30, 6);
  auto one = lattice(k, 2), split = lattice(k, 2);
  const auto a = run(*one, k, 9, kDt, kDt);
  run(*split, k, 4, kDt, kDt);
  split->step(kDt);
  const auto b = run(*split, k, 4, kDt, kDt);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "particle " << i;
}

TEST(LatticeWavefront, ConservesMassWithoutHeldParticles) {
  // Every particle dynamic (boundary layers included): the walls are no-flux and the operator is
  // symmetric with equal volumes, so sum C is conserved to round-off.
  const Case k = porousCase(30, 27, 30, 7, true);
  double before = 0.0, after = 0.0;
  for (double v : k.c) before += v;
  for (double v : run(*lattice(k, 2), k, 200, kDt, kDt)) after += v;
  EXPECT_NEAR(after, before, 1e-11 * before);
}
