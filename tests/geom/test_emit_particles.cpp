// Particle emission (fluid at open pore sites, three boundary layers per end face), the medium
// metadata, the round trip through medium.vdb, and the cross-check of the flood fill against the
// solver's own connectivity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <tuple>

#include "poresph/connectivity.hpp"
#include "poresph/geom/emit_particles.hpp"
#include "poresph/geom/inline_array.hpp"
#include "poresph/geom/plate_medium.hpp"
#include "poresph/geom/voxelise.hpp"
#include "poresph/medium_file.hpp"

namespace g = poresph::geom;

namespace {

/// A small, dense plate medium (20 x 20 x 30 sites) with a few closed pores.
g::PlateMedium pocketed(std::uint64_t seed) {
  g::PlateSettings s;
  s.size = {4e-3, 4e-3, 6e-3};
  s.dx = 0.2e-3;
  s.angle_deg = 45;
  s.target_porosity = 0.25;
  s.seed = seed;
  return g::makePlateMedium(s);
}

/// Particles as sorted (kind, lattice index, V, D) tuples: the file keeps neither the order nor
/// double precision (V and D are floats).
std::vector<std::tuple<int, long, long, long, double, double>> canonical(const poresph::ParticleSet& p) {
  std::vector<std::tuple<int, long, long, long, double, double>> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    long c[3];
    for (int a = 0; a < 3; ++a) c[a] = std::lround(std::floor((p.position[i][a] - p.lo[a]) / p.dx));
    if (p.dim == 2) c[2] = 0;
    out.emplace_back(int(p.kind[i]), c[0], c[1], c[2], float(p.volume[i]), float(p.diffusivity[i]));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(Emit, PaperTwoDimensionalCaseHas9344FluidAndThreeBoundaryLayersPerEnd) {
  poresph::SolidMask m = g::makeLattice(2, {12e-3, 12e-3, 0}, 0.1e-3);
  g::addSpheres(m, 2, g::inlineArray(g::InlineSettings{}));
  const g::FloodFill f = g::floodFill(m, 2, 1);
  g::EmitSettings e;
  e.dim = 2;
  e.axis = 1;
  const poresph::ParticleSet p = g::emitParticles(m, f, e);
  std::size_t fluid = 0, inlet = 0, outlet = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double y = p.position[i][1];
    EXPECT_DOUBLE_EQ(p.volume[i], 1e-8);
    EXPECT_EQ(p.diffusivity[i], 1.0);
    EXPECT_EQ(p.position[i][2], 0.0);
    switch (p.kind[i]) {
      case poresph::Kind::Fluid: ++fluid; EXPECT_TRUE(y > 0 && y < 12e-3); break;
      case poresph::Kind::Inlet: ++inlet; EXPECT_TRUE(y < 0 && y > -0.3e-3); break;
      case poresph::Kind::Outlet: ++outlet; EXPECT_TRUE(y > 12e-3 && y < 12.3e-3); break;
    }
    // Every particle sits at a lattice-site centre (i + 1/2) dx.
    for (int a = 0; a < 2; ++a) {
      const double u = p.position[i][a] / 0.1e-3 - 0.5;
      EXPECT_NEAR(u, std::round(u), 1e-9);
    }
  }
  EXPECT_EQ(fluid, 9344u);
  EXPECT_EQ(inlet, 3u * 120u);
  EXPECT_EQ(outlet, 3u * 120u);
  EXPECT_EQ(p.lo, (poresph::Vec3{0, 0, 0}));
  EXPECT_NEAR(p.hi[1], 12e-3, 1e-15);
  EXPECT_NEAR(p.length(), 12e-3, 1e-15);
  const poresph::MediumInfo info = g::describeMedium(m, f, false);
  EXPECT_NEAR(info.porosity, 9344.0 / 14400.0, 1e-15);
  EXPECT_TRUE(info.flood_filled);
}

TEST(Emit, ClosedPoresAreRemovedUnlessKept) {
  const g::PlateMedium pm = pocketed(3);
  const g::FloodFill f = g::floodFill(pm.mask, 3, 2);
  ASSERT_GT(f.closed_sites, 0u) << "the test medium should have closed pores";
  g::EmitSettings e;
  const poresph::Medium removed = g::makeMedium(pm.mask, f, e);
  e.keep_closed = true;
  const poresph::Medium kept = g::makeMedium(pm.mask, f, e);
  const std::size_t boundary = 2 * 3 * std::size_t(pm.mask.dims[0]) * pm.mask.dims[1];
  EXPECT_EQ(removed.particles.size(), f.open_sites + boundary);
  EXPECT_EQ(kept.particles.size(), f.pore_sites + boundary);
  EXPECT_TRUE(removed.info.flood_filled);
  EXPECT_FALSE(kept.info.flood_filled);
  EXPECT_NEAR(removed.info.porosity, pm.porosity, 1e-12);
  EXPECT_NEAR(removed.info.porosity_open, double(f.open_sites) / pm.mask.sites(), 1e-15);
  EXPECT_NEAR(removed.info.closed_pore_fraction, double(f.closed_sites) / f.pore_sites, 1e-15);
  EXPECT_EQ(removed.info.closed_pore_count, std::int64_t(f.closed_components));
}

TEST(Emit, FloodFillAgreesWithTheSolversConnectivity) {
  // The solver decides connectivity from particle distances; the flood fill from the lattice.
  for (double hf : {1.0, 1.3}) {
    const g::PlateMedium pm = pocketed(5);
    const g::FloodFill f = g::floodFill(pm.mask, 3, 2, hf);
    if (hf == 1.0) ASSERT_GT(f.closed_components, 1u) << "the test medium should have closed pores";
    g::EmitSettings e;
    e.keep_closed = true;
    const poresph::ParticleSet p = g::emitParticles(pm.mask, f, e);
    const poresph::Connectivity c = poresph::findConnectivity(p, hf * p.dx);
    std::size_t n = 0;  // fluid particles are emitted in site order: walk the pore sites alongside
    for (std::size_t site = 0; site < pm.mask.sites(); ++site) {
      if (pm.mask.solid[site]) continue;
      ASSERT_EQ(p.kind[n], poresph::Kind::Fluid);
      ASSERT_EQ(bool(c.open[n]), f.open(site)) << "h/dx = " << hf << ", site " << site;
      ++n;
    }
    EXPECT_EQ(c.closed_count, f.closed_sites);
    EXPECT_EQ(c.spans, f.spans);
  }
}

TEST(Emit, RoundTripThroughMediumFile) {
  const g::PlateMedium pm = pocketed(7);
  const g::FloodFill f = g::floodFill(pm.mask, 3, 2);
  poresph::Medium m = g::makeMedium(pm.mask, f, g::EmitSettings{});
  m.info.generator = "mkmedium";
  m.info.generator_params = R"({"mode":"plates"})";
  m.info.seed = 7;
  std::filesystem::create_directories(PORESPH_TEST_TMPDIR);
  const std::string path = std::string(PORESPH_TEST_TMPDIR) + "/geom_roundtrip.vdb";
  poresph::writeMedium(path, m);
  const poresph::Medium r = poresph::readMedium(path);
  EXPECT_EQ(r.solid.dims, m.solid.dims);
  EXPECT_EQ(r.solid.solid, m.solid.solid);
  EXPECT_EQ(canonical(r.particles), canonical(m.particles));
  EXPECT_NEAR(r.info.porosity, m.info.porosity, 1e-12);
  EXPECT_EQ(r.info.closed_pore_count, m.info.closed_pore_count);
  EXPECT_EQ(r.info.seed, 7u);
  // The solver accepts what was written: every fluid particle read back is open.
  const poresph::Connectivity c = poresph::findConnectivity(r.particles, r.particles.dx);
  EXPECT_EQ(c.closed_count, 0u);
  EXPECT_TRUE(c.spans);
  std::filesystem::remove(path);
}

TEST(Emit, SameSeedSameParticlesDifferentSeedDifferent) {
  auto particles = [](std::uint64_t seed) {
    const g::PlateMedium pm = pocketed(seed);
    return g::emitParticles(pm.mask, g::floodFill(pm.mask, 3, 2), g::EmitSettings{});
  };
  const poresph::ParticleSet a = particles(11), b = particles(11), c = particles(12);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_NE(a.position, c.position);
}
