// The lattice stencil and the general sparse operator give the same profiles to round-off, and
// 1 thread gives the same result as 2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "golden_fit.hpp"
#include "lattice_column.hpp"
#include "poresph/transient.hpp"

namespace {

// A porous 3-D column of n x n x nz sites: a lattice of solid blocks with a closed cavity. At
// 26 x 26 x 60 (about 41,000 sites) both paths run on two threads.
poresph::ParticleSet porousColumn(int n = 26, int nz = 60) {
  return poresph::test::latticeColumn(3, {n, n, nz}, 2e-4, 2, [nz](int i, int j, int k) {
    const bool block = (i % 8 < 4) && (j % 8 < 4) && (k % 10 < 5) && k > 2 && k < nz - 3;
    const bool shell = i >= 12 && i <= 15 && j >= 12 && j <= 15 && k >= 20 && k <= 23;  // clear of the blocks
    const bool cavity = i >= 13 && i <= 14 && j >= 13 && j <= 14 && k >= 21 && k <= 22;
    return block || (shell && !cavity);
  });
}

void expectSameProfiles(const poresph::TransientResult& a, const poresph::TransientResult& b, double tol) {
  ASSERT_EQ(a.profiles.size(), b.profiles.size());
  for (std::size_t k = 0; k < a.profiles.size(); ++k) {
    ASSERT_EQ(a.profiles[k].C.size(), b.profiles[k].C.size());
    for (std::size_t s = 0; s < a.profiles[k].C.size(); ++s)
      EXPECT_NEAR(a.profiles[k].C[s], b.profiles[k].C[s], tol) << "profile " << k << " slice " << s;
  }
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.n_interactions, b.n_interactions);
  EXPECT_EQ(a.n_fluid_closed, b.n_fluid_closed);
}

}  // namespace

TEST(FastPath, LatticeStencilEqualsGeneralOperator3D) {
  const auto set = porousColumn(20, 40);
  poresph::TransientSettings s;
  s.output_tv = {0.005, 0.02};
  const auto fast = poresph::runTransient(set, s);
  s.general_path = true;
  const auto general = poresph::runTransient(set, s);
  EXPECT_TRUE(fast.lattice_path);
  EXPECT_FALSE(general.lattice_path);
  EXPECT_EQ(fast.n_fluid_closed, 8u);
  expectSameProfiles(fast, general, 1e-12);
  EXPECT_LT(fast.profiles[1].C[3], 0.9);  // the profiles are not trivially equal
}

TEST(FastPath, LatticeStencilEqualsGeneralOperator2D) {
  const auto set = poresph::test::latticeColumn(2, {40, 60, 1}, 1e-4, 1, [](int i, int j, int) {
    return std::pow(i % 10 - 4.5, 2) + std::pow(j % 10 - 4.5, 2) < 9.0 && j > 3 && j < 56;
  });
  poresph::TransientSettings s;
  s.output_tv = {0.02, 0.1};
  const auto fast = poresph::runTransient(set, s);
  s.general_path = true;
  const auto general = poresph::runTransient(set, s);
  EXPECT_TRUE(fast.lattice_path);
  expectSameProfiles(fast, general, 1e-12);
}

TEST(FastPath, NonLatticeSetsTakeTheGeneralPath) {
  auto set = poresph::test::latticeColumn(2, {6, 10, 1}, 1e-4, 1);
  poresph::TransientSettings s;
  s.output_tv = {0.01};
  set.diffusivity[5] = 0.5;
  EXPECT_FALSE(poresph::runTransient(set, s).lattice_path);
  set.diffusivity[5] = 1.0;
  set.position[5][0] += 1e-6;
  EXPECT_FALSE(poresph::runTransient(set, s).lattice_path);
  set.position[5][0] -= 1e-6;
  EXPECT_TRUE(poresph::runTransient(set, s).lattice_path);
  s.h_factor = 1.3;
  EXPECT_FALSE(poresph::runTransient(set, s).lattice_path);
}

TEST(FastPath, OneThreadEqualsTwoThreads) {
  const auto set = porousColumn();
  for (int variant = 0; variant < 3; ++variant) {  // lattice double, lattice float, general
    poresph::TransientSettings s;
    s.output_tv = {0.005};
    s.single_precision = variant == 1;
    s.general_path = variant == 2;
    s.threads = 1;
    const auto one = poresph::runTransient(set, s);
    s.threads = 2;
    const auto two = poresph::runTransient(set, s);
    expectSameProfiles(one, two, 0.0);
  }
}

TEST(FastPath, SinglePrecisionKeepsTauToOneInTenThousand) {
  // Float state on the lattice stencil: 2,560 steps to T_v = 0.2 on the porous column.
  const auto set = porousColumn(20, 40);
  poresph::TransientSettings s;
  s.output_tv = {0.05, 0.2};
  const auto dbl = poresph::runTransient(set, s);
  s.single_precision = true;
  const auto flt = poresph::runTransient(set, s);
  expectSameProfiles(dbl, flt, 2e-5);
  for (std::size_t k = 0; k < 2; ++k) {
    const double td = poresph::test::goldenTau(dbl.profiles[k]), tf = poresph::test::goldenTau(flt.profiles[k]);
    std::printf("T_v = %.2f: tau double %.7f, float %.7f, relative difference %.2e\n", dbl.profiles[k].tv, td, tf,
                std::abs(tf - td) / td);
    EXPECT_NEAR(tf, td, 1e-4 * td);
  }
}
