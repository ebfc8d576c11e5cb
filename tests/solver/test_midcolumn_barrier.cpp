// The symmetric drain experiment (C = 0 at both ends) has a no-flux plane at mid-column: its
// slowest mode has zero gradient there, so a barrier at X = 1/2 barely changes the transient tau,
// while the steady flux has to cross it. This pins down why transient and steady tau part ways on
// media that are heterogeneous along the column (docs/RESULTS.md), and would catch a solver that
// silently changed either experiment.
#include <gtest/gtest.h>

#include "poresph/analysis.hpp"
#include "poresph/mask_particles.hpp"

namespace {

// 2-D column of 60 x 120 sites with a 2-site wall across the gradient at slice `at`, open only
// through a 2-site gap in the middle.
poresph::AnalysisResult barrierAt(int at) {
  poresph::SolidMask m = poresph::openMask({60, 120, 1}, 1e-4);
  for (int j = at; j < at + 2; ++j)
    for (int i = 0; i < 60; ++i)
      if (i < 29 || i > 30) m.solid[m.index(i, j, 0)] = 1;
  poresph::AnalysisSettings s;
  s.transient.output_tv = {0.1, 0.2};
  return poresph::analyse(poresph::particlesFromMask(m, 2, 1), s);
}

}  // namespace

TEST(MidColumnBarrier, InvisibleToTheTransientFitButNotToTheSteadyFlux) {
  const poresph::AnalysisResult mid = barrierAt(59);  // the wall straddles X = 1/2
  ASSERT_TRUE(mid.connected);
  const double tau_mid = mid.series[1].fit.tau;
  EXPECT_LT(tau_mid, 1.05);          // the free column's own value, about 0.98 here
  EXPECT_GT(mid.series[1].fit.r2, 0.98);
  ASSERT_TRUE(mid.steady);
  EXPECT_GT(mid.steady->tau, 2.0);   // the flux must pass the 2-site gap

  const poresph::AnalysisResult near_face = barrierAt(10);
  ASSERT_TRUE(near_face.steady);
  // Same barrier, same steady resistance (to a few per cent), but now the transient sees it.
  EXPECT_NEAR(near_face.steady->tau / mid.steady->tau, 1.0, 0.05);
  EXPECT_GT(near_face.series[1].fit.tau, 1.5);
  EXPECT_LT(near_face.series[1].fit.r2, 0.9);  // and eq. 12 no longer describes the profile
}
