// The paper's n = 1 control (Fig. 3): a column with no solid is the 1-D slab of eq. 11, so the
// fitted tau is 1. Eq. 12 is fitted on the slab the operator actually solves (analysis.hpp):
// C = 0 faces on the innermost held planes (L + dx for the lattice) and free diffusivity M D_e.
// What is left is the lateral walls (no particles beyond them, so wall particles diffuse more
// slowly along the axis), which vanishes as 1 / width. Measured (2-D, dx = 0.1 mm):
//   120 x 120: tau = 1.00268 at T_v = 0.05, 1.00273 at 0.1; max |C - eq. 11| 0.0007 / 0.0010 / 0.0013
//   at T_v = 0.005 / 0.05 / 0.1. Width 20, 40, 80, 160 (length 40): tau(0.1) - 1 = 0.0166, 0.0083,
//   0.0041, 0.0020. METHOD.md's literal frame (faces at 0 and L, free diffusivity D_e) fits 1.0106 at
//   T_v = 0.1 on 120 x 120, i.e. (1 + dx/L)^2 / M times the same wall factor.
// The profiles themselves are checked against eq. 11 in test_transient.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "poresph/analysis.hpp"
#include "poresph/kernel.hpp"
#include "poresph/mask_particles.hpp"

namespace {

poresph::AnalysisResult freeColumn(int across, int along, std::vector<double> tv,
                                   poresph::SlabFaces faces = poresph::SlabFaces::HeldPlanes,
                                   poresph::FreeDiffusivity free = poresph::FreeDiffusivity::Operator) {
  const poresph::ParticleSet p = poresph::particlesFromMask(poresph::openMask({across, along, 1}, 1e-4), 2, 1);
  poresph::AnalysisSettings s;
  s.transient.output_tv = std::move(tv);
  s.slab_faces = faces;
  s.free_diffusivity = free;
  return poresph::analyse(p, s);
}

}  // namespace

TEST(N1Fit, FreeColumnFitsTauOne) {
  // The paper's 2-D control: 120 x 120 sites at dx = 0.1 mm (14,400 fluid particles).
  const poresph::AnalysisResult r = freeColumn(120, 120, {0.005, 0.05, 0.1});
  ASSERT_TRUE(r.connected);
  EXPECT_EQ(r.n_fluid, 14400u);
  EXPECT_NEAR(r.porosity_open, 1.0, 1e-12);
  // The held planes sit dx/2 outside each face: a slab of 121 spacings starting at -dx/2.
  EXPECT_NEAR(r.slab.start, -0.5 / 120, 1e-12);
  EXPECT_NEAR(r.slab.length, 121.0 / 120, 1e-12);
  EXPECT_NEAR(r.slab.diffusivity, poresph::latticeSecondMoment(2, 1.0), 1e-15);
  ASSERT_EQ(r.series.size(), 3u);
  for (const auto& tp : r.series) {
    EXPECT_GT(tp.fit.r2, 0.99999) << "T_v " << tp.profile.tv;
    EXPECT_GE(tp.fit.tau, 1.0) << "T_v " << tp.profile.tv;  // the lateral walls only slow it
    // Issue 2's criterion is 1.5 % at T_v >= 0.05; the measured 0.27 % is held to 0.5 %, at every time.
    EXPECT_NEAR(tp.fit.tau, 1.0, 0.005) << "T_v " << tp.profile.tv;
  }
  ASSERT_TRUE(r.steady.has_value());
  EXPECT_NEAR(r.steady->tau, 1.0, 1e-6);  // same operator, no solid: J_medium = J_open
}

TEST(N1Fit, WallBiasVanishesAsTheColumnWidens) {
  // tau - 1 comes from the lateral walls alone: it halves each time the width doubles.
  std::vector<double> excess;
  for (int across : {20, 40, 80}) excess.push_back(freeColumn(across, 40, {0.1}).series[0].fit.tau - 1.0);
  for (std::size_t k = 0; k + 1 < excess.size(); ++k) {
    EXPECT_GT(excess[k], 0.0);
    EXPECT_NEAR(excess[k + 1] / excess[k], 0.5, 0.05) << "widths " << (20 << k) << " and " << (40 << k);
  }
}

TEST(N1Fit, LiteralFrameCarriesTheBoundaryAndKernelFactors) {
  // Fitting with faces at 0 and L and free diffusivity D_e measures the same decay against a
  // shorter, slower slab: at late times, when one mode is left, the two taus differ by
  // ((L + dx) / L)^2 / M, up to the literal slab's wrong shape near the faces (measured: 1.0231
  // against 1.0202 at 60 spacings).
  const double tv = 0.3;
  const double held = freeColumn(60, 60, {tv}).series[0].fit.tau;
  const double literal =
      freeColumn(60, 60, {tv}, poresph::SlabFaces::ColumnFaces, poresph::FreeDiffusivity::Nominal).series[0].fit.tau;
  const double factor = std::pow(61.0 / 60.0, 2) / poresph::latticeSecondMoment(2, 1.0);
  EXPECT_NEAR(literal / held, factor, 5e-3 * factor);
  EXPECT_GT(literal / held, 1.0);
}

TEST(N1Fit, BoundaryParticleInsideTheColumnRefused) {
  poresph::ParticleSet p = poresph::particlesFromMask(poresph::openMask({10, 20, 1}, 1e-4), 2, 1);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == poresph::Kind::Inlet) {
      p.position[i][1] = 0.2e-4;  // inside the column, below the first fluid plane
      break;
    }
  poresph::AnalysisSettings s;
  s.transient.output_tv = {0.1};
  EXPECT_THROW(poresph::analyse(p, s), std::invalid_argument);
  s.slab_faces = poresph::SlabFaces::ColumnFaces;  // the literal frame does not need the held planes
  EXPECT_NO_THROW(poresph::analyse(p, s));
}
