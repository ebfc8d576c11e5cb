// Closed pores (METHOD.md section 2): a cavity planted in the particle set is excluded from the
// profile, exactly as if it were solid; a medium that claims to be flood-filled but still holds
// one is refused.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "poresph/analysis.hpp"
#include "poresph/mask_particles.hpp"

namespace {

constexpr int kWide = 24, kLong = 40;

// A 2-D column (gradient along y) with a solid square ring, 2 sites thick, around a 4 x 4 pore
// cavity; with `fill` the cavity is solid too.
poresph::SolidMask ringColumn(bool fill) {
  poresph::SolidMask m = poresph::openMask({kWide, kLong, 1}, 1e-4);
  for (int j = 14; j < 22; ++j)
    for (int i = 8; i < 16; ++i) {
      const bool inside = i >= 10 && i < 14 && j >= 16 && j < 20;
      if (!inside || fill) m.solid[m.index(i, j, 0)] = 1;
    }
  return m;
}

poresph::AnalysisSettings quick() {
  poresph::AnalysisSettings s;
  s.transient.output_tv = {0.02, 0.05};
  s.steady = false;
  return s;
}

}  // namespace

TEST(Cavity, ExcludedFromTheProfileAsIfSolid) {
  const auto with_cavity = poresph::analyse(poresph::particlesFromMask(ringColumn(false), 2, 1), quick());
  const auto filled = poresph::analyse(poresph::particlesFromMask(ringColumn(true), 2, 1), quick());
  ASSERT_TRUE(with_cavity.connected);
  EXPECT_EQ(with_cavity.n_fluid_closed, 16u);
  EXPECT_EQ(filled.n_fluid_closed, 0u);
  EXPECT_EQ(with_cavity.n_fluid_open, filled.n_fluid_open);
  EXPECT_DOUBLE_EQ(with_cavity.porosity_open, filled.porosity_open);
  EXPECT_GT(with_cavity.porosity_fluid, filled.porosity_fluid);
  ASSERT_EQ(with_cavity.series.size(), filled.series.size());
  for (std::size_t t = 0; t < filled.series.size(); ++t) {
    const auto& a = with_cavity.series[t].profile;
    const auto& b = filled.series[t].profile;
    ASSERT_EQ(a.C.size(), b.C.size());
    for (std::size_t i = 0; i < a.C.size(); ++i) {
      EXPECT_EQ(a.count[i], b.count[i]);
      EXPECT_NEAR(a.C[i], b.C[i], 1e-12);
    }
    EXPECT_NEAR(with_cavity.series[t].fit.tau, filled.series[t].fit.tau, 1e-9);
  }
}

TEST(Cavity, AveragedAtItsInitialConcentrationWithProfileClosed) {
  // The paper averaged closed pores into the profiles: they keep C_0, so the slices through the
  // cavity read high, increasingly so as the open pore drains, and the fit worsens.
  auto s = quick();
  const auto excluded = poresph::analyse(poresph::particlesFromMask(ringColumn(false), 2, 1), s);
  s.transient.profile_closed = true;
  const auto included = poresph::analyse(poresph::particlesFromMask(ringColumn(false), 2, 1), s);
  ASSERT_EQ(included.series.size(), excluded.series.size());
  for (std::size_t t = 0; t < included.series.size(); ++t) {
    const auto& a = included.series[t].profile;
    const auto& b = excluded.series[t].profile;
    ASSERT_EQ(a.C.size(), b.C.size());
    int closed = 0;
    for (std::size_t i = 0; i < a.C.size(); ++i) {
      const int extra = a.count[i] - b.count[i];
      closed += extra;
      // The slice mean with `extra` particles at C = 1 added to b.count particles at mean b.C.
      EXPECT_NEAR(a.C[i], (b.C[i] * b.count[i] + extra) / a.count[i], 1e-12) << "slice " << i;
      if (extra == 0) EXPECT_EQ(a.C[i], b.C[i]);
    }
    EXPECT_EQ(closed, 16);  // the 4 x 4 cavity, 4 particles in each of its 4 slices
    EXPECT_LT(included.series[t].fit.r2, excluded.series[t].fit.r2);
  }
}

TEST(Cavity, RefusedWhenTheMediumClaimsFloodFilled) {
  poresph::Medium m;
  m.solid = ringColumn(false);
  m.particles = poresph::particlesFromMask(m.solid, 2, 1);
  m.info.flood_filled = true;
  try {
    poresph::analyse(m, quick());
    FAIL() << "a flood-filled medium with a closed cavity was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("flood_filled"), std::string::npos) << what;
    EXPECT_NE(what.find("16"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
  // Without the claim the same medium runs, and a truly flood-filled one runs with the claim.
  m.info.flood_filled = false;
  EXPECT_NO_THROW(poresph::analyse(m, quick()));
  m.solid = ringColumn(true);
  m.particles = poresph::particlesFromMask(m.solid, 2, 1);
  m.info.flood_filled = true;
  EXPECT_NO_THROW(poresph::analyse(m, quick()));
}
