// Sub-voxel geometry (geom/subvoxel.hpp, cut_cell.hpp): cut volumes that sum to the exact body,
// and the exact references the treatment is for: the 2-D in-line circle array against Perrins,
// McKenzie & McPhedran (1979) at dx = 0.1 mm, simple cubic spheres at radius / dx = 5 against the
// converged cell value (docs/RESULTS.md section 5.2); periodic media: cut cells and apertures
// that follow the geometry across the faces (translation invariance) and the tensor of the cell.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <type_traits>

#include "poresph/geom/cut_cell.hpp"
#include "poresph/geom/emit_particles.hpp"
#include "poresph/geom/flood_fill.hpp"
#include "poresph/geom/inline_array.hpp"
#include "poresph/geom/subvoxel.hpp"
#include "poresph/geom/voxelise.hpp"
#include "poresph/pair_aperture.hpp"
#include "poresph/steady.hpp"
#include "poresph/tensor.hpp"

namespace g = poresph::geom;

namespace {
constexpr double kPi = 3.14159265358979323846;

double solidVolume(const poresph::SolidMask& m, int dim, const std::vector<double>& phi) {
  double s = 0.0;
  for (double f : phi) s += 1.0 - f;
  return s * std::pow(m.dx, dim);
}

/// The in-line array as mkmedium makes it, sub-voxel (or staircase); the mask and fractions too.
struct InlineMedium {
  poresph::SolidMask mask;
  std::vector<double> phi;
  poresph::Medium medium;
};
InlineMedium inlineMedium(int dim, double n, double pitch, double dx, const poresph::Vec3& size, bool subvoxel) {
  g::InlineSettings s;
  s.dim = dim;
  s.size = size;
  s.pitch = pitch;
  s.radius = g::inlineRadiusForPorosity(dim, pitch, n);
  InlineMedium out;
  out.mask = g::makeLattice(dim, size, dx);
  const auto bodies = g::inlineArray(s);
  g::addSpheres(out.mask, dim, bodies);
  out.phi = g::cellFluidFractions(out.mask, dim, bodies);
  const poresph::SolidMask sites = subvoxel ? g::cutCellMask(out.mask, out.phi) : out.mask;
  g::EmitSettings e;
  e.dim = dim;
  e.axis = dim - 1;
  out.medium = g::makeMedium(sites, g::floodFill(sites, dim, dim - 1), e);
  if (subvoxel) g::applySubvoxel(out.medium.particles, out.mask, out.phi, bodies);
  return out;
}

/// The in-line array's steady tau between walls.
double inlineTau(int dim, double n, double pitch, double dx, const poresph::Vec3& size, bool subvoxel,
                 poresph::SteadyResult* out = nullptr) {
  poresph::SteadySettings st;
  st.threads = 1;
  const poresph::SteadyResult r =
      poresph::solveSteady(inlineMedium(dim, n, pitch, dx, size, subvoxel).medium.particles, st);
  if (out) *out = r;
  return r.tau;
}
}  // namespace

TEST(CutCell, CircleAndSphereCutsSumToTheExactBody) {
  // Off-lattice centres and radii: every kind of cut (edges, corners, chords) occurs.
  poresph::SolidMask m2 = g::makeLattice(2, {2e-3, 2e-3, 0}, 1e-4);
  const g::Sphere c{{1.0137e-3, 0.9721e-3, 0}, 0.6543e-3};
  const std::vector<double> phi2 = g::cellFluidFractions(m2, 2, {c});
  EXPECT_NEAR(solidVolume(m2, 2, phi2) / (kPi * c.radius * c.radius), 1.0, 1e-12);

  poresph::SolidMask m3 = g::makeLattice(3, {2e-3, 2e-3, 2e-3}, 1e-4);
  const g::Sphere s{{1.0137e-3, 0.9721e-3, 1.0411e-3}, 0.6543e-3};
  const std::vector<double> phi3 = g::cellFluidFractions(m3, 3, {s});
  EXPECT_NEAR(solidVolume(m3, 3, phi3) / (4.0 / 3.0 * kPi * std::pow(s.radius, 3)), 1.0, 1e-11);

  // Clipped at a face: a sphere centred on the face z = 0 leaves half its volume in the column.
  const g::Sphere h{{1.0137e-3, 0.9721e-3, 0.0}, 0.6543e-3};
  const std::vector<double> phih = g::cellFluidFractions(m3, 3, {h});
  EXPECT_NEAR(solidVolume(m3, 3, phih) / (2.0 / 3.0 * kPi * std::pow(h.radius, 3)), 1.0, 1e-11);
  for (double f : phih) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
  }
}

TEST(InlineArray, SquareArrayReferenceIsPerrinsMcKenzieMcPhedran) {
  EXPECT_DOUBLE_EQ(g::squareArrayTortuosity(1.0), 1.0);
  EXPECT_NEAR(g::squareArrayTortuosity(1.0 - kPi / 9.0), 1.353975, 1e-6);  // the paper's case (RESULTS.md 5.1: 1.3540)
  // Dilute limit: Maxwell's 2 - n to first order in f.
  EXPECT_NEAR(g::squareArrayTortuosity(0.999), 2.0 - 0.999, 1e-6);
}

TEST(CutCell, SingleBoxVolumesHaveTheirClosedForms) {
  EXPECT_NEAR(g::circleBoxArea({0, 0, 0}, 1.0, {0, 0, 0}, {2, 2, 0}), kPi / 4, 1e-15);
  EXPECT_NEAR(g::sphereBoxVolume({0, 0, 0}, 1.0, {0, 0, 0}, {1, 1, 1}), kPi / 6, 1e-14);
  // A cap: the sphere above z = 0.5, volume pi h^2 (3r - h) / 3 with h = 0.5.
  EXPECT_NEAR(g::sphereBoxVolume({0, 0, 0}, 1.0, {-2, -2, 0.5}, {2, 2, 2}), kPi * 0.25 * 2.5 / 3.0, 1e-14);
  EXPECT_EQ(g::circleBoxArea({0, 0, 0}, 1.0, {1.5, 0, 0}, {2, 1, 0}), 0.0);
}

TEST(Subvoxel, ApertureOfAPairInsideTheFluidIsOneAndInsideASolidIsZero) {
  poresph::SolidMask mask = g::makeLattice(2, {2e-3, 2e-3, 0}, 1e-4);
  const std::vector<g::Sphere> body{{{1e-3, 1e-3, 0}, 0.55e-3}};
  g::addSpheres(mask, 2, body);
  const std::vector<double> phi = g::cellFluidFractions(mask, 2, body);
  const poresph::SolidMask sites = g::cutCellMask(mask, phi);
  g::EmitSettings e;
  e.dim = 2;
  e.axis = 1;
  e.keep_closed = true;
  poresph::Medium m = g::makeMedium(sites, g::floodFill(sites, 2, 1), e);
  g::applySubvoxel(m.particles, mask, phi, body);
  ASSERT_EQ(m.particles.aperture.size(), m.particles.size() * 4u);
  double vmin = 1.0;
  for (std::size_t i = 0; i < m.particles.size(); ++i) {
    const auto& x = m.particles.position[i];
    const double r = std::hypot(x[0] - 1e-3, x[1] - 1e-3);
    for (int slot = 0; slot < 4; ++slot) {
      const float c = m.particles.aperture[i * 4 + std::size_t(slot)];
      if (r > 0.55e-3 + 3e-4) EXPECT_EQ(c, 1.0f);  // the pair's box is clear of the circle
      EXPECT_GE(c, 0.0f);
      EXPECT_LE(c, 1.0f);
    }
    if (m.particles.kind[i] == poresph::Kind::Fluid) vmin = std::min(vmin, m.particles.volume[i] / 1e-8);
  }
  EXPECT_GE(vmin, g::kSubvoxelFloor);
  EXPECT_LT(vmin, 0.2);  // cut cells are there
}

// The targets: within 1 % of PMM at n = 0.649 (the paper's r = 1 mm) and 2 % at n = 0.45,
// dx = 0.1 mm, 4 x 4 circles on the 3 mm pitch between walls.
TEST(Subvoxel, CircleArrayMeetsTheExactReferenceAtThePapersResolution) {
  for (const auto& [n, tolerance] : {std::pair{1.0 - kPi / 9.0, 0.01}, std::pair{0.45, 0.02}}) {
    poresph::SteadyResult r;
    const double tau = inlineTau(2, n, 3e-3, 1e-4, {12e-3, 12e-3, 0}, true, &r);
    const double stair = inlineTau(2, n, 3e-3, 1e-4, {12e-3, 12e-3, 0}, false);
    const double ref = g::squareArrayTortuosity(n);
    std::printf("n = %.4f: sub-voxel tau_ss %.5f (%+.2f %% vs PMM %.5f, %d CG iterations), staircase %.5f (%+.2f %%)\n",
                n, tau, 100 * (tau / ref - 1), ref, r.iterations, stair, 100 * (stair / ref - 1));
    EXPECT_NEAR(r.porosity_open, n, 1e-6);  // the exact area fraction, not the voxel count
    EXPECT_NEAR(tau / ref, 1.0, tolerance);
    EXPECT_GT(stair / ref - 1.0, 2 * std::abs(tau / ref - 1.0));  // the staircase is the worse
  }
}

// Simple cubic spheres, n = 0.697 (radius 5 dx on a 12 dx pitch), 2 x 2 x 4 cells between walls,
// against tau = 1.1579: the periodic cell problem of the same treatment converged at radius / dx =
// 10, 20, 40 (1.15727, 1.15786, 1.15785; examples/helpers/subvoxel_cell, RESULTS.md 5.2).
TEST(Subvoxel, SimpleCubicSpheresAtFiveSpacingsPerRadius) {
  const double n = 1.0 - 4.0 / 3.0 * kPi * std::pow(5.0 / 12.0, 3);
  poresph::SteadyResult r;
  const double tau = inlineTau(3, n, 12e-4, 1e-4, {24e-4, 24e-4, 48e-4}, true, &r);
  std::printf("n = %.4f, r/dx = 5: sub-voxel tau_ss %.5f (%+.2f %% vs 1.1579), %d CG iterations\n", n, tau,
              100 * (tau / 1.1579 - 1), r.iterations);
  EXPECT_NEAR(tau / 1.1579, 1.0, 0.02);
}

namespace {
/// A sub-voxel medium of `bodies` (spheres or plates) periodic along `periodic`, every pore kept.
template <class Bodies>
poresph::Medium periodicSubvoxel(const poresph::Vec3& size, double dx, const Bodies& bodies,
                                 const g::PeriodicAxes& periodic) {
  poresph::SolidMask mask = g::makeLattice(3, size, dx);
  std::vector<double> phi;
  if constexpr (std::is_same_v<Bodies, std::vector<g::Cuboid>>) {
    for (const g::Cuboid& c : bodies) g::addCuboid(mask, c, nullptr, periodic);
    phi = g::cellFluidFractions(mask, bodies, periodic);
  } else {
    g::addSpheres(mask, 3, bodies, periodic);
    phi = g::cellFluidFractions(mask, 3, bodies, periodic);
  }
  const poresph::SolidMask sites = g::cutCellMask(mask, phi);
  g::EmitSettings e;
  e.keep_closed = true;
  e.periodic = periodic;
  poresph::Medium m = g::makeMedium(sites, g::floodFill(sites, 3, 2, 1.0, periodic), e);
  if constexpr (std::is_same_v<Bodies, std::vector<g::Cuboid>>) g::applySubvoxel(m.particles, mask, phi, bodies, periodic);
  else g::applySubvoxel(m.particles, mask, phi, bodies, periodic);
  return m;
}

/// Fluid particle index by site (x, y, z) of a medium's dims.
std::vector<long> fluidBySite(const poresph::ParticleSet& p, const std::array<int, 3>& dims) {
  std::vector<long> at(std::size_t(dims[0]) * dims[1] * dims[2], -1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != poresph::Kind::Fluid) continue;
    std::array<int, 3> s{};
    for (int a = 0; a < 3; ++a) s[a] = int(std::floor((p.position[i][a] - p.lo[a]) / p.dx));
    at[std::size_t(s[0] + dims[0] * (s[1] + dims[1] * s[2]))] = long(i);
  }
  return at;
}

/// Shifting the bodies of a medium periodic along every axis by whole sites must shift its cut
/// cells and pair apertures alike, the pairs across the faces (and the end slices' pairs with the
/// boundary layers) included: else the wrap has its own geometry.
template <class Bodies>
void expectTranslationInvariant(const Bodies& bodies, const Bodies& shifted, const std::array<int, 3>& by) {
  const poresph::Vec3 size{16e-4, 14e-4, 18e-4};
  const std::array<int, 3> dims{16, 14, 18};
  const g::PeriodicAxes all{true, true, true};
  const poresph::Medium a = periodicSubvoxel(size, 1e-4, bodies, all), b = periodicSubvoxel(size, 1e-4, shifted, all);
  const std::vector<long> at_a = fluidBySite(a.particles, dims), at_b = fluidBySite(b.particles, dims);
  const int slots = poresph::apertureSlots(3);
  std::size_t compared = 0, cut = 0, across = 0;
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) {
        const long i = at_a[std::size_t(x + dims[0] * (y + dims[1] * z))];
        const int xs = (x + by[0]) % dims[0], ys = (y + by[1]) % dims[1], zs = (z + by[2]) % dims[2];
        const long j = at_b[std::size_t(xs + dims[0] * (ys + dims[1] * zs))];
        ASSERT_EQ(i < 0, j < 0) << "site " << x << " " << y << " " << z;
        if (i < 0) continue;
        EXPECT_NEAR(a.particles.volume[std::size_t(i)], b.particles.volume[std::size_t(j)], 1e-9 * 1e-12);
        const bool face = x == dims[0] - 1 || y == dims[1] - 1 || z == dims[2] - 1;
        for (int k = 0; k < slots; ++k) {
          // Only pairs of the periodic cell: the partner site (wrapped) holds a particle. (A slot
          // without a partner is never read; the end slices' partners are the boundary layers.)
          const std::array<int, 3> o = poresph::apertureOffset(3, k);
          const int px = (x + o[0] + dims[0]) % dims[0], py = (y + o[1] + dims[1]) % dims[1], pz = (z + o[2] + dims[2]) % dims[2];
          if (at_a[std::size_t(px + dims[0] * (py + dims[1] * pz))] < 0) continue;
          const float ca = a.particles.aperture[std::size_t(i) * slots + k], cb = b.particles.aperture[std::size_t(j) * slots + k];
          EXPECT_NEAR(ca, cb, 2e-6f) << "site " << x << " " << y << " " << z << " slot " << k;
          cut += ca < 0.999f;
          across += face && ca < 0.999f;
          ++compared;
        }
      }
  std::printf("%zu apertures compared, %zu cut, %zu of them on pairs across a face\n", compared, cut, across);
  EXPECT_GT(across, 20u);  // the wrap is really exercised
}
}  // namespace

TEST(Subvoxel, PeriodicSpheresCutCellsAreTranslationInvariant) {
  std::vector<g::Sphere> bodies, shifted;
  const std::array<int, 3> by{5, 3, 7};
  for (const auto& [c, r] : std::vector<std::pair<poresph::Vec3, double>>{
           {{1.0e-4, 2.0e-4, 3.0e-4}, 3.3e-4}, {{9.3e-4, 12.7e-4, 16.1e-4}, 4.1e-4}, {{15.2e-4, 6.6e-4, 9.4e-4}, 2.7e-4},
           {{5.5e-4, 8.1e-4, 0.4e-4}, 3.6e-4}, {{12.0e-4, 0.6e-4, 12.5e-4}, 2.9e-4}}) {
    bodies.push_back({c, r});
    shifted.push_back({{c[0] + by[0] * 1e-4, c[1] + by[1] * 1e-4, c[2] + by[2] * 1e-4}, r});
  }
  expectTranslationInvariant(bodies, shifted, by);
}

TEST(Subvoxel, PeriodicPlatesCutCellsAreTranslationInvariant) {
  std::vector<g::Cuboid> plates, shifted;
  const std::array<int, 3> by{9, 4, 11};
  int k = 0;
  for (const poresph::Vec3& c : {poresph::Vec3{0.5e-4, 3.0e-4, 4.0e-4}, poresph::Vec3{10.0e-4, 13.5e-4, 17.5e-4},
                                 poresph::Vec3{15.5e-4, 7.0e-4, 9.0e-4}}) {
    const double t = 0.4 + 0.5 * k++, ct = std::cos(t), st = std::sin(t);
    g::Cuboid p;
    p.centre = c;
    p.axis = {poresph::Vec3{ct, 0, -st}, poresph::Vec3{0, 1, 0}, poresph::Vec3{st, 0, ct}};  // tilted about y
    p.half = {5e-4, 3.5e-4, 1.1e-4};
    plates.push_back(p);
    p.centre = {c[0] + by[0] * 1e-4, c[1] + by[1] * 1e-4, c[2] + by[2] * 1e-4};
    shifted.push_back(p);
  }
  expectTranslationInvariant(plates, shifted, by);
}

// Simple cubic spheres as in SimpleCubicSpheresAtFiveSpacingsPerRadius, now as the periodic cell:
// the tensor of 2 x 2 x 2 cells is isotropic, within 2 % of 1.1579, and the same when the array
// is shifted by half a pitch (the cell's faces then cut through the spheres).
TEST(Subvoxel, TensorOfPeriodicSimpleCubicSpheres) {
  const double n = 1.0 - 4.0 / 3.0 * kPi * std::pow(5.0 / 12.0, 3);
  g::InlineSettings s;
  s.dim = 3;
  s.size = {24e-4, 24e-4, 24e-4};
  s.pitch = 12e-4;
  s.radius = g::inlineRadiusForPorosity(3, s.pitch, n);
  const std::vector<g::Sphere> bodies = g::inlineArray(s);
  std::vector<g::Sphere> shifted = bodies;
  for (g::Sphere& b : shifted)
    for (double& x : b.centre) x += 6e-4;
  poresph::TensorSettings ts;
  ts.threads = 1;
  std::array<double, 2> tau{};
  for (int k = 0; k < 2; ++k) {
    const poresph::Medium m = periodicSubvoxel(s.size, 1e-4, k == 0 ? bodies : shifted, {true, true, true});
    const poresph::TensorResult t = poresph::solveTensor(m.particles, ts);
    std::printf("%s: principal tau %.6f %.6f %.6f (%+.2f %% vs 1.1579), porosity %.5f, seamed %d\n",
                k == 0 ? "spheres inside the cell" : "shifted by half a pitch", t.principal_tau[0], t.principal_tau[1],
                t.principal_tau[2], 100 * (t.principal_tau[0] / 1.1579 - 1), t.porosity, int(t.seamed));
    EXPECT_FALSE(t.seamed);
    EXPECT_NEAR(t.porosity, n, 1e-9);
    EXPECT_NEAR(t.principal_tau[2], t.principal_tau[0], 1e-6 * t.principal_tau[0]);  // cubic symmetry
    EXPECT_NEAR(t.principal_tau[0] / 1.1579, 1.0, 0.02);
    tau[std::size_t(k)] = t.principal_tau[0];
  }
  EXPECT_NEAR(tau[1], tau[0], 1e-6 * tau[0]);
}

// A cut cell whose every pair is sealed (aperture 0) conducts to nothing: mkmedium's flood fill of
// the cut-cell mask cannot see that, so removeSealedCutCells takes it out, and the solver's own
// connectivity counts it closed (left in, it made the multigrid's coarsest system singular).
TEST(Subvoxel, SealedCutCellsAreClosedPores) {
  InlineMedium im = inlineMedium(2, 1.0 - kPi / 9.0, 3e-3, 2e-4, {12e-3, 12e-3, 0}, true);
  const poresph::SolidMask& mask = im.mask;
  const std::vector<double>& phi = im.phi;
  poresph::Medium& m = im.medium;
  poresph::ParticleSet& p = m.particles;
  EXPECT_EQ(g::removeSealedCutCells(p, mask, phi).particles, 0u);  // the array's cells all conduct
  // Seal one fluid particle mid-column: every pair it has, carried by it or by its neighbour.
  std::size_t target = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == poresph::Kind::Fluid && std::abs(p.position[i][0] - 1.5e-3 - 1e-4) < 1e-9 &&
        std::abs(p.position[i][1] - 6.1e-3) < 1e-9)
      target = i;
  ASSERT_EQ(p.kind[target], poresph::Kind::Fluid);
  const int slots = poresph::apertureSlots(2);
  for (std::size_t j = 0; j < p.size(); ++j) {
    const double dx = (p.position[j][0] - p.position[target][0]) / 2e-4, dy = (p.position[j][1] - p.position[target][1]) / 2e-4;
    const std::array<int, 3> o{int(std::lround(dx)), int(std::lround(dy)), 0};
    if (j == target || std::abs(dx - o[0]) > 1e-6 || std::abs(dy - o[1]) > 1e-6 || std::abs(o[0]) > 1 || std::abs(o[1]) > 1) continue;
    const int slot = poresph::apertureSlot(2, o);
    if (slot >= 0) p.aperture[target * slots + std::size_t(slot)] = 0.0f;
    else p.aperture[j * slots + std::size_t(-1 - slot)] = 0.0f;
  }
  poresph::SteadySettings st;
  st.threads = 1;
  const poresph::SteadyResult with = poresph::solveSteady(p, st);  // the solver sees it closed
  poresph::ParticleSet q = p;
  const g::SealedCutCells sealed = g::removeSealedCutCells(q, mask, phi);
  EXPECT_EQ(sealed.particles, 1u);
  EXPECT_EQ(sealed.components, 1u);
  EXPECT_EQ(q.size(), p.size() - 1);
  const poresph::SteadyResult without = poresph::solveSteady(q, st);
  EXPECT_NEAR(with.tau, without.tau, 1e-9 * without.tau);
}
