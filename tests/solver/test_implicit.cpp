// Implicit integrators (BDF2, Crank-Nicolson with Rannacher start-up) against Heun and eq. 11:
// tau within 0.5 % at 20 x fewer steps, monotone mass decay, second-order convergence to the
// explicit result, thread independence, bad settings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "golden_fit.hpp"
#include "lattice_column.hpp"
#include "poresph/slab_solution.hpp"
#include "poresph/transient.hpp"

namespace {

using poresph::Integrator;
using poresph::test::latticeColumn;

const char* name(Integrator i) { return i == Integrator::BDF2 ? "BDF2" : i == Integrator::Heun ? "Heun" : "CN"; }

/// The paper's 2-D in-line array (test_inline_2d.cpp) at half its resolution to keep the test fast:
/// a 12 mm square at dx = 0.2 mm, 4 x 4 circles of radius 1 mm on a 3 mm pitch, gradient along y.
poresph::ParticleSet inlineCircles() {
  // In half-dx units: site centre 2i + 1, circle centre 15 + 30 a, radius 10.
  return latticeColumn(2, {60, 60, 1}, 2e-4, 1, [](int i, int j, int) {
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const int u = 2 * i + 1 - (15 + 30 * a), v = 2 * j + 1 - (15 + 30 * b);
        if (u * u + v * v <= 100) return true;
      }
    return false;
  });
}

/// A small 3-D porous column: a few solid blocks (deterministic) in 10 x 10 x 16 sites.
poresph::ParticleSet porous3d(int n = 10, int length = 16) {
  return latticeColumn(3, {n, n, length}, 2e-4, 2, [](int i, int j, int k) {
    return ((i / 3 + j / 3 + k / 4) % 3 == 0) && (i % 3 != 1);
  });
}

poresph::TransientResult run(const poresph::ParticleSet& p, Integrator integ, double factor,
                             std::vector<double> tv, double tol = 1e-6) {
  poresph::TransientSettings s;
  s.output_tv = std::move(tv);
  s.integrator = integ;
  if (integ != Integrator::Heun) {
    s.dt_factor = factor;
    s.cg_tolerance = tol;
  }
  return poresph::runTransient(p, s);
}

double maxDiff(const poresph::Profile& a, const poresph::Profile& b) {
  double e = 0.0;
  for (std::size_t k = 0; k < a.C.size(); ++k) e = std::max(e, std::abs(a.C[k] - b.C[k]));
  return e;
}

}  // namespace

// 10 to 100 x fewer steps than Heun (dt = factor x beta h^2 / D_e): tau at T_v = 0.2 within 0.5 %.
TEST(Implicit, InlineCirclesTauWithinHalfPercentOfHeunAtTenToHundredTimesFewerSteps) {
  const auto p = inlineCircles();
  const auto heun = run(p, Integrator::Heun, 0, {0.2});
  const double tau_h = poresph::test::goldenTau(heun.profiles[0]);
  for (Integrator integ : {Integrator::BDF2, Integrator::CrankNicolson})
    for (double factor : {10.0, 100.0}) {
    const auto r = run(p, integ, factor, {0.2});
    const double tau = poresph::test::goldenTau(r.profiles[0]);
    std::printf("%s: %ld steps (Heun %ld), %ld CG iterations, tau %.6f (Heun %.6f), rel. diff %.2e\n", name(integ),
                r.steps, heun.steps, r.cg_iterations, tau, tau_h, (tau - tau_h) / tau_h);
    EXPECT_LE(double(r.steps) * factor, double(heun.steps) + factor);
    EXPECT_TRUE(r.lattice_path);  // the in-line array is a uniform lattice set: matrix-free multigrid CG
    EXPECT_EQ(r.integrator, integ);
    EXPECT_LT(std::abs(tau - tau_h) / tau_h, 0.005) << name(integ);
    EXPECT_NEAR(r.profiles[0].tv, 0.2, 0.0);
    }
}

// lattice_path names the operator that ran: the lattice one for a lattice set unless general_path
// forces the sparse one, for either implicit scheme; both give the same profile to CG's tolerance.
TEST(Implicit, LatticePathReportsTheOperatorThatRan) {
  const auto p = inlineCircles();
  for (Integrator integ : {Integrator::BDF2, Integrator::CrankNicolson}) {
    poresph::TransientSettings s;
    s.output_tv = {0.05};
    s.integrator = integ;
    s.dt_factor = 100.0;
    s.cg_tolerance = 1e-9;
    const auto lattice = poresph::runTransient(p, s);
    s.general_path = true;
    const auto general = poresph::runTransient(p, s);
    EXPECT_TRUE(lattice.lattice_path) << name(integ);
    EXPECT_FALSE(general.lattice_path) << name(integ);
    EXPECT_EQ(lattice.steps, general.steps);
    EXPECT_LT(maxDiff(lattice.profiles[0], general.profiles[0]), 1e-6) << name(integ);
  }
}

// Mass (sum of C over the open particles) falls at every output time, even at 100 x Heun's step,
// and no value leaves [0, 1] (an L-stable start does not ring).
TEST(Implicit, MassDecaysMonotonicallyWithoutRinging) {
  const auto p = porous3d();
  std::vector<double> tv;
  for (int k = 1; k <= 20; ++k) tv.push_back(0.01 * k);
  for (Integrator integ : {Integrator::BDF2, Integrator::CrankNicolson}) {
    const auto r = run(p, integ, 100.0, tv);
    double previous = double(r.n_fluid_open);
    for (const auto& pr : r.profiles) {
      double mass = 0.0;
      for (std::size_t k = 0; k < pr.C.size(); ++k) {
        mass += pr.C[k] * pr.count[k];
        EXPECT_GE(pr.C[k], -1e-9) << name(integ) << " T_v " << pr.tv;
        EXPECT_LE(pr.C[k], 1.0 + 1e-9) << name(integ) << " T_v " << pr.tv;
      }
      EXPECT_LT(mass, previous) << name(integ) << " T_v " << pr.tv;
      previous = mass;
    }
  }
}

// n = 1 (no solid): the profiles match eq. 11 as closely as Heun's do (free 2-D square, 60 x 60).
TEST(Implicit, FreeSquareMatchesEq11LikeHeun) {
  const auto p = latticeColumn(2, {60, 60, 1}, 2e-4, 1);
  const std::vector<double> tv{0.005, 0.05, 0.1};
  const auto heun = run(p, Integrator::Heun, 0, tv);
  for (Integrator integ : {Integrator::BDF2, Integrator::CrankNicolson}) {
    const auto r = run(p, integ, 20.0, tv);
    for (std::size_t k = 0; k < tv.size(); ++k) {
      double eh = 0.0, ei = 0.0;
      for (std::size_t m = 0; m < r.profiles[k].X.size(); ++m) {
        const double exact = poresph::slabConcentration(r.profiles[k].X[m], tv[k]);
        eh = std::max(eh, std::abs(heun.profiles[k].C[m] - exact));
        ei = std::max(ei, std::abs(r.profiles[k].C[m] - exact));
      }
      std::printf("%s T_v %.3f: max |C - eq.11| %.5f (Heun %.5f)\n", name(integ), tv[k], ei, eh);
      EXPECT_LT(ei, 1.1 * eh + 1e-3) << name(integ) << " T_v " << tv[k];
    }
    EXPECT_NEAR(poresph::test::goldenTau(r.profiles[2]), poresph::test::goldenTau(heun.profiles[2]), 2e-3);
  }
}

// Halving dt cuts the difference from Heun (whose own error at 1/10 the step is 100 x smaller) by
// about 4: both implicit schemes are second order, start-up included.
TEST(Implicit, ConvergesToHeunAtSecondOrder) {
  const auto p = porous3d(6, 24);
  const std::vector<double> tv{0.1, 0.2};
  const auto heun = run(p, Integrator::Heun, 0, tv);
  for (Integrator integ : {Integrator::BDF2, Integrator::CrankNicolson}) {
    double previous = 0.0;
    for (double factor : {20.0, 10.0, 5.0}) {
      const auto r = run(p, integ, factor, tv, 1e-12);
      const double e = std::max(maxDiff(r.profiles[0], heun.profiles[0]), maxDiff(r.profiles[1], heun.profiles[1]));
      std::printf("%s dt = %g x Heun's: max |C - C_Heun| %.3e", name(integ), factor, e);
      if (previous > 0.0) {
        std::printf("  order %.2f", std::log2(previous / e));
        EXPECT_GT(std::log2(previous / e), 1.7) << name(integ) << " at " << factor;
      }
      std::printf("\n");
      previous = e;
    }
  }
}

TEST(Implicit, OneThreadEqualsTwoThreads) {
  const auto p = porous3d(32, 32);  // > 20,000 rows, so two threads really share the products
  for (Integrator integ : {Integrator::BDF2, Integrator::CrankNicolson}) {
    poresph::TransientSettings s;
    s.output_tv = {0.004, 0.01};
    s.integrator = integ;
    s.threads = 1;
    const auto a = poresph::runTransient(p, s);
    s.threads = 2;
    const auto b = poresph::runTransient(p, s);
    ASSERT_GT(a.n_fluid_open, 20000u);
    EXPECT_EQ(a.cg_iterations, b.cg_iterations);
    for (std::size_t k = 0; k < a.profiles.size(); ++k)
      for (std::size_t m = 0; m < a.profiles[k].C.size(); ++m)
        EXPECT_EQ(a.profiles[k].C[m], b.profiles[k].C[m]) << name(integ);
  }
}

TEST(Implicit, RefusesBadSteps) {
  const auto p = latticeColumn(3, {3, 3, 8}, 2e-4, 2);
  poresph::TransientSettings s;
  s.output_tv = {0.01};
  s.dt = 10.0;
  EXPECT_THROW(poresph::runTransient(p, s), std::invalid_argument);  // Heun: dt comes from beta
  s.dt = 0.0;
  s.dt_factor = 10.0;
  EXPECT_THROW(poresph::runTransient(p, s), std::invalid_argument);
  s.integrator = Integrator::BDF2;
  s.dt = -1.0;
  EXPECT_THROW(poresph::runTransient(p, s), std::invalid_argument);
  s.dt = 0.0;
  s.dt_factor = -1.0;
  EXPECT_THROW(poresph::runTransient(p, s), std::invalid_argument);
  s.dt_factor = 0.0;
  s.steps_per_tv = 0.0;
  EXPECT_THROW(poresph::runTransient(p, s), std::invalid_argument);
  // steps_per_tv sets dt = L^2 / (D_e steps_per_tv): 0.01 at 300 per unit T_v is 3 steps.
  s.steps_per_tv = 300.0;
  const auto q = poresph::runTransient(p, s);
  EXPECT_DOUBLE_EQ(q.dt, std::pow(8 * 2e-4, 2) / (1e-9 * 300.0));
  EXPECT_EQ(q.steps, 3);
  s.dt_factor = 20.0;
  s.cg_tolerance = 0.0;
  EXPECT_THROW(poresph::runTransient(p, s), std::invalid_argument);
  // An explicit dt in seconds is used as given, and the output time is still hit exactly.
  s.cg_tolerance = 1e-8;
  s.dt = 30.0;
  const auto r = poresph::runTransient(p, s);
  EXPECT_EQ(r.dt, 30.0);
  const double t = 0.01 * std::pow(8 * 2e-4, 2) / 1e-9;
  EXPECT_EQ(r.steps, long(std::ceil(t / 30.0)));
  EXPECT_EQ(r.linear_solves, r.steps);
  EXPECT_EQ(r.profiles[0].tv, 0.01);
}
