// The eq. 12 fit: exact recovery from synthetic profiles, recovery within the noise from noisy
// ones, and refusal of unusable input.
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "poresph/fit.hpp"
#include "poresph/slab_solution.hpp"

namespace {

// Slice centres X = (i + 1/2)/N, as the profile of an N-slice column has them.
std::vector<double> sliceCentres(int n) {
  std::vector<double> X(n);
  for (int i = 0; i < n; ++i) X[i] = (i + 0.5) / n;
  return X;
}

std::vector<double> synthetic(const std::vector<double>& X, double tv, double tau, int terms) {
  std::vector<double> C;
  for (double x : X) C.push_back(poresph::slabConcentration(x, tv, tau, terms));
  return C;
}

}  // namespace

TEST(Fit, RecoversTauExactlyFromSyntheticProfiles) {
  const auto X = sliceCentres(88);
  for (double tau : {1.0, 1.37, 1.76, 3.5, 12.0})
    for (double tv : {0.01, 0.05, 0.2, 0.6}) {
      const auto r = poresph::fitTau(X, synthetic(X, tv, tau, 20), tv);
      EXPECT_NEAR(r.tau, tau, 1e-8 * tau) << "tau " << tau << " tv " << tv;
      EXPECT_GT(r.r2, 1.0 - 1e-12);
      EXPECT_TRUE(r.converged);
    }
}

TEST(Fit, NumberOfTermsIsHonoured) {
  // A 3-term profile is fitted exactly by a 3-term model, and not exactly by the 20-term one at
  // early times, where the higher terms still matter.
  const auto X = sliceCentres(120);
  const double tv = 0.005, tau = 1.4;
  const auto C = synthetic(X, tv, tau, 3);
  poresph::FitSettings three;
  three.terms = 3;
  EXPECT_NEAR(poresph::fitTau(X, C, tv, three).tau, tau, 1e-8 * tau);
  EXPECT_GT(std::abs(poresph::fitTau(X, C, tv).tau - tau), 1e-4);
}

TEST(Fit, RecoversTauWithinTheNoise) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 20200519);
  const auto X = sliceCentres(88);
  const double tau = 1.76, sigma = 0.01;
  int inside_2se = 0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    const double tv = 0.05 + 0.5 * t / trials;
    auto C = synthetic(X, tv, tau, 20);
    for (double& c : C) c += gsl_ran_gaussian(rng, sigma);
    const auto r = poresph::fitTau(X, C, tv);
    // The standard error from the residuals matches the one from the known noise level...
    double jtj = 0.0;
    for (double x : X) jtj += std::pow(poresph::slabConcentrationDtau(x, tv, r.tau), 2);
    const double se = sigma / std::sqrt(jtj);
    EXPECT_NEAR(r.tau_stderr, se, 0.3 * se);
    // ...and the estimate lies within the noise: never beyond 5 standard errors,
    EXPECT_LT(std::abs(r.tau - tau), 5 * se) << "trial " << t;
    if (std::abs(r.tau - tau) < 2 * se) ++inside_2se;
    // The residual variance is the noise variance (chi-square with n - 1 degrees of freedom).
    EXPECT_NEAR(r.ss_res / double(X.size() - 1), sigma * sigma, 0.5 * sigma * sigma);
    EXPECT_LT(r.r2, 1.0);
  }
  gsl_rng_free(rng);
  // ...and within 2 standard errors about 95 % of the time.
  EXPECT_GT(inside_2se, int(0.90 * trials));
}

TEST(Fit, R2IsOneMinusResidualOverTotal) {
  const auto X = sliceCentres(50);
  const double tv = 0.1;
  auto C = synthetic(X, tv, 1.5, 20);
  C[10] += 0.05;
  const auto r = poresph::fitTau(X, C, tv);
  double mean = 0, tot = 0, res = 0;
  for (double c : C) mean += c / C.size();
  for (std::size_t i = 0; i < C.size(); ++i) {
    tot += (C[i] - mean) * (C[i] - mean);
    res += std::pow(C[i] - poresph::slabConcentration(X[i], tv, r.tau), 2);
  }
  EXPECT_NEAR(r.ss_tot, tot, 1e-12 * tot);
  EXPECT_NEAR(r.ss_res, res, 1e-12);
  EXPECT_NEAR(r.r2, 1.0 - res / tot, 1e-12);
  // tau minimises SS_res: moving it either way increases it.
  for (double f : {1.0 - 1e-4, 1.0 + 1e-4}) {
    double s = 0;
    for (std::size_t i = 0; i < C.size(); ++i) s += std::pow(C[i] - poresph::slabConcentration(X[i], tv, r.tau * f), 2);
    EXPECT_GT(s, res);
  }
}

TEST(Fit, RefusesUnusableInput) {
  const auto X = sliceCentres(10);
  const auto C = synthetic(X, 0.1, 1.2, 20);
  EXPECT_THROW(poresph::fitTau(X, C, 0.0), std::invalid_argument);
  EXPECT_THROW(poresph::fitTau(X, C, NAN), std::invalid_argument);
  EXPECT_THROW(poresph::fitTau(X, std::vector<double>(9, 0.5), 0.1), std::invalid_argument);
  EXPECT_THROW(poresph::fitTau({0.5}, {0.5}, 0.1), std::invalid_argument);
  auto bad = C;
  bad[3] = NAN;
  EXPECT_THROW(poresph::fitTau(X, bad, 0.1), std::invalid_argument);
  poresph::FitSettings s;
  s.terms = 0;
  EXPECT_THROW(poresph::fitTau(X, C, 0.1, s), std::invalid_argument);
}
