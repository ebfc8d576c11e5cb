// The paper's n = 1 control (Fig. 3): a column with no solid is the 1-D slab of eq. 11, so the
// fitted tau is 1. Measured (120 x 120, dx = 0.1 mm): tau = 1.0155 at T_v = 0.05, 1.0106 at 0.1,
// 1.0085 at 0.2, R^2 = 0.9996; the excess over 1 comes from the C = 0 boundary layer sitting half
// a spacing beyond the column face (it shrinks as dx / L) and, by ~0.3 % here, from the lateral
// faces (no particles beyond them, so wall particles diffuse more slowly along the axis).
// The profiles themselves are checked against eq. 11 in test_transient.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "poresph/analysis.hpp"
#include "poresph/mask_particles.hpp"

TEST(N1Fit, FreeColumnFitsTauOne) {
  // The paper's 2-D control: 120 x 120 sites at dx = 0.1 mm (14,400 fluid particles).
  const poresph::ParticleSet p = poresph::particlesFromMask(poresph::openMask({120, 120, 1}, 1e-4), 2, 1);
  poresph::AnalysisSettings s;
  s.transient.output_tv = {0.005, 0.05, 0.1};
  const poresph::AnalysisResult r = poresph::analyse(p, s);
  ASSERT_TRUE(r.connected);
  EXPECT_EQ(r.n_fluid, 14400u);
  EXPECT_NEAR(r.porosity_open, 1.0, 1e-12);
  ASSERT_EQ(r.series.size(), 3u);
  for (const auto& tp : r.series) {
    EXPECT_GT(tp.fit.r2, 0.998) << "T_v " << tp.profile.tv;
    EXPECT_GE(tp.fit.tau, 1.0) << "T_v " << tp.profile.tv;  // the boundary offset only slows it
  }
  // 1.5 % from T_v = 0.1 on; at T_v = 0.05 the measured 1.55 % is held to 2 %.
  EXPECT_NEAR(r.series[1].fit.tau, 1.0, 0.02);
  EXPECT_NEAR(r.series[2].fit.tau, 1.0, 0.015);
  // tau(T_v) decreases towards its late value as the boundary layers matter less.
  EXPECT_LT(r.series[2].fit.tau, r.series[1].fit.tau);
  ASSERT_TRUE(r.steady.has_value());
  EXPECT_NEAR(r.steady->tau, 1.0, 1e-6);  // same operator, no solid: J_medium = J_open
}
