// runTransient against the analytic slab (paper Fig. 3), output timing, closed pores, bad input.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "golden_fit.hpp"
#include "lattice_column.hpp"
#include "poresph/fit.hpp"
#include "poresph/slab_solution.hpp"
#include "poresph/steady.hpp"
#include "poresph/transient.hpp"

namespace {

using poresph::test::latticeColumn;

double maxError(const poresph::Profile& p, double tau) {
  double e = 0.0;
  for (std::size_t k = 0; k < p.X.size(); ++k)
    e = std::max(e, std::abs(p.C[k] - poresph::slabConcentration(p.X[k], p.tv, tau)));
  return e;
}

/// tol[k]: max |C - eq. 11| allowed at T_v = 0.005, 0.05, 0.1; tau_tol: |tau - 1| allowed at T_v = 0.1.
void checkSlab(const poresph::ParticleSet& set, std::array<double, 3> tol, double tau_tol, bool general) {
  poresph::TransientSettings s;
  s.output_tv = {0.005, 0.05, 0.1};
  s.general_path = general;
  const auto r = poresph::runTransient(set, s);
  ASSERT_EQ(r.profiles.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& p = r.profiles[k];
    const double e = maxError(p, 1.0), tau = poresph::test::goldenTau(p);
    std::printf("dim %d %s path: T_v = %.3f  max |C - eq.11| = %.5f  fitted tau = %.5f\n", set.dim,
                r.lattice_path ? "lattice" : "general", p.tv, e, tau);
    EXPECT_LT(e, tol[k]) << "T_v = " << p.tv;
    if (k == 2) EXPECT_NEAR(tau, 1.0, tau_tol) << "T_v = " << p.tv;
  }
}

}  // namespace

// The discrete solution departs from eq. 11 for three reasons the tolerances absorb: the held
// boundary layer sits dx/2 beyond each face (effective length (N + 1) dx), the lattice second moment
// at h = dx is M = 1.013 (2-D) / 1.020 (3-D) instead of 1, and particles on the lateral walls miss
// part of their neighbourhood and diffuse more slowly. The first two nearly cancel at the paper's N.
// The paper's 2-D control case: 12 mm x 12 mm at dx = 0.1 mm (14,400 particles), gradient along y.
// Measured: max error 0.0329 / 0.0103 / 0.0062 at T_v = 0.005 / 0.05 / 0.1; tau(0.1) = 1.0106.
TEST(Transient, FreeSquare2DMatchesEq11) {
  checkSlab(latticeColumn(2, {120, 120, 1}, 1e-4, 1), {0.035, 0.012, 0.007}, 0.015, false);
}

TEST(Transient, HitsOutputTimesExactlyAndReportsProgress) {
  const auto set = latticeColumn(3, {3, 3, 20}, 2e-4, 2);
  poresph::TransientSettings s;
  s.output_tv = {0.0123, 0.05};
  long calls = 0;
  s.progress = [&](const poresph::TransientProgress& p) {
    ++calls;
    EXPECT_LE(p.step, p.total_steps);
  };
  const auto r = poresph::runTransient(set, s);
  ASSERT_EQ(r.profiles.size(), 2u);
  EXPECT_EQ(r.profiles[0].tv, 0.0123);
  EXPECT_DOUBLE_EQ(r.dt, 0.125 * 4e-8 / 1e-9);
  const double L = 20 * 2e-4;
  const long expected = long(std::ceil(0.0123 * L * L / 1e-9 / r.dt)) +
                        long(std::ceil((0.05 - 0.0123) * L * L / 1e-9 / r.dt - 1e-9));
  EXPECT_EQ(r.steps, expected);
  EXPECT_GE(calls, 2);
  EXPECT_EQ(r.n_fluid_open, 3u * 3u * 20u);
  EXPECT_EQ(r.n_boundary, 2u * 3u * 3u * 3u);
}

TEST(Transient, ClosedCavityIsExcludedFromProfilesAndCounted) {
  // A 2 x 2 x 2 cavity inside a one-site-thick solid shell: at h = dx the nearest pair across the
  // shell is 2 dx = 2h apart, which does not interact, so the cavity is closed.
  auto in_shell = [](int i, int j, int k) {
    const bool box = i >= 3 && i <= 6 && j >= 3 && j <= 6 && k >= 8 && k <= 11;
    const bool cavity = i >= 4 && i <= 5 && j >= 4 && j <= 5 && k >= 9 && k <= 10;
    return box && !cavity;
  };
  const auto set = latticeColumn(3, {10, 10, 20}, 2e-4, 2, in_shell);
  poresph::TransientSettings s;
  s.output_tv = {0.02};
  const auto r = poresph::runTransient(set, s);
  EXPECT_EQ(r.n_fluid_closed, 8u);
  const std::size_t fluid = 10 * 10 * 20 - (4 * 4 * 4 - 8) - 8 + 8;  // all sites minus the shell
  EXPECT_EQ(r.n_fluid_open + r.n_fluid_closed, fluid);
  std::size_t closed_flagged = 0;
  for (std::size_t i = 0; i < set.size(); ++i)
    if (set.kind[i] == poresph::Kind::Fluid && !r.open[i]) ++closed_flagged;
  EXPECT_EQ(closed_flagged, 8u);
  // Slices 9 and 10 hold 100 sites: 12 shell sites, 4 cavity sites, 84 open ones (88 if the cavity
  // were averaged in); slice 8 is the shell's solid face.
  const auto& p = r.profiles[0];
  ASSERT_EQ(p.count.size(), 20u);
  EXPECT_EQ(p.count[9], 84);
  EXPECT_EQ(p.count[10], 84);
  EXPECT_EQ(p.count[8], 84);
  EXPECT_EQ(p.count[0], 100);
  // With the cavity kept in the dynamics it would hold C = 1 and lift these slices' means; here the
  // profile stays below the free-column value everywhere.
  for (double c : p.C) EXPECT_LT(c, 1.0);
}

TEST(Transient, NoOpenParticleGivesEmptyProfiles) {
  auto set = latticeColumn(2, {3, 6, 1}, 1e-4, 1);
  for (auto& k : set.kind) k = poresph::Kind::Fluid;  // no boundary at all: everything is closed
  poresph::TransientSettings s;
  s.output_tv = {0.1};
  const auto r = poresph::runTransient(set, s);
  EXPECT_EQ(r.n_fluid_open, 0u);
  EXPECT_EQ(r.steps, 0);
  ASSERT_EQ(r.profiles.size(), 1u);
  EXPECT_TRUE(r.profiles[0].C.empty());
}

TEST(Transient, BadSettingsAndParticleDataAreRefused) {
  const auto good = latticeColumn(2, {3, 6, 1}, 1e-4, 1);
  poresph::TransientSettings s;
  s.output_tv = {0.01};
  auto expectInvalid = [&](const poresph::ParticleSet& p, const poresph::TransientSettings& st, const char* word) {
    try {
      poresph::runTransient(p, st);
      ADD_FAILURE() << "accepted: " << word;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double beta : {0.15, 0.2, -0.1, nan}) {
    auto st = s;
    st.beta = beta;
    expectInvalid(good, st, "beta");
  }
  {
    auto st = s;
    st.beta = 0.2;
    st.force_beta = true;
    EXPECT_NO_THROW(poresph::runTransient(good, st));
  }
  auto st = s;
  st.output_tv = {};
  expectInvalid(good, st, "output_tv");
  st.output_tv = {0.1, 0.05};
  expectInvalid(good, st, "output_tv");
  st = s;
  st.D_e = 0.0;
  expectInvalid(good, st, "D_e");
  st = s;
  st.h_factor = nan;
  expectInvalid(good, st, "h_factor");
  st = s;
  st.snapshot_tv = {0.02};
  expectInvalid(good, st, "snapshot_tv");

  auto p = good;
  p.position.clear(), p.volume.clear(), p.diffusivity.clear(), p.kind.clear();
  expectInvalid(p, s, "empty");
  p = good;
  for (auto& k : p.kind)
    if (k == poresph::Kind::Fluid) k = poresph::Kind::Inlet;
  expectInvalid(p, s, "no fluid");
  for (double d : {nan, -1.0, 0.0}) {
    p = good;
    p.diffusivity[10] = d;
    expectInvalid(p, s, "diffusivity");
  }
  p = good;
  p.volume[3] = 0.0;
  expectInvalid(p, s, "volume");
  p = good;
  p.dim = 4;
  expectInvalid(p, s, "dim");
  p = good;
  p.axis = 2;
  expectInvalid(p, s, "axis");
  p = good;
  p.dx = 0.0;
  expectInvalid(p, s, "dx");
  p = good;
  p.volume.pop_back();
  expectInvalid(p, s, "same length");
}

TEST(Transient, SettingsThatWouldGiveAWrongAnswerAreRefused) {
  // Each of these ran to the end before and reported a tau with exit 0.
  const auto set = latticeColumn(3, {6, 6, 10}, 2e-4, 2);
  poresph::TransientSettings s;
  s.output_tv = {0.05, 0.1};
  auto message = [&](const poresph::TransientSettings& st) -> std::string {
    try {
      poresph::runTransient(set, st);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  auto st = s;
  st.integrator = poresph::Integrator::BDF2;
  st.cg_tolerance = 2.0;  // CG would stop before its first iteration
  EXPECT_NE(message(st).find("cg_tolerance"), std::string::npos) << message(st);
  st.cg_tolerance = 1e-6;
  st.dt = 1e-30;  // 10^30 steps: the count overflowed a long
  EXPECT_NE(message(st).find("steps"), std::string::npos) << message(st);
  EXPECT_THROW(poresph::runTransient(set, st), std::invalid_argument);

  st = s;
  st.beta = 5.0;  // forced far beyond the explicit step's stable range: diverges
  st.force_beta = true;
  EXPECT_THROW(poresph::runTransient(set, st), std::runtime_error);
  EXPECT_NE(message(st).find("diverged"), std::string::npos) << message(st);
  st.beta = 0.14;  // inside it: runs
  EXPECT_EQ(message(st), "");

  // Physically meaningless values are refused with the accepted range, before any work (an
  // h_factor of 10^6 used to hang in the neighbour search).
  st = s;
  st.D_e = 1e-300;
  EXPECT_NE(message(st).find("accepted range"), std::string::npos) << message(st);
  st = s;
  st.h_factor = 1e6;
  EXPECT_NE(message(st).find("accepted range"), std::string::npos) << message(st);
  poresph::SteadySettings ss;
  ss.h_factor = 1e6;
  EXPECT_THROW(poresph::solveSteady(set, ss), std::invalid_argument);
  poresph::FitSettings fs;
  fs.terms = 2000000000;  // used to hang in the series
  EXPECT_THROW(poresph::validateFitSettings(fs), std::invalid_argument);
}
