// solveSteady: free column (tau = 1), layers in series (harmonic mean), parallel stripes
// (arithmetic mean), a blocked column (no path: tau = +inf), and its settings checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "lattice_column.hpp"
#include "poresph/steady.hpp"
#include "poresph/transient.hpp"

using poresph::test::latticeColumn;

TEST(Steady, FreeColumnHasUnitTortuosityAndTheLinearProfileFlux) {
  const auto p = latticeColumn(3, {8, 8, 30}, 2e-4, 2);
  const auto r = poresph::solveSteady(p, {});
  EXPECT_TRUE(r.connected);
  EXPECT_NEAR(r.tau, 1.0, 1e-8);
  EXPECT_NEAR(r.porosity_open, 1.0, 1e-12);
  // At h = dx the steady profile is linear between the held layers at -dx/2 and L + dx/2, so the
  // flux is D_e * (wall-reduced second moment) / ((N + 1) dx): between 0.9 and M = 1.02 times
  // D_e / ((N + 1) dx).
  const double ref = 1e-9 / (31 * 2e-4);
  EXPECT_GT(r.flux / ref, 0.9);
  EXPECT_LT(r.flux / ref, 1.0201);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.residual, 1e-10);
}

TEST(Steady, LayersInSeriesGiveTheHarmonicMean) {
  // Lower half D = 1, upper half D = 1/4 (each reservoir takes its neighbouring layer's D), so the
  // effective diffusivity is the harmonic mean 2 / (1 + 4) = 0.4 and tau = n / 0.4 = 2.5. At
  // h = dx the planes couple only to their neighbours and the harmonic-mean pair diffusivity makes
  // the interface exact: the discrete answer is 2.5 to solver tolerance.
  for (int dim : {2, 3}) {
    const int N = 40, axis = dim - 1;
    const auto p = latticeColumn(dim, {6, dim == 3 ? 6 : N, N}, 1e-4, axis, {}, [&](int i, int j, int k) {
      const int along = dim == 3 ? k : j;
      (void)i;
      return along < N / 2 ? 1.0 : 0.25;
    });
    const auto r = poresph::solveSteady(p, {});
    EXPECT_NEAR(r.tau, 2.5, 1e-6) << "dim " << dim;
    EXPECT_NEAR(r.flux_open / r.flux, 2.5, 1e-6);
  }
}

TEST(Steady, LayersInSeriesAtWiderKernelStayNearTheHarmonicMean) {
  // At h = 1.5 dx pairs reach two planes across the interface; the result is no longer exact.
  // Measured: tau = 2.49637 (2-D); the tolerance is 1 %.
  const int N = 40;
  const auto p = latticeColumn(2, {8, N, 1}, 1e-4, 1, {}, [&](int, int j, int) { return j < N / 2 ? 1.0 : 0.25; });
  poresph::SteadySettings s;
  s.h_factor = 1.5;
  const auto r = poresph::solveSteady(p, s);
  std::printf("layers in series, h = 1.5 dx: tau = %.5f (harmonic mean 2.5)\n", r.tau);
  EXPECT_NEAR(r.tau, 2.5, 0.025);
}

TEST(Steady, ParallelStripesGiveTheArithmeticMean) {
  // Stripes along the gradient with D = 1 and 0.5: a linear profile in each carries no lateral flux,
  // so in the continuum D_eff = mean D = 0.75 and tau = 1 / 0.75. On the lattice the diagonal pairs
  // that straddle the stripe interface carry axial flux at the harmonic-mean D, which moves tau by
  // +0.44 % here (measured 1.33927); the tolerance is 1 %.
  const auto p = latticeColumn(3, {8, 8, 30}, 1e-4, 2, {}, [](int i, int, int) { return i < 4 ? 1.0 : 0.5; });
  const auto r = poresph::solveSteady(p, {});
  EXPECT_NEAR(r.tau, 1.0 / 0.75, 0.01 / 0.75);
  EXPECT_GT(r.tau, 1.0 / 0.75);
}

TEST(Steady, NoPathGivesInfiniteTauAndNoNaN) {
  const auto p = latticeColumn(3, {6, 6, 20}, 2e-4, 2, [](int, int, int k) { return k == 10; });
  const auto r = poresph::solveSteady(p, {});
  EXPECT_FALSE(r.connected);
  EXPECT_TRUE(std::isinf(r.tau));
  EXPECT_GT(r.tau, 0.0);
  EXPECT_EQ(r.flux, 0.0);
  EXPECT_GT(r.flux_open, 0.0);
  EXPECT_FALSE(std::isnan(r.porosity_open));
}

TEST(Steady, ClosedPoresDoNotBreakTheSolve) {
  // A sealed cavity (singular on its own) is excluded: the solve converges and the cavity's volume
  // is not counted in the open porosity.
  auto shell = [](int i, int j, int k) {
    const bool box = i >= 2 && i <= 5 && j >= 2 && j <= 5 && k >= 8 && k <= 11;
    const bool cavity = i >= 3 && i <= 4 && j >= 3 && j <= 4 && k >= 9 && k <= 10;
    return box && !cavity;
  };
  const auto p = latticeColumn(3, {8, 8, 20}, 2e-4, 2, shell);
  const auto r = poresph::solveSteady(p, {});
  EXPECT_TRUE(r.connected);
  EXPECT_NEAR(r.porosity_open, (8.0 * 8 * 20 - 64) / (8.0 * 8 * 20), 1e-12);
  EXPECT_GT(r.tau, 1.0);
  EXPECT_TRUE(std::isfinite(r.tau));
}

TEST(Steady, TransientApproachesSteadyOnAPorousColumn) {
  // METHOD.md section 7: the late-time transient decay rate and the steady flux measure the same
  // D_eff. Compared through the fundamental mode's decay: ln(C(T2)/C(T1)) / (T2 - T1) = -pi^2 / tau
  // for the column mean, with tau the transient estimate; within 3 % of tau_ss.
  const auto p = latticeColumn(2, {40, 40, 1}, 1e-4, 1, [](int i, int j, int) {
    return std::pow(i % 10 - 4.5, 2) + std::pow(j % 10 - 4.5, 2) < 7.0;
  });
  const auto ss = poresph::solveSteady(p, {});
  poresph::TransientSettings s;
  s.output_tv = {0.2, 0.4};
  const auto tr = poresph::runTransient(p, s);
  auto mean = [](const poresph::Profile& pr) {
    double m = 0.0, n = 0.0;
    for (std::size_t k = 0; k < pr.C.size(); ++k) m += pr.C[k] * pr.count[k], n += pr.count[k];
    return m / n;
  };
  const double tau_tr = -3.14159265358979 * 3.14159265358979 * 0.2 /
                        std::log(mean(tr.profiles[1]) / mean(tr.profiles[0]));
  // The same decay on the free column removes the lattice's own factor (second moment, boundary offset).
  const auto free = latticeColumn(2, {40, 40, 1}, 1e-4, 1);
  const auto tf = poresph::runTransient(free, s);
  const double tau_free = -3.14159265358979 * 3.14159265358979 * 0.2 /
                          std::log(mean(tf.profiles[1]) / mean(tf.profiles[0]));
  std::printf("tau_ss = %.4f  transient decay tau = %.4f (free column %.4f)\n", ss.tau, tau_tr / tau_free, tau_free);
  EXPECT_NEAR(tau_tr / tau_free, ss.tau, 0.03 * ss.tau);
}

TEST(Steady, BadSettingsAreRefused) {
  const auto p = latticeColumn(2, {4, 6, 1}, 1e-4, 1);
  poresph::SteadySettings s;
  s.tolerance = 0.0;
  EXPECT_THROW(poresph::solveSteady(p, s), std::invalid_argument);
  s = {};
  s.h_factor = -1.0;
  EXPECT_THROW(poresph::solveSteady(p, s), std::invalid_argument);
  s = {};
  s.D_e = std::numeric_limits<double>::infinity();
  EXPECT_THROW(poresph::solveSteady(p, s), std::invalid_argument);
  auto bad = p;
  bad.diffusivity[0] = -1.0;
  EXPECT_THROW(poresph::solveSteady(bad, {}), std::invalid_argument);
}
