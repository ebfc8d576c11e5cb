// The lattice stencil and the general sparse operator give the same profiles to round-off, and
// 1 thread gives the same result as 2.
#include <gtest/gtest.h>

#include <cmath>

#include "lattice_column.hpp"
#include "poresph/transient.hpp"

namespace {

// A porous 3-D column: a lattice of solid blocks with a closed cavity, about 41,000 sites, so both
// paths run on two threads.
poresph::ParticleSet porousColumn() {
  return poresph::test::latticeColumn(3, {26, 26, 60}, 2e-4, 2, [](int i, int j, int k) {
    const bool block = (i % 8 < 4) && (j % 8 < 4) && (k % 10 < 5) && k > 2 && k < 57;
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
  const auto set = porousColumn();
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
  for (bool general : {false, true}) {
    poresph::TransientSettings s;
    s.output_tv = {0.005};
    s.general_path = general;
    s.threads = 1;
    const auto one = poresph::runTransient(set, s);
    s.threads = 2;
    const auto two = poresph::runTransient(set, s);
    expectSameProfiles(one, two, 0.0);
  }
}
