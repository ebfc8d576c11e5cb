// The paper's tau rule on constructed series whose answer is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "poresph/tau_rule.hpp"

namespace {

using poresph::TauSample;

// T_v = 0.02, 0.04, ..., 0.6 with tau(T_v) = 1.5 + 0.5 exp(-T_v / 0.05), R^2 = 0.99.
std::vector<TauSample> settlingSeries() {
  std::vector<TauSample> s;
  for (int i = 1; i <= 30; ++i) {
    const double tv = 0.02 * i;
    s.push_back({tv, 1.5 + 0.5 * std::exp(-tv / 0.05), 0.99});
  }
  return s;
}

std::vector<TauSample> fromTaus(const std::vector<double>& taus, double r2 = 0.99) {
  std::vector<TauSample> s;
  for (std::size_t i = 0; i < taus.size(); ++i) s.push_back({0.02 * (i + 1), taus[i], r2});
  return s;
}

}  // namespace

TEST(TauRule, PicksTheFirstTimeTheSettlingCurveIsFlat) {
  const auto series = settlingSeries();
  const auto r = poresph::applyTauRule(series);
  // Backward difference over [T_v - 0.02, T_v]: 25 (e^0.4 - 1) exp(-T_v/0.05), below 1 for
  // T_v > 0.05 ln(25 (e^0.4 - 1)), and it keeps falling, so the window is confirmed at once.
  const double threshold = 0.05 * std::log(25.0 * (std::exp(0.4) - 1.0));
  std::size_t expected = 0;
  while (series[expected].tv <= threshold) ++expected;
  ASSERT_TRUE(r.met);
  EXPECT_EQ(r.index, expected);
  EXPECT_DOUBLE_EQ(r.tv, series[expected].tv);
  EXPECT_DOUBLE_EQ(r.tau, series[expected].tau);
  EXPECT_LT(std::abs(r.slope), 1.0);
  EXPECT_GT(std::abs(r.slopes[expected - 1]), 1.0);
  EXPECT_EQ(r.basis.rfind("rule", 0), 0u);
}

TEST(TauRule, SlopesAreBackwardDifferencesAndUndefinedFirst) {
  const auto series = settlingSeries();
  const auto r = poresph::applyTauRule(series);
  ASSERT_EQ(r.slopes.size(), series.size());
  EXPECT_TRUE(std::isnan(r.slopes[0]));
  EXPECT_FALSE(r.holds[0]);
  for (std::size_t i = 1; i < series.size(); ++i)
    EXPECT_DOUBLE_EQ(r.slopes[i], (series[i].tau - series[i - 1].tau) / (series[i].tv - series[i - 1].tv));
}

TEST(TauRule, RequiresRSquaredAboveThreshold) {
  auto series = settlingSeries();
  for (auto& s : series)
    if (s.tv < 0.3 - 1e-9) s.r2 = 0.94;
  const auto r = poresph::applyTauRule(series);
  ASSERT_TRUE(r.met);
  EXPECT_NEAR(r.tv, 0.3, 1e-12);
  for (std::size_t i = 0; i < r.index; ++i) EXPECT_FALSE(r.holds[i]);
}

TEST(TauRule, WindowSkipsAnIsolatedFlatPoint) {
  // slopes: -, 10, 10, 0.5, 9.5, 10, 0.5, 0.25, 0.25
  const auto series = fromTaus({1.0, 1.2, 1.4, 1.41, 1.6, 1.8, 1.81, 1.815, 1.82});
  EXPECT_EQ(poresph::applyTauRule(series).index, 6u);
  poresph::TauRuleSettings one;
  one.window = 1;
  EXPECT_EQ(poresph::applyTauRule(series, one).index, 3u);
  poresph::TauRuleSettings four;
  four.window = 4;
  EXPECT_FALSE(poresph::applyTauRule(series, four).met);
}

TEST(TauRule, FallbackIsTheFlattestWellFittedTimeAndIsFlagged) {
  // slopes: -, 10, 5, 2, 4; R^2 fails at the flattest (index 3): the fallback is index 4.
  auto series = fromTaus({1.0, 1.2, 1.3, 1.34, 1.42});
  series[3].r2 = 0.9;
  const auto r = poresph::applyTauRule(series);
  EXPECT_FALSE(r.met);
  EXPECT_EQ(r.index, 4u);
  EXPECT_EQ(r.basis.rfind("fallback", 0), 0u);
}

TEST(TauRule, FallbackWithoutGoodFitsTakesTheBestFit) {
  auto series = fromTaus({1.0, 1.01, 1.02, 1.03}, 0.5);
  series[2].r2 = 0.8;
  const auto r = poresph::applyTauRule(series);
  EXPECT_FALSE(r.met);
  EXPECT_EQ(r.index, 2u);
  EXPECT_EQ(r.basis.rfind("fallback", 0), 0u);

  const auto single = poresph::applyTauRule({{0.2, 1.4, 0.99}});
  EXPECT_FALSE(single.met);
  EXPECT_DOUBLE_EQ(single.tau, 1.4);
}

TEST(TauRule, RefusesBadSeriesAndSettings) {
  EXPECT_THROW(poresph::applyTauRule({}), std::invalid_argument);
  EXPECT_THROW(poresph::applyTauRule({{0.2, 1.4, 0.99}, {0.2, 1.4, 0.99}}), std::invalid_argument);
  EXPECT_THROW(poresph::applyTauRule({{0.2, 1.4, 0.99}, {0.1, 1.4, 0.99}}), std::invalid_argument);
  EXPECT_THROW(poresph::applyTauRule({{0.2, HUGE_VAL, 0.99}}), std::invalid_argument);
  EXPECT_THROW(poresph::applyTauRule({{0.2, -1.0, 0.99}}), std::invalid_argument);
  EXPECT_THROW(poresph::applyTauRule({{0.2, 1.4, NAN}}), std::invalid_argument);
  poresph::TauRuleSettings s;
  s.window = 0;
  EXPECT_THROW(poresph::applyTauRule(settlingSeries(), s), std::invalid_argument);
}
