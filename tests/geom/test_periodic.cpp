// Periodic media (issue 13): bodies that cross a periodic face reappear on the opposite one, the
// wrapped mask is one cell of a medium invariant under a shift by the period, plates still meet
// their porosity target, and the flood fill opens pores that reach an end only through the wrap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "poresph/geom/emit_particles.hpp"
#include "poresph/geom/flood_fill.hpp"
#include "poresph/geom/inline_array.hpp"
#include "poresph/geom/plate_medium.hpp"
#include "poresph/geom/voxelise.hpp"

namespace g = poresph::geom;
using poresph::SolidMask;

namespace {

constexpr g::PeriodicAxes kNone{false, false, false}, kX{true, false, false}, kXY{true, true, false};

/// The mask moved by (di, dj, dk) sites with wrap-around: site s goes to s + d (mod dims).
SolidMask rolled(const SolidMask& m, int di, int dj, int dk) {
  SolidMask out = m;
  for (int k = 0; k < m.dims[2]; ++k)
    for (int j = 0; j < m.dims[1]; ++j)
      for (int i = 0; i < m.dims[0]; ++i) {
        const int a = (i + di) % m.dims[0], b = (j + dj) % m.dims[1], c = (k + dk) % m.dims[2];
        out.solid[out.index(a, b, c)] = m.solid[m.index(i, j, k)];
      }
  return out;
}

/// A thin tilted slab: long enough (6 mm) to cross a 4 mm period more than once.
g::Cuboid tiltedPlate(const poresph::Vec3& centre) {
  return g::orientedPlate(centre, 6.1e-3, 1.7e-3, 0.53e-3, 35.0, 20.0, 50.0);
}

SolidMask solidBlock(int nx, int ny, int nz) {
  SolidMask m = g::makeLattice(nz == 1 ? 2 : 3, {nx * 1e-4, ny * 1e-4, nz * 1e-4}, 1e-4);
  std::fill(m.solid.begin(), m.solid.end(), 1);
  return m;
}
void pore(SolidMask& m, int i, int j, int k) { m.solid[m.index(i, j, k)] = 0; }

}  // namespace

TEST(PeriodicVoxelise, CircleCrossingAPeriodicFaceReappearsOnTheOppositeFace) {
  // 40 x 30 sites at 0.1 mm; a circle of radius 0.537 mm centred 0.213 mm from the x = 0 face.
  SolidMask clipped = g::makeLattice(2, {4e-3, 3e-3, 0}, 1e-4), wrapped = clipped;
  const g::Sphere c{{0.213e-3, 1.5e-3, 0}, 0.537e-3};
  g::addSphere(clipped, 2, c);
  g::addSphere(wrapped, 2, c, nullptr, kX);
  EXPECT_FALSE(clipped.solid[clipped.index(39, 15, 0)]);
  EXPECT_TRUE(wrapped.solid[wrapped.index(39, 15, 0)]);  // 0.263 mm from the image at x = 4.213 mm
  // The whole circle is in the cell: as many sites as the same circle moved 20 sites inward,
  // and the same sites once rolled back.
  SolidMask inside = g::makeLattice(2, {4e-3, 3e-3, 0}, 1e-4);
  g::addSphere(inside, 2, {{c.centre[0] + 20 * 1e-4, c.centre[1], 0}, c.radius});
  EXPECT_GT(g::solidCount(wrapped), g::solidCount(clipped));
  EXPECT_EQ(rolled(wrapped, 20, 0, 0).solid, inside.solid);
}

TEST(PeriodicVoxelise, NonPeriodicAxesStillClip) {
  SolidMask m = g::makeLattice(2, {4e-3, 3e-3, 0}, 1e-4);
  g::addSphere(m, 2, {{0.213e-3, 0.2e-3, 0}, 0.537e-3}, nullptr, kX);  // crosses x = 0 and y = 0
  EXPECT_TRUE(m.solid[m.index(39, 1, 0)]);   // wrapped along x
  EXPECT_FALSE(m.solid[m.index(2, 29, 0)]);  // clipped along y
  EXPECT_FALSE(m.solid[m.index(39, 29, 0)]);
}

TEST(PeriodicVoxelise, MaskIsInvariantUnderAShiftByThePeriod) {
  // 40 x 30 x 20 sites; x and y periodic. A plate longer than the x period, near a corner.
  const poresph::Vec3 size{4e-3, 3e-3, 2e-3};
  const poresph::Vec3 c{0.31e-3, 2.87e-3, 1.04e-3};
  SolidMask ref = g::makeLattice(3, size, 1e-4);
  std::vector<std::size_t> changed;
  const std::size_t added = g::addCuboid(ref, tiltedPlate(c), &changed, kXY);
  EXPECT_EQ(added, changed.size());
  EXPECT_EQ(added, g::solidCount(ref));
  for (int nx : {-2, -1, 1, 3})
    for (int ny : {-1, 0, 2}) {
      SolidMask shifted = g::makeLattice(3, size, 1e-4);
      g::addCuboid(shifted, tiltedPlate({c[0] + nx * size[0], c[1] + ny * size[1], c[2]}), nullptr, kXY);
      EXPECT_EQ(shifted.solid, ref.solid) << nx << ", " << ny;
    }
  // A shift by whole sites moves the mask by those sites, wrapping: no seam at the faces.
  SolidMask moved = g::makeLattice(3, size, 1e-4);
  g::addCuboid(moved, tiltedPlate({c[0] + 13e-4, c[1] + 7e-4, c[2]}), nullptr, kXY);
  EXPECT_EQ(rolled(ref, 13, 7, 0).solid, moved.solid);
  // Along z (not periodic) the plate is clipped: fewer sites than the wrapped-along-z one.
  SolidMask all = g::makeLattice(3, size, 1e-4);
  g::addCuboid(all, tiltedPlate(c), nullptr, {true, true, true});
  EXPECT_GT(g::solidCount(all), g::solidCount(ref));
}

TEST(PeriodicPlates, MediumIsPeriodicAndMeetsItsPorosityTarget) {
  for (double angle : {0.0, 45.0, 90.0}) {
    g::PlateSettings s;
    s.size = {8e-3, 8e-3, 10e-3};
    s.angle_deg = angle;
    s.seed = 12345;
    s.periodic = kXY;
    const g::PlateMedium m = g::makePlateMedium(s);
    EXPECT_NEAR(m.porosity, 0.45, 0.005) << angle;  // one plate is under 0.005 of the column
    EXPECT_NEAR(g::porosity(m.mask), m.porosity, 1e-12);
    // Centres fill one period laterally (no dilation there) and the dilated column along z.
    const double R = 0.5 * std::sqrt(3e-3 * 3e-3 + 2.4e-3 * 2.4e-3 + 0.8e-3 * 0.8e-3);
    const double region = 8e-3 * 8e-3 * (10e-3 + 2 * R), meanV = 2.5e-3 * 2.0e-3 * 0.6e-3;
    EXPECT_NEAR(std::exp(-double(m.plates.size()) * meanV / region), m.porosity, 0.03) << angle;
    for (const g::Cuboid& c : m.plates) {
      EXPECT_GE(c.centre[0], 0.0);
      EXPECT_LT(c.centre[0], 8e-3);
      EXPECT_GE(c.centre[1], 0.0);
      EXPECT_LT(c.centre[1], 8e-3);
    }
    // The kept plates, each moved by whole sites, give the rolled mask: the union is periodic.
    SolidMask moved = g::makeLattice(3, s.size, s.dx);
    for (g::Cuboid c : m.plates) {
      c.centre[0] += 17 * s.dx;
      c.centre[1] += 29 * s.dx;
      g::addCuboid(moved, c, nullptr, kXY);
    }
    EXPECT_EQ(rolled(m.mask, 17, 29, 0).solid, moved.solid) << angle;
    // Some plate crosses the x = 0 face and its sites show up beside the x = L face.
    std::size_t last_slice = 0;
    for (int k = 0; k < m.mask.dims[2]; ++k)
      for (int j = 0; j < m.mask.dims[1]; ++j) last_slice += m.mask.solid[m.mask.index(m.mask.dims[0] - 1, j, k)];
    EXPECT_GT(last_slice, 0u);
  }
}

TEST(PeriodicPlates, DefaultIsUnchangedByTheOption) {
  g::PlateSettings s;
  s.size = {4e-3, 4e-3, 6e-3};
  const g::PlateMedium a = g::makePlateMedium(s);
  s.periodic = kNone;
  EXPECT_EQ(g::makePlateMedium(s).mask.solid, a.mask.solid);
  s.periodic = kXY;
  EXPECT_NE(g::makePlateMedium(s).mask.solid, a.mask.solid);
}

TEST(PeriodicInline, WholeNumberOfPitchesGivesTheClippedArrayOtherwiseASeam) {
  g::InlineSettings s;  // the paper's 2-D case: 12 mm = 4 pitches
  SolidMask clipped = g::makeLattice(2, s.size, 1e-4), wrapped = clipped;
  g::addSpheres(clipped, 2, g::inlineArray(s));
  s.periodic = kXY;
  const auto bodies = g::inlineArray(s);
  EXPECT_EQ(bodies.size(), 16u);  // only those centred in the cell
  g::addSpheres(wrapped, 2, bodies, s.periodic);
  EXPECT_EQ(wrapped.solid, clipped.solid);
  // 10 mm is not a whole number of 3 mm pitches: centres at 1.5, 4.5, 7.5 mm only, and the
  // wrapped cell is still invariant under a roll by one pitch (30 sites) along x and y.
  s.size = {10e-3, 10e-3, 0};
  s.radius = 1.2e-3;
  SolidMask seamed = g::makeLattice(2, s.size, 1e-4);
  const auto nine = g::inlineArray(s);
  EXPECT_EQ(nine.size(), 9u);
  g::addSpheres(seamed, 2, nine, s.periodic);
  SolidMask moved = g::makeLattice(2, s.size, 1e-4);
  for (g::Sphere b : nine) {
    b.centre[0] += 30e-4;
    b.centre[1] += 30e-4;
    g::addSphere(moved, 2, b, nullptr, s.periodic);
  }
  EXPECT_EQ(rolled(seamed, 30, 30, 0).solid, moved.solid);
}

// Solid 8 x 6 x 10 block, gradient along z: channel A (0, 2, 0..5) from the inlet; channel B
// (7, 1, 5..9) from the outlet, joined to A only across the x faces at k = 5; a pocket (7, 3, 6)
// whose only pore neighbour is A's (0, 2, 5), across the x faces.
TEST(PeriodicFloodFill, PoreReachingAnEndOnlyThroughTheWrapIsOpen) {
  SolidMask m = solidBlock(8, 6, 10);
  for (int k = 0; k <= 5; ++k) pore(m, 0, 2, k);
  for (int k = 5; k <= 9; ++k) pore(m, 7, 1, k);
  pore(m, 7, 3, 6);
  const g::FloodFill walls = g::floodFill(m, 3, 2);
  EXPECT_FALSE(walls.spans);
  EXPECT_FALSE(walls.open(m.index(7, 3, 6)));
  EXPECT_EQ(walls.closed_components, 1u);
  const g::FloodFill y_only = g::floodFill(m, 3, 2, 1.0, {false, true, false});
  EXPECT_FALSE(y_only.spans);
  EXPECT_FALSE(y_only.open(m.index(7, 3, 6)));
  const g::FloodFill wrapped = g::floodFill(m, 3, 2, 1.0, kX);
  EXPECT_TRUE(wrapped.spans);
  EXPECT_TRUE(wrapped.open(m.index(7, 3, 6)));
  EXPECT_EQ(wrapped.reach[m.index(7, 3, 6)], g::FloodFill::kFromInlet | g::FloodFill::kFromOutlet);
  EXPECT_EQ(wrapped.closed_sites, 0u);
  EXPECT_EQ(wrapped.closed_components, 0u);
  // A closed piece that only the wrap holds together is one piece.
  SolidMask c = solidBlock(8, 6, 10);
  pore(c, 0, 3, 5);
  pore(c, 7, 3, 5);
  EXPECT_EQ(g::floodFill(c, 3, 2).closed_components, 2u);
  EXPECT_EQ(g::floodFill(c, 3, 2, 1.0, kX).closed_components, 1u);
}

TEST(PeriodicFloodFill, TwoDimensionalWrapAndTheGradientAxisNeverWraps) {
  SolidMask m = solidBlock(6, 8, 1);
  for (int j = 0; j <= 3; ++j) pore(m, 0, j, 0);  // from the inlet
  for (int j = 4; j <= 7; ++j) pore(m, 5, j, 0);  // to the outlet, diagonal to (0, 3) across x
  EXPECT_FALSE(g::floodFill(m, 2, 1).spans);
  EXPECT_TRUE(g::floodFill(m, 2, 1, 1.0, kX).spans);
  // Two dead ends, one from each end slice: the wrap along the gradient axis would join them
  // through the reservoirs, which is not a path through the column.
  SolidMask z = solidBlock(6, 6, 10);
  for (int k = 0; k <= 3; ++k) pore(z, 3, 3, k);
  for (int k = 6; k <= 9; ++k) pore(z, 3, 3, k);
  const g::FloodFill f = g::floodFill(z, 3, 2, 1.0, {true, true, true});
  EXPECT_FALSE(f.spans);
  EXPECT_EQ(f.reach[z.index(3, 3, 0)], g::FloodFill::kFromInlet);
  EXPECT_EQ(f.reach[z.index(3, 3, 9)], g::FloodFill::kFromOutlet);
  EXPECT_THROW(g::floodFill(m, 2, 1, 1.0, {false, false, true}), std::invalid_argument);
}

TEST(PeriodicEmit, ParticleSetRecordsTheAxesAndKeepsTheBoundaryLayers) {
  SolidMask m = g::makeLattice(3, {1e-3, 1.2e-3, 2e-3}, 1e-4);
  g::addSphere(m, 3, {{0.1e-3, 0.6e-3, 1e-3}, 0.35e-3}, nullptr, {true, true, true});
  const g::FloodFill f = g::floodFill(m, 3, 2, 1.0, {true, true, true});
  g::EmitSettings e;
  e.periodic = {true, true, true};
  const poresph::ParticleSet p = g::emitParticles(m, f, e);
  EXPECT_EQ(p.periodic, e.periodic);
  EXPECT_EQ(std::count(p.kind.begin(), p.kind.end(), poresph::Kind::Inlet), 10 * 12 * 3);
  EXPECT_EQ(std::count(p.kind.begin(), p.kind.end(), poresph::Kind::Outlet), 10 * 12 * 3);
  EXPECT_EQ(g::makeMedium(m, f, e).particles.periodic, e.periodic);
  e.periodic = kNone;
  EXPECT_EQ(g::emitParticles(m, f, e).periodic, kNone);
  SolidMask flat = g::makeLattice(2, {1e-3, 1e-3, 0}, 1e-4);
  g::EmitSettings e2;
  e2.dim = 2;
  e2.axis = 1;
  e2.periodic = {true, false, true};
  EXPECT_THROW(g::emitParticles(flat, g::floodFill(flat, 2, 1), e2), std::invalid_argument);
}
