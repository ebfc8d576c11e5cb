// findConnectivity: open column, a blocking wall, the r = 2h rule, closed cavities; a given
// connectivity passed to runTransient and solveSteady.
#include <gtest/gtest.h>

#include "lattice_column.hpp"
#include "poresph/connectivity.hpp"
#include "poresph/steady.hpp"
#include "poresph/transient.hpp"

using poresph::test::latticeColumn;

TEST(Connectivity, OpenColumnSpans) {
  const auto p = latticeColumn(3, {5, 5, 10}, 1e-4, 2);
  const auto c = poresph::findConnectivity(p, 1e-4);
  EXPECT_TRUE(c.spans);
  EXPECT_EQ(c.closed_count, 0u);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(c.open[i], p.kind[i] == poresph::Kind::Fluid);
}

TEST(Connectivity, OneSiteWallBlocksAtHEqualsDxButNotBeyond) {
  // A full solid plane at k = 5: across it the nearest pair is 2 dx apart, which at h = dx is
  // r = 2h exactly and does not interact; at h = 1.2 dx it does.
  const auto p = latticeColumn(3, {4, 4, 10}, 1e-4, 2, [](int, int, int k) { return k == 5; });
  const auto blocked = poresph::findConnectivity(p, 1e-4);
  EXPECT_FALSE(blocked.spans);
  EXPECT_EQ(blocked.closed_count, 0u);  // both halves touch a reservoir
  EXPECT_TRUE(poresph::findConnectivity(p, 1.2e-4).spans);
}

TEST(Connectivity, SealedRegionIsClosed) {
  // Two walls: the fluid between k = 3 and k = 6 is cut off from both reservoirs.
  const auto p = latticeColumn(2, {6, 10, 1}, 1e-4, 1, [](int, int j, int) { return j == 2 || j == 7; });
  const auto c = poresph::findConnectivity(p, 1e-4);
  EXPECT_FALSE(c.spans);
  EXPECT_EQ(c.closed_count, 6u * 4u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double y = p.position[i][1] / 1e-4;
    if (p.kind[i] == poresph::Kind::Fluid) EXPECT_EQ(c.open[i], !(y > 3 && y < 7)) << y;
  }
}

TEST(Connectivity, DiagonalContactConnectsAt26Neighbourhood) {
  // A wall with one hole, and the fluid beyond reached only through a diagonal step.
  const auto p = latticeColumn(3, {3, 3, 6}, 1e-4, 2, [](int i, int j, int k) {
    if (k == 2) return !(i == 0 && j == 0);  // hole at (0, 0, 2)
    if (k == 3) return !(i == 1 && j == 1);  // hole at (1, 1, 3): diagonal neighbour of the first
    return false;
  });
  EXPECT_TRUE(poresph::findConnectivity(p, 1e-4).spans);
  EXPECT_THROW(poresph::findConnectivity(p, 0.0), std::invalid_argument);
}

TEST(Connectivity, OneDiscretisationServesBothSolvers) {
  // runTransient and solveSteady on a Discretisation built once (as analyse does) give the same
  // answers as on the particle set, and refuse settings the discretisation was not built with.
  const auto p = latticeColumn(3, {6, 6, 12}, 2e-4, 2, [](int i, int j, int k) { return k == 6 && (i + j) % 3 == 0; });
  poresph::TransientSettings ts;
  ts.output_tv = {0.05};
  const poresph::Discretisation disc(p, ts);
  EXPECT_EQ(disc.connectivity().open, poresph::findConnectivity(p, 2e-4).open);
  EXPECT_EQ(poresph::runTransient(disc, ts).profiles[0].C, poresph::runTransient(p, ts).profiles[0].C);
  poresph::SteadySettings ss;
  EXPECT_EQ(poresph::solveSteady(disc, ss).tau, poresph::solveSteady(p, ss).tau);

  ts.D_e = 2e-9;
  EXPECT_THROW(poresph::runTransient(disc, ts), std::invalid_argument);
  ss.h_factor = 0.9;
  EXPECT_THROW(poresph::solveSteady(disc, ss), std::invalid_argument);
  ss.h_factor = 1.0;
  ss.exclude_closed = false;
  EXPECT_THROW(poresph::solveSteady(p, ss), std::invalid_argument);
}
