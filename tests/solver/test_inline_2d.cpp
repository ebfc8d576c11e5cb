// The paper's 2-D validation medium (METHOD.md section 2, paper section 1.4), built in code:
// a 12 mm square at dx = 0.1 mm (120 x 120 sites), a 4 x 4 in-line array of circles of radius
// 1.0 mm on a 3 mm pitch, gradient along y, three boundary layers at each end.
#include <gtest/gtest.h>

#include <cmath>

#include "poresph/analysis.hpp"
#include "poresph/mask_particles.hpp"

namespace {

poresph::SolidMask inlineCircles() {
  poresph::SolidMask m = poresph::openMask({120, 120, 1}, 1e-4);
  // In half-dx units: site centre 2i + 1, circle centre 30 + 60 a, radius 20 (exact integers).
  for (int j = 0; j < 120; ++j)
    for (int i = 0; i < 120; ++i)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const int u = 2 * i + 1 - (30 + 60 * a), v = 2 * j + 1 - (30 + 60 * b);
          if (u * u + v * v <= 400) m.solid[m.index(i, j, 0)] = 1;
        }
  return m;
}

}  // namespace

TEST(Inline2D, PaperCircleArrayGivesTheReportedTortuosity) {
  const poresph::ParticleSet p = poresph::particlesFromMask(inlineCircles(), 2, 1);
  poresph::AnalysisSettings s;
  s.transient.output_tv = {0.05, 0.1, 0.15, 0.2};
  const poresph::AnalysisResult r = poresph::analyse(p, s);

  EXPECT_EQ(r.n_fluid, 9344u);  // the paper's count
  EXPECT_EQ(r.n_fluid_closed, 0u);
  EXPECT_EQ(r.n_boundary, 2u * 3u * 120u);
  EXPECT_NEAR(r.porosity_open, 9344.0 / 14400.0, 1e-12);
  ASSERT_TRUE(r.connected);
  ASSERT_EQ(r.series.size(), 4u);
  EXPECT_DOUBLE_EQ(r.transient.beta, 0.1);
  EXPECT_NEAR(r.transient.dt, 1.0, 1e-12);  // the paper's 1 s step

  const poresph::TimePoint& at02 = r.series.back();
  EXPECT_NEAR(at02.profile.tv, 0.2, 1e-12);
  EXPECT_GT(at02.fit.r2, 0.95);
  EXPECT_GT(at02.fit.tau, 1.2);
  EXPECT_LT(at02.fit.tau, 1.6);
  for (const auto& tp : r.series) EXPECT_GT(tp.fit.r2, 0.95) << "T_v " << tp.profile.tv;

  ASSERT_TRUE(r.steady.has_value());
  ASSERT_TRUE(r.steady->connected);
  EXPECT_LT(std::abs(at02.fit.tau - r.steady->tau) / r.steady->tau, 0.03)
      << "transient " << at02.fit.tau << " steady " << r.steady->tau;
  // The reported tau comes from the series and carries its derived quantities.
  EXPECT_GT(r.tau, 1.2);
  EXPECT_LT(r.tau, 1.6);
  EXPECT_NEAR(r.d_p, s.transient.D_e / r.tau, 1e-24);
  EXPECT_NEAR(r.d_eff_total, r.porosity_open * r.d_p, 1e-24);
  EXPECT_NEAR(r.formation_factor, r.tau / r.porosity_open, 1e-12);
}
