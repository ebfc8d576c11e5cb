// Lattice sizing, exact centre-inside voxelisation, the resolution check, and the in-line arrays
// (the paper's 2-D case: 9,344 fluid sites, n = 0.649).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "poresph/geom/inline_array.hpp"
#include "poresph/geom/plate_medium.hpp"
#include "poresph/geom/voxelise.hpp"

namespace g = poresph::geom;
constexpr double kPi = 3.14159265358979323846;

TEST(Lattice, SitesAreRoundedLengthOverDx) {
  const poresph::SolidMask m = g::makeLattice(3, {12e-3, 12e-3, 17.5e-3}, 0.2e-3);
  EXPECT_EQ(m.dims[0], 60);
  EXPECT_EQ(m.dims[1], 60);
  EXPECT_EQ(m.dims[2], 88);  // 87.5 rounds up: the column is 17.6 mm
  EXPECT_EQ(m.solid.size(), 60u * 60u * 88u);
  const poresph::SolidMask m2 = g::makeLattice(2, {12e-3, 12e-3, 0}, 0.1e-3);
  EXPECT_EQ(m2.dims[0], 120);
  EXPECT_EQ(m2.dims[2], 1);
  EXPECT_THROW(g::makeLattice(3, {12e-3, 0, 1e-3}, 0.2e-3), std::invalid_argument);
  EXPECT_THROW(g::makeLattice(3, {1e-3, 1e-3, 1e-3}, 0.0), std::invalid_argument);
  EXPECT_THROW(g::makeLattice(4, {1e-3, 1e-3, 1e-3}, 1e-4), std::invalid_argument);
}

TEST(Voxelise, AxisAlignedCuboidCoversExactlyTheSitesWhoseCentresItHolds) {
  poresph::SolidMask m = g::makeLattice(3, {2e-3, 2e-3, 2e-3}, 0.1e-3);  // 20^3
  g::Cuboid c;
  c.centre = {1.0e-3, 1.0e-3, 1.0e-3};  // a site boundary: centres at +-0.05, 0.15, ...
  c.half = {0.3e-3, 0.2e-3, 0.1e-3};    // 6 x 4 x 2 site centres inside
  EXPECT_EQ(g::addCuboid(m, c), 48u);
  EXPECT_EQ(g::solidCount(m), 48u);
  EXPECT_EQ(g::addCuboid(m, c), 0u);  // already solid: nothing new
  EXPECT_TRUE(m.solid[m.index(7, 8, 9)]);
  EXPECT_FALSE(m.solid[m.index(6, 8, 9)]);
}

TEST(Voxelise, ChangedSitesAllowUndo) {
  poresph::SolidMask m = g::makeLattice(3, {3e-3, 3e-3, 3e-3}, 0.1e-3);
  g::addSphere(m, 3, {{1.5e-3, 1.5e-3, 1.5e-3}, 0.6e-3});
  const auto before = m.solid;
  std::vector<std::size_t> changed;
  const g::Cuboid c = g::orientedPlate({1.5e-3, 1.5e-3, 1.5e-3}, 2.5e-3, 2e-3, 0.5e-3, 30, 20, 70);
  const std::size_t added = g::addCuboid(m, c, &changed);
  ASSERT_EQ(changed.size(), added);
  ASSERT_GT(added, 0u);
  for (auto i : changed) m.solid[i] = 0;
  EXPECT_EQ(m.solid, before);
}

TEST(Voxelise, SphereAndOrientedCuboidVolumesMatchTheAnalytic) {
  // Voxel volume of a body equals its volume up to a surface term that shrinks with dx.
  const double r = 1.0e-3;
  for (double dx : {0.1e-3, 0.05e-3, 0.025e-3}) {
    poresph::SolidMask m = g::makeLattice(3, {3e-3, 3e-3, 3e-3}, dx);
    g::addSphere(m, 3, {{1.5e-3 + 0.3 * dx, 1.5e-3 + 0.1 * dx, 1.5e-3}, r});
    const double v = g::solidCount(m) * dx * dx * dx, exact = 4.0 / 3.0 * kPi * r * r * r;
    const double err = std::abs(v / exact - 1.0);
    EXPECT_LT(err, dx < 0.03e-3 ? 0.002 : 0.01) << dx;
  }
  poresph::SolidMask m = g::makeLattice(3, {4e-3, 4e-3, 4e-3}, 0.025e-3);
  const g::Cuboid c = g::orientedPlate({2e-3, 2e-3, 2e-3}, 3e-3, 2e-3, 0.6e-3, 37, 11, 53);
  const std::size_t n = g::addCuboid(m, c);
  EXPECT_NEAR(n * std::pow(0.025e-3, 3) / (3e-3 * 2e-3 * 0.6e-3), 1.0, 0.01);
}

TEST(Voxelise, DenseSphereColumnPorosityIsWithinHalfAPercentOfExact) {
  // Spheres of diameter 2.0-2.5 mm on an FCC lattice of nearest-neighbour distance 2.5 mm (no
  // overlaps), kept only when wholly inside the paper-size column, so the exact solid volume is the
  // sum of the sphere volumes; voxelised at the default dx = 0.2 mm.
  const double L[3] = {12e-3, 12e-3, 17.6e-3}, a = 2.5e-3 * std::sqrt(2.0);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::vector<g::Sphere> spheres;
  double solid = 0.0;
  for (int k = -1; k < 8; ++k)
    for (int j = -1; j < 5; ++j)
      for (int i = -1; i < 5; ++i)
        for (const auto& b : basis) {
          g::Sphere s;
          // Radii spread over [1.0, 1.25] mm by the golden-ratio sequence (deterministic, uniform).
          const double u = std::fmod(0.618033988749895 * double(spheres.size() + 7 * (i + 9 * j + 81 * k)), 1.0);
          s.radius = 1.0e-3 + 0.25e-3 * std::abs(u);
          s.centre = {(i + b[0]) * a + 0.3e-3, (j + b[1]) * a + 0.3e-3, (k + b[2]) * a + 0.3e-3};
          bool inside = true;
          for (int e = 0; e < 3; ++e) inside = inside && s.centre[e] - s.radius >= 0 && s.centre[e] + s.radius <= L[e];
          if (!inside) continue;
          spheres.push_back(s);
          solid += 4.0 / 3.0 * kPi * s.radius * s.radius * s.radius;
        }
  ASSERT_GT(spheres.size(), 100u);
  poresph::SolidMask m = g::makeLattice(3, {L[0], L[1], L[2]}, 0.2e-3);
  g::addSpheres(m, 3, spheres);
  EXPECT_NEAR(g::porosity(m), 1.0 - solid / (L[0] * L[1] * L[2]), 0.005);
}

TEST(Voxelise, BodiesAreClippedAtTheColumnFaces) {
  poresph::SolidMask m = g::makeLattice(3, {2e-3, 2e-3, 2e-3}, 0.05e-3);
  g::addSphere(m, 3, {{0.0, 1e-3, 1e-3}, 0.5e-3});  // centred on the x = 0 face: half inside
  const double v = g::solidCount(m) * std::pow(0.05e-3, 3);
  EXPECT_NEAR(v / (2.0 / 3.0 * kPi * std::pow(0.5e-3, 3)), 1.0, 0.03);
  g::addSphere(m, 3, {{-5e-3, 1e-3, 1e-3}, 0.5e-3});  // entirely outside: nothing
  EXPECT_NEAR(g::solidCount(m) * std::pow(0.05e-3, 3), v, 1e-18);
}

TEST(Voxelise, ResolutionCheckWarnsUnderTwoDxAndRefusesUnderOne) {
  EXPECT_TRUE(g::checkResolution(0.4e-3, 0.2e-3, "plate thickness").empty());  // exactly 2 dx
  EXPECT_TRUE(g::checkResolution(0.4 * 1e-3, 0.2 * 1e-3, "plate thickness").empty());  // as parseLength gives
  EXPECT_FALSE(g::checkResolution(0.39e-3, 0.2e-3, "plate thickness").empty());
  EXPECT_NO_THROW(g::checkResolution(0.2e-3, 0.2e-3, "plate thickness"));
  EXPECT_THROW(g::checkResolution(0.19e-3, 0.2e-3, "plate thickness"), std::invalid_argument);
}

TEST(InlineArray, PaperTwoDimensionalCaseGives9344FluidSites) {
  const g::InlineSettings s;  // defaults: 12 mm square, r = 1 mm, pitch 3 mm
  const auto circles = g::inlineArray(s);
  ASSERT_EQ(circles.size(), 16u);
  poresph::SolidMask m = g::makeLattice(2, s.size, 0.1e-3);
  ASSERT_EQ(m.sites(), 14400u);
  g::addSpheres(m, 2, circles);
  EXPECT_EQ(m.sites() - g::solidCount(m), 9344u);
  EXPECT_NEAR(g::porosity(m), 0.649, 0.0005);
  // Each circle is the same 316 sites: the layout is symmetric about every cell centre.
  poresph::SolidMask one = g::makeLattice(2, s.size, 0.1e-3);
  g::addSphere(one, 2, circles[5]);
  EXPECT_EQ(g::solidCount(one), 316u);
}

TEST(InlineArray, RadiusForPorosityInvertsTheContinuumPorosity) {
  for (int dim : {2, 3})
    for (double n : {0.5, 0.7, 0.95}) {
      const double r = g::inlineRadiusForPorosity(dim, 3e-3, n);
      EXPECT_NEAR(g::inlinePorosity(dim, r, 3e-3), n, 1e-12);
    }
  EXPECT_NEAR(g::inlineRadiusForPorosity(2, 3e-3, 1.0 - kPi / 9.0), 1e-3, 1e-15);
  EXPECT_THROW(g::inlineRadiusForPorosity(2, 3e-3, 0.2), std::invalid_argument);  // circles would overlap
  EXPECT_THROW(g::inlineRadiusForPorosity(3, 3e-3, 0.45), std::invalid_argument);
  EXPECT_THROW(g::inlineRadiusForPorosity(3, 3e-3, 1.0), std::invalid_argument);
}

TEST(InlineArray, SimpleCubicSpheresApproachTheContinuumPorosity) {
  g::InlineSettings s;
  s.dim = 3;
  s.size = {6e-3, 6e-3, 6e-3};
  s.radius = 1.2e-3;
  const auto spheres = g::inlineArray(s);
  EXPECT_EQ(spheres.size(), 8u);
  poresph::SolidMask m = g::makeLattice(3, s.size, 0.05e-3);
  g::addSpheres(m, 3, spheres);
  EXPECT_NEAR(g::porosity(m), g::inlinePorosity(3, s.radius, s.pitch), 0.003);
}
