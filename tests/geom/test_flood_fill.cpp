// Flood fill with the solver's stencil: planted closed cavities are found, dead ends and pores
// joined only through a voxel corner are kept, r = 2h exactly does not join, and the seeds follow
// the boundary layers.
#include <gtest/gtest.h>

#include <stdexcept>

#include "poresph/geom/flood_fill.hpp"
#include "poresph/geom/voxelise.hpp"

namespace g = poresph::geom;

namespace {
poresph::SolidMask solidBlock(int nx, int ny, int nz) {
  poresph::SolidMask m = g::makeLattice(nz == 1 ? 2 : 3, {nx * 1e-4, ny * 1e-4, nz * 1e-4}, 1e-4);
  std::fill(m.solid.begin(), m.solid.end(), 1);
  return m;
}
void pore(poresph::SolidMask& m, int i, int j, int k) { m.solid[m.index(i, j, k)] = 0; }

/// 10^3 solid block with: a spanning channel at (2, 2, *); a dead end (4, 4, 0..4) with a pocket
/// (5, 5, 5) joined to its tip only through a corner; a channel (8, 1, 0..3) with a pocket at
/// (8, 1, 5), two sites (r = 2 dx) beyond its tip; a 2 x 2 x 2 cavity at (1..2, 6..7, 5..6).
poresph::SolidMask planted() {
  poresph::SolidMask m = solidBlock(10, 10, 10);
  for (int k = 0; k < 10; ++k) pore(m, 2, 2, k);
  for (int k = 0; k <= 4; ++k) pore(m, 4, 4, k);
  pore(m, 5, 5, 5);
  for (int k = 0; k <= 3; ++k) pore(m, 8, 1, k);
  pore(m, 8, 1, 5);
  for (int k = 5; k <= 6; ++k)
    for (int j = 6; j <= 7; ++j)
      for (int i = 1; i <= 2; ++i) pore(m, i, j, k);
  return m;
}
}  // namespace

TEST(Stencil, MatchesTheInteractionRangeOfTheKernel) {
  EXPECT_EQ(poresph::interactionStencil(3, 1.0).size(), 26u);  // r < 2h: (2, 0, 0) excluded
  EXPECT_EQ(poresph::interactionStencil(2, 1.0).size(), 8u);
  EXPECT_EQ(poresph::interactionStencil(3, 1.5).size(), 92u);  // a^2+b^2+c^2 in {1,2,3,4,5,6,8}
  EXPECT_EQ(poresph::interactionStencil(2, 1.5).size(), 24u);
  EXPECT_EQ(poresph::interactionStencil(3, 0.8).size(), 18u);  // faces and edges, no corners
}

TEST(FloodFill, EmptyColumnIsAllOpenAndSpans) {
  const poresph::SolidMask m = g::makeLattice(3, {1e-3, 1e-3, 2e-3}, 1e-4);
  const g::FloodFill f = g::floodFill(m, 3, 2);
  EXPECT_EQ(f.open_sites, m.sites());
  EXPECT_EQ(f.closed_sites, 0u);
  EXPECT_EQ(f.closed_components, 0u);
  EXPECT_TRUE(f.spans);
}

TEST(FloodFill, RemovesCavitiesKeepsDeadEndsAndCornerJoinedPores) {
  const poresph::SolidMask m = planted();
  const g::FloodFill f = g::floodFill(m, 3, 2, 1.0);
  EXPECT_TRUE(f.spans);
  EXPECT_EQ(f.pore_sites, 10u + 5 + 1 + 4 + 1 + 8);
  EXPECT_TRUE(f.open(m.index(2, 2, 5)));
  EXPECT_EQ(f.reach[m.index(4, 4, 4)], g::FloodFill::kFromInlet);  // dead end: inlet only, kept
  EXPECT_TRUE(f.open(m.index(5, 5, 5)));                            // corner-joined: kept
  EXPECT_FALSE(f.open(m.index(8, 1, 5)));                           // r = 2 dx = 2h: not joined
  EXPECT_FALSE(f.open(m.index(1, 6, 5)));                           // cavity
  EXPECT_EQ(f.closed_sites, 1u + 8u);
  EXPECT_EQ(f.closed_components, 2u);
}

TEST(FloodFill, ConnectivityFollowsTheSmoothingLength) {
  const poresph::SolidMask m = planted();
  // h = 0.8 dx: r < 1.6 dx, corners (r = 1.73 dx) no longer join.
  const g::FloodFill narrow = g::floodFill(m, 3, 2, 0.8);
  EXPECT_FALSE(narrow.open(m.index(5, 5, 5)));
  EXPECT_TRUE(narrow.open(m.index(4, 4, 4)));
  // h = 1.2 dx: r < 2.4 dx, the pocket two sites beyond a tip joins.
  const g::FloodFill wide = g::floodFill(m, 3, 2, 1.2);
  EXPECT_TRUE(wide.open(m.index(8, 1, 5)));
  EXPECT_FALSE(wide.open(m.index(1, 6, 5)));
  EXPECT_EQ(wide.closed_components, 1u);
}

TEST(FloodFill, SeedsAreTheSlicesThatReachTheBoundaryLayers) {
  // A pore in slice 1 behind a solid slice 0: the inlet layer at -dx/2 is 2 dx away.
  poresph::SolidMask m = solidBlock(4, 4, 6);
  pore(m, 1, 1, 1);
  pore(m, 2, 2, 4);  // slice N-2 behind a solid slice N-1: 2 dx from the outlet layer
  const g::FloodFill h1 = g::floodFill(m, 3, 2, 1.0);
  EXPECT_EQ(h1.open_sites, 0u);
  EXPECT_EQ(h1.closed_components, 2u);
  const g::FloodFill h12 = g::floodFill(m, 3, 2, 1.2);
  EXPECT_EQ(h12.reach[m.index(1, 1, 1)], g::FloodFill::kFromInlet);
  EXPECT_EQ(h12.reach[m.index(2, 2, 4)], g::FloodFill::kFromOutlet);
  EXPECT_FALSE(h12.spans);
  // The gradient axis decides which faces are reservoirs.
  poresph::SolidMask x = solidBlock(6, 4, 4);
  pore(x, 0, 1, 1);
  EXPECT_TRUE(g::floodFill(x, 3, 0).open(x.index(0, 1, 1)));
  EXPECT_FALSE(g::floodFill(x, 3, 2).open(x.index(0, 1, 1)));
}

TEST(FloodFill, TwoDimensionalDiagonalsJoin) {
  poresph::SolidMask m = solidBlock(6, 6, 1);
  for (int j = 0; j < 6; ++j) pore(m, j, j, 0);  // a diagonal staircase from inlet to outlet
  pore(m, 5, 0, 0);                               // an isolated pore in the inlet slice: open (dead end)
  pore(m, 3, 0, 0);
  pore(m, 0, 3, 0);                               // isolated interior pore: closed
  const g::FloodFill f = g::floodFill(m, 2, 1);
  EXPECT_TRUE(f.spans);
  EXPECT_TRUE(f.open(m.index(5, 0, 0)));
  EXPECT_FALSE(f.open(m.index(0, 3, 0)));
  EXPECT_EQ(f.closed_sites, 1u);
}

TEST(FloodFill, RefusesInconsistentInput) {
  poresph::SolidMask m = g::makeLattice(3, {1e-3, 1e-3, 1e-3}, 1e-4);
  EXPECT_THROW(g::floodFill(m, 3, 3), std::invalid_argument);
  EXPECT_THROW(g::floodFill(m, 3, 2, 0.0), std::invalid_argument);
  m.solid.pop_back();
  EXPECT_THROW(g::floodFill(m, 3, 2), std::invalid_argument);
}
