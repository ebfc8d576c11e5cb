// analyse(): a blocked column reports "not connected" plainly; bad settings are refused before
// any work; the T_v range helper.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "poresph/analysis.hpp"
#include "poresph/mask_particles.hpp"

namespace {

// 2-D column, gradient along y, with a solid wall across it at rows 10-11 when `blocked`.
poresph::ParticleSet column(bool blocked) {
  poresph::SolidMask m = poresph::openMask({8, 30, 1}, 1e-4);
  if (blocked)
    for (int i = 0; i < 8; ++i) m.solid[m.index(i, 10, 0)] = m.solid[m.index(i, 11, 0)] = 1;
  return poresph::particlesFromMask(m, 2, 1);
}

}  // namespace

TEST(Analysis, BlockedColumnIsNotConnectedAndTauIsInfinite) {
  poresph::AnalysisSettings s;
  s.transient.output_tv = {0.05, 0.1};
  const auto r = poresph::analyse(column(true), s);
  EXPECT_FALSE(r.connected);
  EXPECT_TRUE(std::isinf(r.tau) && r.tau > 0);
  EXPECT_TRUE(std::isinf(r.formation_factor));
  EXPECT_EQ(r.d_p, 0.0);
  EXPECT_EQ(r.d_eff_total, 0.0);
  EXPECT_TRUE(r.series.empty());
  EXPECT_FALSE(r.steady.has_value());
  EXPECT_EQ(r.transient.steps, 0);
  EXPECT_EQ(r.n_fluid_closed, 0u);  // both halves touch a reservoir
  EXPECT_NEAR(r.porosity_open, 28.0 / 30.0, 1e-12);
}

TEST(Analysis, BadSettingsRefusedBeforeTheConnectivityVerdict) {
  poresph::AnalysisSettings s;
  s.transient.output_tv = {0.05};
  s.transient.beta = 0.2;
  EXPECT_THROW(poresph::analyse(column(true), s), std::invalid_argument);
  s.transient.force_beta = true;
  EXPECT_NO_THROW(poresph::analyse(column(true), s));
  s.transient.beta = 0.0;
  s.transient.D_e = NAN;
  EXPECT_THROW(poresph::analyse(column(true), s), std::invalid_argument);
  s.transient.D_e = -1e-9;
  EXPECT_THROW(poresph::analyse(column(true), s), std::invalid_argument);
  s.transient.D_e = 1e-9;
  s.fit.terms = 0;
  EXPECT_THROW(poresph::analyse(column(true), s), std::invalid_argument);
  s.fit.terms = 20;
  s.transient.output_tv = {};
  EXPECT_THROW(poresph::analyse(column(true), s), std::invalid_argument);
  s.transient.output_tv = {0.1, 0.05};
  EXPECT_THROW(poresph::analyse(column(true), s), std::invalid_argument);
  s.transient.output_tv = {0.05};
  s.transient.snapshot_tv = {0.07};
  EXPECT_THROW(poresph::analyse(column(true), s), std::invalid_argument);
}

TEST(Analysis, BadParticlesRefused) {
  poresph::AnalysisSettings s;
  s.transient.output_tv = {0.05};
  auto p = column(false);
  p.diffusivity[3] = NAN;
  EXPECT_THROW(poresph::analyse(p, s), std::invalid_argument);
  p.diffusivity[3] = -1.0;
  EXPECT_THROW(poresph::analyse(p, s), std::invalid_argument);
  auto q = column(false);
  for (auto& k : q.kind)
    if (k == poresph::Kind::Outlet) k = poresph::Kind::Fluid;
  EXPECT_THROW(poresph::analyse(q, s), std::invalid_argument);
  EXPECT_THROW(poresph::analyse(poresph::ParticleSet{}, s), std::invalid_argument);
}

TEST(Analysis, TvRangeHitsItsGridExactly) {
  const auto tv = poresph::tvRange(0.02, 0.6, 0.02);
  ASSERT_EQ(tv.size(), 30u);
  EXPECT_EQ(tv.front(), 0.02);
  EXPECT_EQ(tv[9], 0.2);
  EXPECT_EQ(tv.back(), 0.6);
  EXPECT_EQ(poresph::tvRange(0.1, 0.1, 0.05).size(), 1u);
  EXPECT_EQ(poresph::tvRange(0.1, 0.34, 0.1).size(), 3u);
  EXPECT_THROW(poresph::tvRange(0.0, 0.6, 0.02), std::invalid_argument);
  EXPECT_THROW(poresph::tvRange(0.2, 0.1, 0.02), std::invalid_argument);
  EXPECT_THROW(poresph::tvRange(0.1, 0.2, 0.0), std::invalid_argument);
}

TEST(Analysis, TauAtReportsTheFixedOutputTimeAndKeepsTheRule) {
  poresph::AnalysisSettings s;
  s.transient.output_tv = {0.05, 0.1, 0.2};
  s.steady = false;
  s.tau_at = 0.1;
  const auto r = poresph::analyse(column(false), s);
  ASSERT_EQ(r.series.size(), 3u);
  EXPECT_EQ(r.chosen, 1u);
  EXPECT_EQ(r.tv_chosen, 0.1);
  EXPECT_EQ(r.tau, r.series[1].fit.tau);
  EXPECT_EQ(r.basis.rfind("fixed", 0), 0u);
  EXPECT_EQ(r.rule.slopes.size(), 3u);  // the rule was still evaluated
  s.tau_at = 0.15;
  EXPECT_THROW(poresph::analyse(column(false), s), std::invalid_argument);
}
