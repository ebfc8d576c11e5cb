#pragma once
/// \file tau_rule.hpp
/// The paper's rule for the reported tortuosity (paper section 2.2, METHOD.md section 5): tau is
/// taken where |d tau / d T_v| < 1 and R^2 > 0.95.
///
/// Precisely (this project's reading):
///  - d tau / d T_v at output time i is the backward difference quotient
///    (tau_i - tau_{i-1}) / (T_v,i - T_v,{i-1}), the paper's |Delta tau / Delta T_v|; it is undefined
///    (NaN) at the first output time, where the rule therefore never holds.
///  - The rule holds at i when |slope_i| < max_slope (1) and R^2_i > min_r2 (0.95).
///  - The chosen output time is the first i at which the rule holds at i and at the window - 1
///    output times after it (window = 2 by default: one confirming time, so a tau(T_v) curve that
///    only passes through a flat point, e.g. an extremum, is not taken). tau = tau_i.
///  - If no such i exists, `met` is false and a fallback is chosen and described in `basis`:
///    among output times with R^2 > min_r2 and a defined slope, the one with the smallest |slope|;
///    if there is none, the output time with the largest R^2.
///
/// \code
///   std::vector<poresph::TauSample> series = {{0.1, 1.52, 0.99}, {0.12, 1.53, 0.99}, ...};
///   poresph::TauRuleResult r = poresph::applyTauRule(series);
///   if (r.met) std::cout << "tau = " << r.tau << " at T_v = " << r.tv << "\n";
/// \endcode
#include <cstddef>
#include <string>
#include <vector>

namespace poresph {

struct TauSample {
  double tv = 0.0;  ///< output time factor
  double tau = 0.0; ///< fitted tau there
  double r2 = 0.0;  ///< R^2 of that fit
};

struct TauRuleSettings {
  double max_slope = 1.0; ///< |d tau / d T_v| must be below this
  double min_r2 = 0.95;   ///< R^2 must be above this
  int window = 2;         ///< consecutive output times at which the rule must hold (>= 1)
};

struct TauRuleResult {
  bool met = false;          ///< the rule held (false: the choice is a fallback)
  std::size_t index = 0;     ///< chosen sample
  double tv = 0.0, tau = 0.0, r2 = 0.0, slope = 0.0; ///< at the chosen sample (slope may be NaN)
  std::vector<double> slopes; ///< per sample: backward d tau / d T_v (NaN at the first)
  std::vector<bool> holds;    ///< per sample: the rule holds there
  std::string basis;          ///< one line: how the sample was chosen
};

/// Throws std::invalid_argument (one line) when the series is empty, its T_v are not strictly
/// increasing, a tau is not finite and positive, an R^2 is not finite, or the settings are unusable.
TauRuleResult applyTauRule(const std::vector<TauSample>& series, const TauRuleSettings& settings = {});

/// Throws std::invalid_argument unless max_slope > 0, min_r2 is finite and window >= 1.
void validateTauRuleSettings(const TauRuleSettings& settings);

}  // namespace poresph
