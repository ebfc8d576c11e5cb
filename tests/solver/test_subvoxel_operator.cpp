// The general operator with sub-voxel pair apertures (poresph/pair_aperture.hpp): for any
// apertures and cut volumes it stays symmetric (V_i A_ij = V_j A_ji) and conservative (every
// pair exchanges c_ij dx^2d K F (C_j - C_i) antisymmetrically: the columns of K sum to zero);
// apertures of 1 with V = dx^d are today's operator exactly; what it cannot take is refused.
#include <gtest/gtest.h>
#include <gsl/gsl_rng.h>

#include <cmath>

#include "discretisation/general_operator.hpp"
#include "lattice_column.hpp"
#include "poresph/discretisation.hpp"
#include "poresph/pair_aperture.hpp"
#include "poresph/steady.hpp"
#include "poresph/transient.hpp"

namespace {

/// A 2-D (or 3-D) box with a solid block and no boundary particles; random cut volumes and apertures.
poresph::ParticleSet cutSet(int dim, gsl_rng* rng) {
  auto p = poresph::test::latticeColumn(
      dim, {12, 10, dim == 3 ? 8 : 1}, 1e-4, dim - 1, [](int i, int j, int) { return i > 3 && i < 7 && j > 2 && j < 6; },
      {}, 0);
  const double cell = std::pow(1e-4, dim);
  for (double& v : p.volume) v = cell * (0.01 + 0.99 * gsl_rng_uniform(rng));
  p.aperture.resize(p.size() * std::size_t(poresph::apertureSlots(dim)));
  for (float& c : p.aperture) c = float(gsl_rng_uniform(rng));
  return p;
}

Eigen::VectorXd times(const poresph::detail::Operator& op, const Eigen::VectorXd& x) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(x.size());
  op.apply(x, y, 0.0, 1.0, 0.0, 1.0);  // y = K x
  return y;
}

}  // namespace

TEST(SubvoxelOperator, SymmetricAndConservativeForAnyApertures) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 7);
  for (int dim : {2, 3}) {
    const poresph::ParticleSet p = cutSet(dim, rng);
    poresph::DiscretisationSettings s;
    s.exclude_closed = false;
    poresph::Discretisation d(p, s);
    EXPECT_FALSE(d.onLattice());  // the lattice operator has one weight per neighbour class
    const auto& op = d.op();
    const long n = long(op.size());
    Eigen::VectorXd x(n), y(n);
    for (long i = 0; i < n; ++i) x[i] = gsl_rng_uniform(rng), y[i] = gsl_rng_uniform(rng);
    const double xKy = x.dot(times(op, y)), yKx = y.dot(times(op, x));
    EXPECT_NEAR(xKy, yKx, 1e-12 * std::abs(xKy)) << dim << "-D";
    // Total mass sum V C is invariant: 1^T K x = 0 for every x.
    const Eigen::VectorXd Kx = times(op, x);
    EXPECT_NEAR(Kx.sum(), 0.0, 1e-12 * Kx.cwiseAbs().sum()) << dim << "-D";
    EXPECT_GT(Kx.cwiseAbs().sum(), 0.0);
  }
  gsl_rng_free(rng);
}

TEST(SubvoxelOperator, FullAperturesAndVolumesAreTodaysOperator) {
  auto p = poresph::test::latticeColumn(2, {12, 20, 1}, 1e-4, 1, [](int i, int j, int) { return i > 3 && i < 8 && j > 6 && j < 12; });
  poresph::SteadySettings s;
  s.general_path = true;
  const poresph::SteadyResult plain = poresph::solveSteady(p, s);
  p.aperture.assign(p.size() * 4, 1.0f);
  const poresph::SteadyResult cut = poresph::solveSteady(p, s);
  EXPECT_FALSE(cut.lattice_path);
  EXPECT_NEAR(cut.tau, plain.tau, 1e-9 * plain.tau);
  EXPECT_NEAR(cut.flux, plain.flux, 1e-9 * plain.flux);
}

TEST(SubvoxelOperator, WhatTheAperturesDoNotCoverIsRefused) {
  auto p = poresph::test::latticeColumn(2, {12, 20, 1}, 1e-4, 1, [](int, int, int) { return false; });
  p.aperture.assign(p.size() * 4, 1.0f);
  poresph::DiscretisationSettings s;
  s.h_factor = 1.3;  // the stencil reaches beyond the 3 x 3 the apertures cover
  EXPECT_THROW(poresph::Discretisation(p, s), std::invalid_argument);
  s.h_factor = 1.0;
  s.mirror[0] = true;
  EXPECT_THROW(poresph::Discretisation(p, s), std::invalid_argument);
  p.aperture.pop_back();
  EXPECT_THROW(poresph::Discretisation(p, {}), std::invalid_argument);
  p.aperture.push_back(1.5f);
  EXPECT_THROW(poresph::Discretisation(p, {}), std::invalid_argument);
}

// The explicit step would have to shrink with the smallest cut cell: Heun is refused with the
// reason, the implicit integrators run, and the steady-only path never meets the refusal.
TEST(SubvoxelOperator, HeunIsRefusedTheImplicitIntegratorsRun) {
  auto p = poresph::test::latticeColumn(2, {12, 20, 1}, 1e-4, 1, [](int i, int j, int) { return i > 3 && i < 8 && j > 6 && j < 12; });
  p.aperture.assign(p.size() * 4, 1.0f);
  poresph::TransientSettings t;
  t.output_tv = {0.05};
  EXPECT_THROW(poresph::runTransient(p, t), std::invalid_argument);
  t.integrator = poresph::Integrator::BDF2;
  const poresph::TransientResult r = poresph::runTransient(p, t);
  EXPECT_FALSE(r.lattice_path);
  ASSERT_EQ(r.profiles.size(), 1u);
  for (double c : r.profiles[0].C) EXPECT_TRUE(c > 0.0 && c < 1.0);
}
