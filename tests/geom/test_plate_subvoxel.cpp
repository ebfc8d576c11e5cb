// Sub-voxel geometry of plates (geom/cuboid_union_volume.hpp, subvoxel.hpp): the union volume in
// a box against closed forms and against CGAL's exact-kernel halfspace intersection, cut cells
// that sum to the exact solid, and pair apertures that are the fluid fraction of their box.
#include <gtest/gtest.h>

#include <CGAL/Convex_hull_3/dual/halfspace_intersection_3.h>
#include <CGAL/Convex_hull_3/dual/halfspace_intersection_interior_point_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <random>
#include <vector>

#include "poresph/geom/cuboid_union_volume.hpp"
#include "poresph/geom/emit_particles.hpp"
#include "poresph/geom/flood_fill.hpp"
#include "poresph/geom/plate_medium.hpp"
#include "poresph/geom/subvoxel.hpp"
#include "poresph/geom/voxelise.hpp"
#include "poresph/pair_aperture.hpp"

namespace g = poresph::geom;
using poresph::Vec3;

namespace {

g::Cuboid plate(const Vec3& centre, const Vec3& half, double angle, double azimuth = 0.0, double spin = 0.0) {
  return g::orientedPlate(centre, 2 * half[0], 2 * half[1], 2 * half[2], angle, azimuth, spin);
}

double unionVolume(const std::vector<g::Cuboid>& cs, const Vec3& lo, const Vec3& hi) {
  std::vector<const g::Cuboid*> ptr;
  for (const auto& c : cs) ptr.push_back(&c);
  return g::cuboidUnionBoxVolume(ptr, lo, hi);
}

/// The exact volume of box [lo, hi] intersected with every cuboid of `cs` (CGAL, exact
/// constructions): the halfspace intersection's polyhedron, triangulated, measured.
double exactIntersection(const std::vector<const g::Cuboid*>& cs, const Vec3& lo, const Vec3& hi) {
  using K = CGAL::Exact_predicates_exact_constructions_kernel;
  std::vector<K::Plane_3> planes;  // the inside is each plane's negative side
  for (int a = 0; a < 3; ++a) {
    Vec3 n{0, 0, 0};
    n[a] = 1;
    planes.emplace_back(n[0], n[1], n[2], -hi[a]);
    planes.emplace_back(-n[0], -n[1], -n[2], lo[a]);
  }
  for (const g::Cuboid* c : cs)
    for (int a = 0; a < 3; ++a) {
      const Vec3& n = c->axis[a];
      const K::FT m = K::FT(n[0]) * c->centre[0] + K::FT(n[1]) * c->centre[1] + K::FT(n[2]) * c->centre[2];
      planes.emplace_back(n[0], n[1], n[2], -(m + c->half[a]));
      planes.emplace_back(-n[0], -n[1], -n[2], m - c->half[a]);
    }
  const auto inside = CGAL::halfspace_intersection_interior_point_3(planes.begin(), planes.end());
  if (!inside) return 0.0;
  CGAL::Surface_mesh<K::Point_3> mesh;
  CGAL::halfspace_intersection_3(planes.begin(), planes.end(), mesh, *inside);
  CGAL::Polygon_mesh_processing::triangulate_faces(mesh);
  return CGAL::to_double(CGAL::Polygon_mesh_processing::volume(mesh));
}

}  // namespace

TEST(CuboidUnionVolume, BoxAlignedPlateIsTheProductOfTheOverlaps) {
  const g::Cuboid c = plate({0.3, 0.55, 0.9}, {0.5, 0.2, 0.35}, 90.0);  // horizontal: axes x, y, z
  // overlaps of [-0.2, 0.8] x [0.35, 0.75] x [0.55, 1.25] with the box [0, 1] x [0, 0.5] x [0.5, 1]
  EXPECT_NEAR(unionVolume({c}, {0, 0, 0.5}, {1, 0.5, 1}), 0.8 * 0.15 * 0.45, 1e-15);
  // five faces of the plate on faces of the box: z in [0, 0.5]
  const g::Cuboid flush = plate({0.5, 0.5, 0.25}, {0.5, 0.5, 0.25}, 90.0);
  EXPECT_NEAR(unionVolume({flush}, {0, 0, 0}, {1, 1, 1}), 0.5, 1e-15);
}

TEST(CuboidUnionVolume, TiltedPlateClipsTheCubeAtTheClosedForm) {
  // A plate at 45 deg through the cube centre, wide in x and along its dip: in the y-z square
  // the band |y + z - 1| <= delta, delta = t / sqrt 2, of area 1 - (1 - delta)^2.
  for (double t : {0.1, 0.4, 0.9}) {
    const g::Cuboid c = plate({0.5, 0.5, 0.5}, {5, 5, 0.5 * t}, 45.0);
    const double delta = t / std::sqrt(2.0);
    EXPECT_NEAR(unionVolume({c}, {0, 0, 0}, {1, 1, 1}), 1.0 - (1.0 - delta) * (1.0 - delta), 1e-14) << "t " << t;
  }
}

TEST(CuboidUnionVolume, CrossedPlatesCountTheirOverlapOnce) {
  // Plates at +45 and -45 deg (strike x, normals (0, -1, 1) and (0, 1, 1) / sqrt 2) through the
  // centre: the union of two bands, each 1 - (1 - delta)^2, their diamond overlap 2 delta^2.
  const double t = 0.3, delta = t / std::sqrt(2.0);
  const g::Cuboid a = plate({0.5, 0.5, 0.5}, {5, 5, 0.5 * t}, 45.0);
  const g::Cuboid b = plate({0.5, 0.5, 0.5}, {5, 5, 0.5 * t}, 45.0, 180.0);
  const double band = 1.0 - (1.0 - delta) * (1.0 - delta);
  EXPECT_NEAR(unionVolume({a, b}, {0, 0, 0}, {1, 1, 1}), 2.0 * band - 2.0 * delta * delta, 1e-14);
  EXPECT_NEAR(unionVolume({a, a}, {0, 0, 0}, {1, 1, 1}), band, 1e-14);  // a plate twice is one plate
}

TEST(CuboidUnionVolume, PlateContainingOrMissingTheBox) {
  const g::Cuboid c = plate({0, 0, 0}, {3, 2, 1}, 30.0, 20.0, 10.0);
  EXPECT_DOUBLE_EQ(unionVolume({c}, {-0.1, -0.2, -0.1}, {0.1, 0.1, 0.2}), 0.2 * 0.3 * 0.3);
  EXPECT_EQ(unionVolume({c}, {5, 5, 5}, {6, 6, 6}), 0.0);
  // A small box just beyond the plate's face, inside its bounding box: the plate's normal separates.
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  for (int e = 0; e < 3; ++e) lo[e] = c.centre[e] + 1.02 * c.axis[2][e] - 0.01, hi[e] = lo[e] + 0.02;
  EXPECT_FALSE(g::cuboidMayTouchBox(c, lo, hi));
  EXPECT_EQ(unionVolume({c}, lo, hi), 0.0);
  EXPECT_EQ(unionVolume({}, {0, 0, 0}, {1, 1, 1}), 0.0);
}

TEST(CuboidUnionVolume, AgreesWithCgalExactIntersections) {
  // Random plates of random orientation and size around the unit box, 1 to 3 at a time: the
  // union by inclusion-exclusion over CGAL's exact intersections of every subset.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 150; ++trial) {
    const int k = 1 + trial % 3;
    std::vector<g::Cuboid> cs;
    for (int i = 0; i < k; ++i)
      cs.push_back(plate({-0.2 + 1.4 * u(rng), -0.2 + 1.4 * u(rng), -0.2 + 1.4 * u(rng)},
                         {0.2 + 0.8 * u(rng), 0.2 + 0.6 * u(rng), 0.05 + 0.3 * u(rng)}, 90.0 * u(rng), 360.0 * u(rng),
                         180.0 * u(rng)));
    const Vec3 lo{0, 0, 0}, hi{1, 0.8, 0.6};
    double exact = 0.0;
    for (int subset = 1; subset < (1 << k); ++subset) {
      std::vector<const g::Cuboid*> in;
      for (int i = 0; i < k; ++i)
        if (subset >> i & 1) in.push_back(&cs[std::size_t(i)]);
      exact += (in.size() % 2 ? 1.0 : -1.0) * exactIntersection(in, lo, hi);
    }
    const double got = unionVolume(cs, lo, hi);
    worst = std::max(worst, std::abs(got - exact));
    ASSERT_NEAR(got, exact, 1e-12) << "trial " << trial << " with " << k << " plates";
  }
  std::printf("largest difference from CGAL's exact volumes: %.2e (box volume 0.48)\n", worst);
}

TEST(PlateSubvoxel, CutCellsSumToTheExactSolid) {
  // Three disjoint tilted plates inside the column, and two copies of one plate shifted along its
  // length (overlap (2 h0 - s) 2 h1 2 h2): the cells' solid adds up to the union's volume.
  poresph::SolidMask m = g::makeLattice(3, {4e-3, 4e-3, 6e-3}, 2e-4);
  // (circumradii 0.66 mm: inside the column and apart)
  const std::vector<g::Cuboid> disjoint{plate({1.2e-3, 1.2e-3, 1.3e-3}, {0.5e-3, 0.4e-3, 0.15e-3}, 30.0, 10.0, 40.0),
                                        plate({2.8e-3, 2.8e-3, 3.0e-3}, {0.5e-3, 0.4e-3, 0.15e-3}, 75.0, 200.0, 5.0),
                                        plate({2.0e-3, 2.0e-3, 4.7e-3}, {0.5e-3, 0.4e-3, 0.15e-3}, 0.0, 33.0, 120.0)};
  double exact = 0.0;
  for (const auto& c : disjoint) exact += 8.0 * c.half[0] * c.half[1] * c.half[2];
  auto solid = [&](const std::vector<g::Cuboid>& cs) {
    double s = 0.0;
    for (double f : g::cellFluidFractions(m, cs)) s += 1.0 - f;
    return s * std::pow(m.dx, 3);
  };
  EXPECT_NEAR(solid(disjoint), exact, 1e-12 * exact);
  g::Cuboid a = plate({2.0e-3, 2.0e-3, 3.0e-3}, {1.0e-3, 0.6e-3, 0.3e-3}, 45.0, 15.0, 25.0), b = a;
  const double shift = 0.7e-3;
  for (int e = 0; e < 3; ++e) b.centre[e] += shift * a.axis[0][e];
  const double v = 8.0 * a.half[0] * a.half[1] * a.half[2];
  const double overlap = (2.0 * a.half[0] - shift) * 4.0 * a.half[1] * a.half[2];
  EXPECT_NEAR(solid({a, b}), 2.0 * v - overlap, 1e-12 * v);
}

TEST(PlateSubvoxel, ApertureIsTheFluidFractionOfThePairBox) {
  poresph::SolidMask mask = g::makeLattice(3, {3e-3, 3e-3, 4e-3}, 2e-4);
  const std::vector<g::Cuboid> plates{plate({1.5e-3, 1.4e-3, 0.1e-3}, {2e-3, 0.5e-3, 0.25e-3}, 60.0, 20.0, 10.0),
                                      plate({1.6e-3, 1.5e-3, 2.0e-3}, {1e-3, 0.8e-3, 0.3e-3}, 35.0, 110.0, 70.0),
                                      plate({1.2e-3, 1.7e-3, 2.3e-3}, {1e-3, 0.8e-3, 0.3e-3}, 80.0, 300.0, 0.0)};
  for (const auto& c : plates) g::addCuboid(mask, c);
  const std::vector<double> phi = g::cellFluidFractions(mask, plates);
  const poresph::SolidMask sites = g::cutCellMask(mask, phi);
  g::EmitSettings e;
  poresph::Medium med = g::makeMedium(sites, g::floodFill(sites, 3, 2), e);
  poresph::ParticleSet& p = med.particles;
  g::applySubvoxel(p, mask, phi, plates);
  ASSERT_EQ(p.aperture.size(), p.size() * 13);
  const double dx = mask.dx, cell = dx * dx * dx, L = mask.dims[2] * dx;
  std::size_t checked = 0, cut = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::array<int, 3> s{0, 0, 0};
    for (int a = 0; a < 3; ++a) s[a] = int(std::floor(p.position[i][a] / dx));
    if (p.kind[i] == poresph::Kind::Fluid) EXPECT_NEAR(p.volume[i], phi[mask.index(s[0], s[1], s[2])] * cell, 1e-12 * cell);
    if (s[2] < -1 || s[2] >= mask.dims[2]) continue;
    for (int slot = 0; slot < 13; ++slot) {
      const std::array<int, 3> o = poresph::apertureOffset(3, slot);
      const std::array<int, 3> t{s[0] + o[0], s[1] + o[1], s[2] + o[2]};
      if (t[0] < 0 || t[1] < 0 || t[0] >= mask.dims[0] || t[1] >= mask.dims[1] || t[2] < -1 || t[2] > mask.dims[2]) continue;
      const bool t_particle = t[2] < 0 || t[2] >= mask.dims[2] || !sites.solid[mask.index(t[0], t[1], t[2])];
      const bool s_particle = s[2] < 0 || !sites.solid[mask.index(s[0], s[1], s[2])];
      if (!t_particle || !s_particle) continue;
      Vec3 lo{0, 0, 0}, hi{0, 0, 0};
      for (int a = 0; a < 3; ++a) {
        lo[a] = (o[a] == 0 ? s[a] : std::min(s[a], t[a]) + 0.5) * dx;
        hi[a] = lo[a] + dx;
      }
      lo[2] = std::max(lo[2], 0.0);
      hi[2] = std::min(hi[2], L);
      const double expected = lo[2] < hi[2] ? 1.0 - unionVolume(plates, lo, hi) / cell : 1.0;
      EXPECT_NEAR(p.aperture[i * 13 + std::size_t(slot)], expected, 1e-6) << "particle " << i << " slot " << slot;
      ++checked;
      cut += expected < 1.0 - 1e-6;
    }
  }
  EXPECT_GT(cut, 5000u);  // the plates cross many pair boxes, the inlet layer's among them
}
