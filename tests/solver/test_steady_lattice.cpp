// The steady solve's lattice path (flood-fill connectivity, matrix-free operator, multigrid CG)
// against the general path (cell-list union-find, assembled operator, its multigrid CG at 1e-10): the
// same tau to 1e-8 on porous media, on baffles with one-site walls, dead ends and a sealed
// cavity, and in 2-D; the same bits on 1 and 2 threads; few CG iterations.
#include <gtest/gtest.h>
#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "discretisation/lattice_connectivity.hpp"
#include "discretisation/lattice_detect.hpp"
#include "lattice_column.hpp"
#include "poresph/connectivity.hpp"
#include "poresph/steady.hpp"
#include "poresph/transient.hpp"

namespace {

using poresph::test::latticeColumn;

/// Random overlapping spheres (radius 1.5 to 4 sites) until the solid fraction is 1 - n.
poresph::ParticleSet sphereColumn(int n, int nz, double porosity, unsigned long seed) {
  std::vector<char> solid(std::size_t(n) * n * nz, 0);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  std::size_t count = 0;
  while (double(count) < (1.0 - porosity) * double(solid.size())) {
    const double cx = gsl_rng_uniform(rng) * n, cy = gsl_rng_uniform(rng) * n, cz = gsl_rng_uniform(rng) * nz;
    const double r = 1.5 + 2.5 * gsl_rng_uniform(rng);
    for (int k = std::max(0, int(cz - r)); k < std::min(nz, int(cz + r) + 1); ++k)
      for (int j = std::max(0, int(cy - r)); j < std::min(n, int(cy + r) + 1); ++j)
        for (int i = std::max(0, int(cx - r)); i < std::min(n, int(cx + r) + 1); ++i) {
          char& s = solid[std::size_t(i) + std::size_t(n) * (j + std::size_t(n) * k)];
          if (!s && std::pow(i + 0.5 - cx, 2) + std::pow(j + 0.5 - cy, 2) + std::pow(k + 0.5 - cz, 2) < r * r) {
            s = 1;
            ++count;
          }
        }
  }
  gsl_rng_free(rng);
  return latticeColumn(3, {n, n, nz}, 2e-4, 2, [&](int i, int j, int k) {
    return solid[std::size_t(i) + std::size_t(n) * (j + std::size_t(n) * k)] != 0;
  });
}

/// Baffles: one-site walls across the column every 6 planes, each with one 2 x 2 hole in
/// alternating corners (a zigzag path), blind pockets hanging off each chamber, a sealed cavity.
poresph::ParticleSet baffles(int n = 16, int nz = 40) {
  return latticeColumn(3, {n, n, nz}, 2e-4, 2, [n](int i, int j, int k) {
    if (k % 6 == 3) {
      const bool left = (k / 6) % 2 == 0;
      const int hx = left ? 1 : n - 3;
      return !(i >= hx && i < hx + 2 && j >= 1 && j < 3);
    }
    // Dead ends: a solid sleeve around a blind tube open only towards the chamber below it.
    const bool sleeve = i >= 6 && i <= 9 && j >= 6 && j <= 9 && k % 6 != 2;
    const bool tube = i >= 7 && i <= 8 && j >= 7 && j <= 8 && k % 6 != 2;
    const bool shell = i >= 11 && i <= 14 && j >= 11 && j <= 14 && k >= 19 && k <= 22 && k % 6 != 3;
    const bool cavity = i >= 12 && i <= 13 && j >= 12 && j <= 13 && k >= 20 && k <= 21;
    return (sleeve && !tube) || (shell && !cavity);
  });
}

struct Pair {
  poresph::SteadyResult lattice, general;
};

Pair solveBoth(const poresph::ParticleSet& p) {
  poresph::SteadySettings s;
  Pair r;
  r.lattice = poresph::solveSteady(p, s);
  s.general_path = true;
  r.general = poresph::solveSteady(p, s);
  std::printf("tau lattice %.12f (%d CG iterations), general %.12f (%d), relative difference %.2e\n", r.lattice.tau,
              r.lattice.iterations, r.general.tau, r.general.iterations,
              (r.lattice.tau - r.general.tau) / r.general.tau);
  // The flux direction from each operator's own pair moments (the lattice's from its window of
  // planes where no face wraps): the same vector to the solves' tolerance.
  for (int b = 0; b < 3; ++b)
    EXPECT_NEAR(r.lattice.flux_direction[std::size_t(b)], r.general.flux_direction[std::size_t(b)], 1e-7) << "axis " << b;
  return r;
}

}  // namespace

TEST(SteadyLattice, PorousColumnMatchesTheGeneralPath) {
  const auto p = sphereColumn(24, 36, 0.5, 3);
  const Pair r = solveBoth(p);
  EXPECT_TRUE(r.lattice.lattice_path);
  EXPECT_FALSE(r.general.lattice_path);
  EXPECT_GT(r.general.tau, 1.3);  // a real medium, not a trivial one
  EXPECT_NEAR(r.lattice.tau, r.general.tau, 1e-8 * r.general.tau);
  EXPECT_NEAR(r.lattice.flux_open, r.general.flux_open, 1e-12 * r.general.flux_open);
  EXPECT_DOUBLE_EQ(r.lattice.porosity_open, r.general.porosity_open);
  EXPECT_LT(r.lattice.iterations, 30);
  EXPECT_LT(r.lattice.residual, 1e-10);
}

TEST(SteadyLattice, ThinWallsDeadEndsAndACavityConverge) {
  const auto p = baffles();
  const Pair r = solveBoth(p);
  EXPECT_TRUE(r.lattice.connected);
  EXPECT_GT(r.general.tau, 3.0);  // the zigzag through the holes is long
  EXPECT_NEAR(r.lattice.tau, r.general.tau, 1e-8 * r.general.tau);
  EXPECT_DOUBLE_EQ(r.lattice.porosity_open, r.general.porosity_open);
  EXPECT_LT(r.lattice.iterations, 40);
}

TEST(SteadyLattice, TwoDimensionsAndNarrowKernelMatchTheGeneralPath) {
  const auto p2 = latticeColumn(2, {50, 70, 1}, 1e-4, 1, [](int i, int j, int) {
    return std::pow(i % 10 - 4.5, 2) + std::pow(j % 10 - 4.5, 2) < 12.0;
  });
  const Pair r2 = solveBoth(p2);
  EXPECT_TRUE(r2.lattice.lattice_path);
  EXPECT_NEAR(r2.lattice.tau, r2.general.tau, 1e-8 * r2.general.tau);
  // h = 0.8 dx: corner pairs (r = 1.73 dx >= 2h) do not interact, so connectivity and stencil shrink.
  const auto p3 = sphereColumn(16, 24, 0.55, 5);
  poresph::SteadySettings s;
  s.h_factor = 0.8;
  const auto a = poresph::solveSteady(p3, s);
  s.general_path = true;
  const auto b = poresph::solveSteady(p3, s);
  EXPECT_TRUE(a.lattice_path);
  EXPECT_NEAR(a.tau, b.tau, 1e-8 * b.tau);
}

TEST(SteadyLattice, GradientAlongXMatchesTheGeneralPath) {
  // The gradient along x in 3-D and in 2-D: the operator, aggregation and closed-form open flux
  // must not assume z.
  const auto p3 = latticeColumn(3, {30, 12, 10}, 2e-4, 0, [](int i, int j, int k) {
    return (i % 7 < 3) && ((j + k) % 4 < 2) && i > 1 && i < 28;
  });
  const Pair r3 = solveBoth(p3);
  EXPECT_TRUE(r3.lattice.lattice_path);
  EXPECT_NEAR(r3.lattice.tau, r3.general.tau, 1e-8 * r3.general.tau);
  const auto p2 = latticeColumn(2, {60, 30, 1}, 1e-4, 0, [](int i, int j, int) { return (i % 9 < 4) && (j % 6 < 4); });
  const Pair r2 = solveBoth(p2);
  EXPECT_NEAR(r2.lattice.tau, r2.general.tau, 1e-8 * r2.general.tau);
}

TEST(SteadyLattice, OneThreadEqualsTwoThreads) {
  const auto p = sphereColumn(40, 48, 0.5, 11);  // large enough that both threads work
  poresph::SteadySettings s;
  s.threads = 1;
  const auto one = poresph::solveSteady(p, s);
  s.threads = 2;
  const auto two = poresph::solveSteady(p, s);
  EXPECT_TRUE(one.lattice_path);
  EXPECT_EQ(one.tau, two.tau);
  EXPECT_EQ(one.iterations, two.iterations);
  EXPECT_EQ(one.residual, two.residual);
}

TEST(SteadyLattice, LatticeConnectivityEqualsTheCellListUnionFind) {
  for (double h : {1.0, 0.8, 0.6}) {
    // A full wall across the column: no span, and the outlet's side is open by its own search.
    const auto wall = poresph::test::latticeColumn(3, {6, 6, 10}, 2e-4, 2, [](int, int, int k) { return k == 5; });
    // Serpentines: baffles open at alternate sides, so the path runs back against x (2-D and 3-D),
    // and a one-site post in each straight.
    auto serpentine = [](int i, int j, int k) {
      const int along = k, across = i;
      if (along % 4 == 1) return (along / 4) % 2 == 0 ? across < 9 : across > 1;
      return along % 4 == 3 && across == 5 && j == 0;
    };
    const auto s3 = poresph::test::latticeColumn(3, {11, 3, 21}, 2e-4, 2, serpentine);
    const auto s2 = poresph::test::latticeColumn(2, {11, 21, 1}, 2e-4, 1, [&](int i, int j, int) {
      return serpentine(i, 0, j);
    });
    for (const auto& p : {baffles(), sphereColumn(16, 24, 0.4, 2), wall, s3, s2}) {
      const auto grid = poresph::detail::detectLattice(p, h * p.dx, 1e-9);
      ASSERT_TRUE(grid.has_value());
      const auto b = poresph::detail::unionFindConnectivity(p, h * p.dx);
      for (int threads : {1, 2, 3}) {  // slabs of planes joined across their faces
        const auto a = poresph::detail::latticeConnectivity(p, *grid, threads);
        EXPECT_EQ(a.open, b.open) << "h = " << h << ", threads = " << threads;
        EXPECT_EQ(a.closed_count, b.closed_count);
        EXPECT_EQ(a.spans, b.spans);
      }
    }
  }
}

TEST(SteadyLattice, OffLatticeOrMixedSetsTakeTheGeneralPath) {
  auto p = sphereColumn(10, 14, 0.6, 1);
  p.diffusivity[5] = 0.5;
  EXPECT_FALSE(poresph::solveSteady(p, {}).lattice_path);
  p = sphereColumn(10, 14, 0.6, 1);
  p.position[3][0] += 0.3 * p.dx;
  EXPECT_FALSE(poresph::solveSteady(p, {}).lattice_path);
}

TEST(SteadyLattice, AParticleSetListedTwiceIsRefused) {
  // Every particle twice doubled each site's volume in the general operator (tau 0.885 instead of
  // 1.75 on a medium file); the lattice detection names the first pair instead.
  auto p = latticeColumn(3, {4, 4, 6}, 2e-4, 2, [](int i, int, int k) { return i == 1 && k == 2; });
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) p.add(p.position[i], p.volume[i], p.diffusivity[i], p.kind[i]);
  try {
    poresph::solveSteady(p, poresph::SteadySettings{});
    ADD_FAILURE() << "accepted a set listed twice";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("particles 0 and " + std::to_string(n)), std::string::npos) << e.what();
  }
  poresph::TransientSettings t;
  t.output_tv = {0.05};
  EXPECT_THROW(poresph::runTransient(p, t), std::invalid_argument);
}
