// The paper's rule for the reported tau (see tau_rule.hpp for the exact reading).
#include "poresph/tau_rule.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/validate.hpp"

namespace poresph {
using detail::num;

void validateTauRuleSettings(const TauRuleSettings& s) {
  if (!(s.max_slope > 0.0) || !std::isfinite(s.max_slope))
    throw std::invalid_argument("tau rule: max_slope must be finite and > 0 (got " + num(s.max_slope) + ")");
  if (!std::isfinite(s.min_r2)) throw std::invalid_argument("tau rule: min_r2 must be finite");
  if (s.window < 1) throw std::invalid_argument("tau rule: window must be >= 1 (got " + num(s.window) + ")");
}

TauRuleResult applyTauRule(const std::vector<TauSample>& series, const TauRuleSettings& settings) {
  validateTauRuleSettings(settings);
  if (series.empty()) throw std::invalid_argument("tau rule: the series of fitted tau is empty");
  for (std::size_t i = 0; i < series.size(); ++i) {
    const TauSample& s = series[i];
    if (!std::isfinite(s.tv) || (i > 0 && !(s.tv > series[i - 1].tv)))
      throw std::invalid_argument("tau rule: output times must be finite and strictly increasing (T_v = " +
                                  num(s.tv) + " at index " + std::to_string(i) + ")");
    if (!std::isfinite(s.tau) || s.tau <= 0.0)
      throw std::invalid_argument("tau rule: tau at T_v = " + num(s.tv) + " is not finite and positive");
    if (!std::isfinite(s.r2)) throw std::invalid_argument("tau rule: R^2 at T_v = " + num(s.tv) + " is not finite");
  }

  const std::size_t n = series.size();
  TauRuleResult r;
  r.slopes.assign(n, std::numeric_limits<double>::quiet_NaN());
  r.holds.assign(n, false);
  for (std::size_t i = 1; i < n; ++i) {
    r.slopes[i] = (series[i].tau - series[i - 1].tau) / (series[i].tv - series[i - 1].tv);
    r.holds[i] = std::abs(r.slopes[i]) < settings.max_slope && series[i].r2 > settings.min_r2;
  }

  const std::size_t w = std::size_t(settings.window);
  bool found = false;
  for (std::size_t i = 1; !found && i + w <= n; ++i) {
    bool all = true;
    for (std::size_t j = i; j < i + w; ++j) all = all && r.holds[j];
    if (all) found = true, r.index = i;
  }

  const std::string rule = "|dtau/dTv| < " + num(settings.max_slope) + " and R^2 > " + num(settings.min_r2);
  if (found) {
    r.met = true;
    r.basis = "rule: first output time where " + rule + " holds at " + std::to_string(w) +
              " consecutive output time(s)";
  } else {
    // Fallback 1: the flattest point among the well-fitted ones; fallback 2: the best fit.
    bool any = false;
    for (std::size_t i = 1; i < n; ++i)
      if (series[i].r2 > settings.min_r2 && (!any || std::abs(r.slopes[i]) < std::abs(r.slopes[r.index])))
        any = true, r.index = i;
    if (any) {
      r.basis = "fallback: rule (" + rule + ") never met; smallest |dtau/dTv| among output times with R^2 > " +
                num(settings.min_r2);
    } else {
      r.index = 0;
      for (std::size_t i = 1; i < n; ++i)
        if (series[i].r2 > series[r.index].r2) r.index = i;
      r.basis = n == 1 ? "fallback: a single output time, dtau/dTv undefined"
                       : "fallback: rule (" + rule + ") never met and no R^2 > " + num(settings.min_r2) +
                             "; output time with the largest R^2";
    }
  }
  r.tv = series[r.index].tv;
  r.tau = series[r.index].tau;
  r.r2 = series[r.index].r2;
  r.slope = r.slopes[r.index];
  return r;
}

}  // namespace poresph
