#pragma once
/// \file slab_solution.hpp
/// The analytic 1-D solution the profiles are fitted to (METHOD.md section 5, paper eq. 12):
/// a slab at C = C_0 at t = 0 with C = 0 on both faces,
///   C(X, T_v)/C_0 = 2 sum_{k=1..terms} (1 - cos k pi)/(k pi) sin(k pi X) exp(-k^2 pi^2 T_v / tau).
/// With tau = 1 it is eq. 11, the free-solution (n = 1) case.
///
/// \code
///   double c = poresph::slabConcentration(0.5, 0.05);          // tau = 1, 20 terms
///   double d = poresph::slabConcentration(0.5, 0.2, 1.7, 50);  // tau = 1.7, 50 terms
/// \endcode
#include <cmath>

namespace poresph {

inline constexpr int kDefaultSeriesTerms = 20;

/// C/C_0 at position factor X = x/L and time factor T_v = D_e t / L^2.
inline double slabConcentration(double X, double tv, double tau = 1.0, int terms = kDefaultSeriesTerms) {
  const double pi = 3.14159265358979323846;
  double c = 0.0;
  for (int k = 1; k <= terms; k += 2) {  // (1 - cos k pi) vanishes for even k
    const double kpi = k * pi;
    c += 4.0 / kpi * std::sin(kpi * X) * std::exp(-kpi * kpi * tv / tau);
  }
  return c;
}

/// d C / d tau at (X, T_v): the Jacobian of the one-parameter fit.
inline double slabConcentrationDtau(double X, double tv, double tau, int terms = kDefaultSeriesTerms) {
  const double pi = 3.14159265358979323846;
  double d = 0.0;
  for (int k = 1; k <= terms; k += 2) {
    const double kpi = k * pi;
    const double a = kpi * kpi * tv;
    d += 4.0 / kpi * std::sin(kpi * X) * std::exp(-a / tau) * a / (tau * tau);
  }
  return d;
}

}  // namespace poresph
