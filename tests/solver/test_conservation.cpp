// Total mass sum_i V_i C_i is an invariant of the operator when no particle is held: every pair
// exchanges V_i V_j K_ij F_ij (C_j - C_i) antisymmetrically. Checked over 10^4 Heun steps on both
// paths, from a random initial state that does diffuse (its variance must drop).
#include <gtest/gtest.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>

#include "lattice_column.hpp"
#include "poresph/transient.hpp"

namespace {

struct Moments {
  double mass = 0.0, variance = 0.0;
};

Moments moments(const poresph::ParticleSet& p, const std::vector<double>& c) {
  Moments m;
  double vol = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    m.mass += p.volume[i] * c[i];
    vol += p.volume[i];
  }
  for (std::size_t i = 0; i < p.size(); ++i) m.variance += p.volume[i] * std::pow(c[i] - m.mass / vol, 2) / vol;
  return m;
}

void checkConservation(const poresph::ParticleSet& p, bool expect_lattice, gsl_rng* rng) {
  poresph::TransientSettings s;
  s.exclude_closed = false;
  s.initial.resize(p.size());
  for (double& c : s.initial) c = gsl_rng_uniform(rng);
  // 10^4 steps of dt = beta h^2 / D_max.
  const double D_max = 1e-9 * *std::max_element(p.diffusivity.begin(), p.diffusivity.end());
  const double dt = poresph::defaultBeta(p.dim) * p.dx * p.dx / D_max, L = p.length();
  s.output_tv = {1e4 * dt * 1e-9 / (L * L)};
  s.snapshot_tv = s.output_tv;
  const auto r = poresph::runTransient(p, s);
  EXPECT_EQ(r.lattice_path, expect_lattice);
  EXPECT_EQ(r.steps, 10000);
  const Moments before = moments(p, s.initial), after = moments(p, r.snapshots.at(0));
  EXPECT_NEAR(after.mass, before.mass, 1e-12 * before.mass);
  EXPECT_LT(after.variance, 0.1 * before.variance);  // it did diffuse
}

}  // namespace

TEST(Conservation, LatticeAndGeneralPathsKeepTotalMass) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 42);
  // A 2-D box with a solid block, no boundary particles: the lattice path.
  auto p = poresph::test::latticeColumn(
      2, {30, 30, 1}, 1e-4, 1, [](int i, int j, int) { return i > 10 && i < 20 && j > 5 && j < 15; }, {}, 0);
  checkConservation(p, true, rng);
  // The same set with per-particle diffusivity and volume and jittered positions: the general path.
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.diffusivity[i] = 0.2 + gsl_rng_uniform(rng);
    p.volume[i] *= 0.5 + gsl_rng_uniform(rng);
    p.position[i][0] += 0.2 * p.dx * (gsl_rng_uniform(rng) - 0.5);
    p.position[i][1] += 0.2 * p.dx * (gsl_rng_uniform(rng) - 0.5);
  }
  checkConservation(p, false, rng);
  // 3-D, lattice path.
  checkConservation(poresph::test::latticeColumn(3, {8, 8, 8}, 2e-4, 2, {}, {}, 0), true, rng);
  gsl_rng_free(rng);
}
