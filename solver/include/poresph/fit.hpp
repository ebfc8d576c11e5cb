#pragma once
/// \file fit.hpp
/// One-parameter least-squares fit of the analytic slab solution (paper eq. 12, slab_solution.hpp)
/// to a slice-averaged profile: finds tau > 0 minimising sum_i (C_i - C_model(X_i, T_v; tau))^2,
/// and reports R^2 = 1 - SS_res / SS_tot (METHOD.md section 5).
///
/// The fit runs in p = ln tau, so tau stays positive without bounds, with GSL's trust-region
/// nonlinear least squares (gsl_multifit_nlinear_trust). A coarse scan of ln tau seeds it, so the
/// minimum found is the global one of this one-dimensional problem. GSL's error handler is
/// switched off during the call (failures come back as `converged = false`), which touches
/// GSL's global state: do not run fits concurrently with other GSL code that relies on it.
///
/// \code
///   poresph::FitResult f = poresph::fitTau(profile.X, profile.C, profile.tv);   // 20 terms
///   poresph::FitSettings s; s.terms = 50;
///   poresph::FitResult g = poresph::fitTau(profile, s);
///   std::cout << f.tau << " R^2 = " << f.r2 << "\n";
/// \endcode
#include <cstddef>
#include <vector>

#include "poresph/slab_solution.hpp"
#include "poresph/transient.hpp"

namespace poresph {

struct FitSettings {
  int terms = kDefaultSeriesTerms; ///< series terms k = 1..terms of eq. 12 (1 to 10,000)
  double xtol = 1e-12;             ///< GSL step test on ln tau
  double gtol = 1e-14;             ///< GSL gradient test
  int max_iterations = 200;
};

struct FitResult {
  double tau = 0.0;        ///< fitted tortuosity
  double r2 = 0.0;         ///< 1 - SS_res/SS_tot; 0 by convention when SS_tot = 0 (a flat profile)
  double ss_res = 0.0;     ///< sum of squared residuals at tau
  double ss_tot = 0.0;     ///< sum of squared deviations of C from its mean
  double tau_stderr = 0.0; ///< standard error of tau from the Jacobian and the residual variance
  int iterations = 0;      ///< trust-region iterations after the scan
  bool converged = false;  ///< GSL reported convergence (false: hit max_iterations or no progress)
  std::size_t points = 0;  ///< profile points used
};

/// Throws std::invalid_argument (one line) when tv <= 0 or not finite, X and C differ in length,
/// fewer than 2 points, a non-finite value, or terms < 1.
FitResult fitTau(const std::vector<double>& X, const std::vector<double>& C, double tv,
                 const FitSettings& settings = {});

/// Fits the slab placed by `frame` (slab_solution.hpp) to the profile: X and T_v are mapped into
/// the slab's own coordinates first, so tau is the slab's tortuosity whatever the frame.
FitResult fitTau(const Profile& profile, const FitSettings& settings = {}, const SlabFrame& frame = {});

/// Throws std::invalid_argument unless settings are usable (terms >= 1, positive tolerances and
/// iteration cap): lets a caller refuse bad settings before a long simulation.
void validateFitSettings(const FitSettings& settings);

}  // namespace poresph
