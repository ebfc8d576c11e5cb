// poresph's steady tau beside an independent finite-volume tortuosity of the same voxels
// (fv_tortuosity.hpp: TauFactor's 6-connected 7-point scheme), docs/RESULTS.md "Side by side".
// Both are read as D_eff / D = J / J_open (per total cross-section), which needs no porosity
// convention; poresph's tau = n_open / (J / J_open), TauFactor's tau factor = n / (D_eff / D).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "fv_tortuosity.hpp"
#include "poresph/geom/emit_particles.hpp"
#include "poresph/geom/flood_fill.hpp"
#include "poresph/geom/plate_medium.hpp"
#include "poresph/geom/tiff_io.hpp"
#include "poresph/geom/voxelise.hpp"
#include "poresph/kernel.hpp"
#include "poresph/steady.hpp"

namespace g = poresph::geom;
namespace fs = std::filesystem;

namespace {

struct Sph {
  bool connected = false;
  double tau = 0.0, porosity_open = 0.0, relative_diffusivity = 0.0;
};

// poresph's steady solve on the medium mkmedium would write from `mask` (gradient along z).
Sph sphSteady(const poresph::SolidMask& mask) {
  const g::FloodFill fill = g::floodFill(mask, 3, 2);
  const poresph::Medium m = g::makeMedium(mask, fill, g::EmitSettings{});
  const poresph::SteadyResult r = poresph::solveSteady(m.particles, poresph::SteadySettings{});
  Sph s;
  s.connected = r.connected;
  s.tau = r.tau;
  s.porosity_open = r.porosity_open;
  s.relative_diffusivity = r.connected ? r.porosity_open / r.tau : 0.0;
  return s;
}

double porosity(const poresph::SolidMask& m) {
  std::size_t pore = 0;
  for (auto s : m.solid) pore += !s;
  return double(pore) / double(m.sites());
}

poresph::SolidMask lattice(int nx, int ny, int nz) { return g::makeLattice(3, {nx * 1e-4, ny * 1e-4, nz * 1e-4}, 1e-4); }

}  // namespace

// Pore slabs (thickness t voxels, solid slabs 2 thick) parallel to the gradient: every pore column
// is a straight path and the continuum answer is D_eff / D = n, tau = 1.
//  - FV: exactly that, to solver precision.
//  - poresph: its operator's exact value, which is not 1 at finite t. C linear along z solves the
//    interior, so there D_eff / D is the pair-sum ratio G_medium / G_open, G = sum over particle
//    pairs joining two neighbouring planes of F(r_ij); the diagonal pairs cut by a pore-solid
//    wall are missing, so tau_interior = n G_open / G_medium > 1, by O(1 / t). The column's ends
//    add a fixed resistance (the boundary layers lie under the solid too), removed by reading the
//    interior from two lengths: 1 / J is linear in L once the end zones (a few sites) are shorter.
TEST(SideBySide, LaminateGivesTheExactValueOfEachScheme) {
  const poresph::CubicSpline kernel(3, 1e-4);
  double previous_excess = 1.0;
  for (int t : {3, 6, 12}) {
    const int period = t + 2, nx = 4 * period, ny = 6;
    auto laminate = [&](int nz) {
      poresph::SolidMask m = lattice(nx, ny, nz);
      for (int z = 0; z < nz; ++z)
        for (int y = 0; y < ny; ++y)
          for (int x = 0; x < nx; ++x) m.solid[m.index(x, y, z)] = x % period >= t;
      return m;
    };
    const poresph::SolidMask m = laminate(24);
    const double n = porosity(m);
    ASSERT_NEAR(n, double(t) / period, 1e-12);
    const poresph::test::FvResult fv = poresph::test::fvRelativeDiffusivity(m);
    ASSERT_TRUE(fv.connected);
    EXPECT_NEAR(fv.relative_diffusivity, n, 1e-10) << t;
    EXPECT_NEAR(n / fv.relative_diffusivity, 1.0, 1e-10) << t;  // TauFactor's tau factor

    // The operator's interior value from the pair sums (lateral faces are walls in both columns).
    auto g = [&](bool with_solid) {
      double sum = 0.0;
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int u = x + dx, v = y + dy;
              if (u < 0 || v < 0 || u >= nx || v >= ny) continue;
              if (with_solid && (m.solid[m.index(x, y, 0)] || m.solid[m.index(u, v, 0)])) continue;
              sum += kernel.F(std::sqrt(dx * dx + dy * dy + 1.0) * 1e-4);
            }
      return sum;
    };
    const double tau_exact = n * g(false) / g(true);
    poresph::SteadyResult r[2];
    for (int k = 0; k < 2; ++k) {
      const poresph::SolidMask col = laminate(24 * (k + 1));
      const poresph::Medium med = g::makeMedium(col, g::floodFill(col, 3, 2), g::EmitSettings{});
      r[k] = poresph::solveSteady(med.particles, poresph::SteadySettings{});
      ASSERT_TRUE(r[k].connected);
    }
    const double slope_medium = 1.0 / r[1].flux - 1.0 / r[0].flux, slope_open = 1.0 / r[1].flux_open - 1.0 / r[0].flux_open;
    const double tau_interior = r[0].porosity_open * slope_medium / slope_open;
    EXPECT_NEAR(tau_interior, tau_exact, 1e-5 * tau_exact) << t;  // CG tolerance and end zones: ~1e-6 measured
    EXPECT_GT(tau_exact, 1.0);
    EXPECT_LT(tau_exact - 1.0, 0.7 * previous_excess) << t;  // O(1 / t): about halves as t doubles
    previous_excess = tau_exact - 1.0;
    std::printf("laminate t = %d: FV tau 1 (D_eff/D = n = %.4f); poresph interior tau %.6f (pair sums %.6f), "
                "24-site column %.4f, 48-site %.4f\n",
                t, n, tau_interior, tau_exact, r[0].tau, r[1].tau);
  }
}

// A staircase of single voxels, each touching the next only along an edge (dx, 0, dz) or at a
// corner (dx, dy, dz): poresph's kernel (pairs closer than 2h = 2 dx: 26 neighbours) carries
// diffusion through it, the 6-connected FV scheme sees no path (tau infinite).
TEST(SideBySide, DiagonalOnlyThroatConductsIn26ButNotIn6Connectivity) {
  for (bool corner : {false, true}) {
    const int n = 10;
    poresph::SolidMask m = lattice(n, n, n);
    std::fill(m.solid.begin(), m.solid.end(), 1);
    for (int k = 0; k < n; ++k) m.solid[m.index(k, corner ? k : 4, k)] = 0;
    const poresph::test::FvResult fv = poresph::test::fvRelativeDiffusivity(m);
    EXPECT_FALSE(fv.connected) << corner;
    const Sph sph = sphSteady(m);
    ASSERT_TRUE(sph.connected) << corner;
    EXPECT_TRUE(std::isfinite(sph.tau)) << corner;
    // A path n sqrt(2) (edge) or n sqrt(3) (corner) long through single voxels: tau well above its
    // geometric tortuosity squared.
    EXPECT_GT(sph.tau, corner ? 3.0 : 2.0) << corner;
    std::printf("diagonal %s throat: poresph tau %.4f (n_open %.4f), FV: no 6-connected path\n", corner ? "corner" : "edge",
                sph.tau, sph.porosity_open);
  }
}

// The same plates (fixed count and seed) voxelised at dx, dx/2, dx/4, the first through
// --export-image's TIFF and back. Both schemes converge to the continuum D_eff / D of the same
// geometry as dx -> 0, so their difference, which comes from sub-voxel throats (joined in
// 26-connectivity, cut in 6) and the stencils' different near-wall conductance (both effects
// live within a voxel of the walls), must shrink under refinement. Figures in docs/RESULTS.md.
TEST(SideBySide, PlateMediumDifferenceShrinksUnderRefinement) {
  std::vector<double> gap;
  for (double dx : {0.2e-3, 0.1e-3, 0.05e-3}) {
    g::PlateSettings s;
    s.size = {4e-3, 4e-3, 6e-3};
    s.dx = dx;
    s.count = 200;
    s.seed = 3;
    poresph::SolidMask m = g::makePlateMedium(s).mask;
    if (dx == 0.2e-3) {  // the exported image is what the comparison reads
      const fs::path tif = fs::path(PORESPH_TEST_TMPDIR) / ("side_by_side_" + std::to_string(getpid()) + ".tif");
      std::ofstream(tif, std::ios::binary) << g::poreMaskTiff(m, 3, "{}");
      g::PoreRule one;
      one.value = 1;
      const g::PoreImage im = g::readTiff(tif.string(), one);
      ASSERT_TRUE(im.dx);
      poresph::SolidMask back = g::columnMask(im, *im.dx, 2);
      ASSERT_EQ(back.solid, m.solid);
      m = std::move(back);
      fs::remove(tif);
    }
    const double n = porosity(m);
    const poresph::test::FvResult fv = poresph::test::fvRelativeDiffusivity(m);
    const Sph sph = sphSteady(m);
    ASSERT_TRUE(fv.connected && sph.connected) << dx;
    ASSERT_LT(fv.residual, 1e-10);
    const double tau_fv = n / fv.relative_diffusivity, tau_f_sph = n / sph.relative_diffusivity;
    gap.push_back(sph.relative_diffusivity / fv.relative_diffusivity - 1.0);
    std::printf("plates dx = %.3f mm (%d x %d x %d): n %.4f, n_open %.4f; D_eff/D poresph %.5f FV %.5f (ratio - 1 = %+.4f); "
                "poresph tau %.4f; tau factor (n / D_eff/D) poresph %.4f FV %.4f; FV CG %d iterations\n",
                dx * 1e3, m.dims[0], m.dims[1], m.dims[2], n, sph.porosity_open, sph.relative_diffusivity,
                fv.relative_diffusivity, gap.back(), sph.tau, tau_f_sph, tau_fv, fv.iterations);
  }
  // poresph's D_eff / D is the lower: the near-wall pairs its stencil loses (the laminate's O(dx /
  // thickness) deficit) outweigh the edge and corner throats it gains. The gap shrinks as dx halves.
  for (double d : gap) EXPECT_LT(d, 0.0);
  for (std::size_t k = 1; k < gap.size(); ++k) EXPECT_LT(std::abs(gap[k]), 0.9 * std::abs(gap[k - 1]));
  EXPECT_LT(std::abs(gap.back()), 0.03);
}
