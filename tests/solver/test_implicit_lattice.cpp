// The implicit integrators' lattice path (matrix-free operator) against the general path
// (assembled operator), both with multigrid CG: the same profiles to the CG tolerance, for BDF2 and
// Crank-Nicolson, in 3-D and 2-D; the same bits on 1 and 2 threads; few CG iterations per step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "golden_fit.hpp"
#include "lattice_column.hpp"
#include "poresph/transient.hpp"

namespace {

using poresph::Integrator;
using poresph::test::latticeColumn;

/// Solid blocks, one-site baffles with holes (thin walls, dead ends) and a sealed cavity.
poresph::ParticleSet porous3d(int n = 16, int nz = 32) {
  return latticeColumn(3, {n, n, nz}, 2e-4, 2, [n](int i, int j, int k) {
    const bool block = (i % 6 < 3) && (j % 6 < 3) && (k % 8 < 4);
    const bool baffle = k % 8 == 6 && !(i < 2 || j >= n - 2);
    const bool shell = i >= 10 && i <= 13 && j >= 10 && j <= 13 && k >= 17 && k <= 20;
    const bool cavity = i >= 11 && i <= 12 && j >= 11 && j <= 12 && k >= 18 && k <= 19;
    return block || baffle || (shell && !cavity);
  });
}

poresph::TransientResult run(const poresph::ParticleSet& p, Integrator integ, bool general, double tol,
                             double factor = 100.0, int threads = 0) {
  poresph::TransientSettings s;
  s.output_tv = {0.02, 0.1, 0.2};
  s.integrator = integ;
  s.dt_factor = factor;
  s.cg_tolerance = tol;
  s.general_path = general;
  s.threads = threads;
  return poresph::runTransient(p, s);
}

double maxDiff(const poresph::TransientResult& a, const poresph::TransientResult& b) {
  double e = 0.0;
  for (std::size_t k = 0; k < a.profiles.size(); ++k)
    for (std::size_t s = 0; s < a.profiles[k].C.size(); ++s)
      e = std::max(e, std::abs(a.profiles[k].C[s] - b.profiles[k].C[s]));
  return e;
}

}  // namespace

TEST(ImplicitLattice, EqualsTheGeneralPathForBothSchemes) {
  const auto p = porous3d();
  for (Integrator integ : {Integrator::BDF2, Integrator::CrankNicolson}) {
    const auto lat = run(p, integ, false, 1e-11);
    const auto gen = run(p, integ, true, 1e-11);
    const double d = maxDiff(lat, gen);
    const double tl = poresph::test::goldenTau(lat.profiles[2]), tg = poresph::test::goldenTau(gen.profiles[2]);
    std::printf("%s: %ld steps, CG iterations lattice %ld / general %ld, max profile difference %.2e, tau %.10f / %.10f\n",
                integ == Integrator::BDF2 ? "BDF2" : "CN", lat.steps, lat.cg_iterations, gen.cg_iterations, d, tl, tg);
    ASSERT_EQ(lat.steps, gen.steps);
    EXPECT_EQ(lat.n_fluid_closed, gen.n_fluid_closed);
    EXPECT_GT(lat.n_fluid_closed, 0u);
    EXPECT_EQ(lat.n_interactions, gen.n_interactions);
    EXPECT_LT(d, 1e-9);
    EXPECT_NEAR(tl, tg, 1e-8 * tg);
    EXPECT_TRUE(lat.lattice_path);  // the two paths really ran
    EXPECT_FALSE(gen.lattice_path);
    // Both multigrid: a handful of iterations per step (Jacobi CG needed about 3 x the lattice's).
    EXPECT_LT(gen.cg_iterations, 2 * lat.cg_iterations);
    EXPECT_LT(double(lat.cg_iterations), 12.0 * double(lat.linear_solves));
    EXPECT_LT(lat.profiles[1].C[5], 0.9);                  // and the profiles are not trivial
  }
}

TEST(ImplicitLattice, DefaultToleranceKeepsTauOfTheGeneralPath) {
  // At the default CG tolerance (1e-6 per step) both paths stop early in different places; tau
  // must still agree far inside the time-discretisation error (~1e-4 here).
  const auto p = porous3d();
  const auto lat = run(p, Integrator::BDF2, false, 1e-6, 200.0);
  const auto gen = run(p, Integrator::BDF2, true, 1e-6, 200.0);
  const double tl = poresph::test::goldenTau(lat.profiles[2]), tg = poresph::test::goldenTau(gen.profiles[2]);
  std::printf("default tolerance: tau lattice %.8f, general %.8f, rel. diff %.2e; CG iterations per solve %.1f / %.1f\n",
              tl, tg, (tl - tg) / tg, double(lat.cg_iterations) / double(lat.linear_solves),
              double(gen.cg_iterations) / double(gen.linear_solves));
  EXPECT_NEAR(tl, tg, 1e-6 * tg);
  // A broken preconditioner shows as many iterations: the V/W-cycle keeps them near 10 at 200 x Heun's step.
  EXPECT_LT(double(lat.cg_iterations) / double(lat.linear_solves), 20.0);
}

TEST(ImplicitLattice, TwoDimensionsEqualTheGeneralPath) {
  const auto p = latticeColumn(2, {40, 60, 1}, 1e-4, 1, [](int i, int j, int) {
    return std::pow(i % 10 - 4.5, 2) + std::pow(j % 10 - 4.5, 2) < 9.0;
  });
  const auto lat = run(p, Integrator::BDF2, false, 1e-11);
  const auto gen = run(p, Integrator::BDF2, true, 1e-11);
  EXPECT_LT(maxDiff(lat, gen), 1e-9);
}

TEST(ImplicitLattice, OneThreadEqualsTwoThreads) {
  const auto p = porous3d(40, 48);  // large enough that both threads work
  const auto one = run(p, Integrator::BDF2, false, 1e-6, 400.0, 1);
  const auto two = run(p, Integrator::BDF2, false, 1e-6, 400.0, 2);
  ASSERT_EQ(one.profiles.size(), two.profiles.size());
  for (std::size_t k = 0; k < one.profiles.size(); ++k) EXPECT_EQ(one.profiles[k].C, two.profiles[k].C);
  EXPECT_EQ(one.cg_iterations, two.cg_iterations);
}
