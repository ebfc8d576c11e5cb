#pragma once
/// \file slab_solution.hpp
/// The analytic 1-D solution the profiles are fitted to (METHOD.md section 5, paper eq. 12):
/// a slab at C = C_0 at t = 0 with C = 0 on both faces,
///   C(X, T_v)/C_0 = 2 sum_{k=1..terms} (1 - cos k pi)/(k pi) sin(k pi X) exp(-k^2 pi^2 T_v / tau).
/// With tau = 1 it is eq. 11, the free-solution (n = 1) case.
///
/// SlabFrame places that slab in the profile's coordinates X = x/L, T_v = D_e t/L^2: its C = 0
/// faces at X = start and X = start + length, and its free diffusivity at `diffusivity` x D_e.
/// The default frame is METHOD.md's literal one (faces at 0 and L, free diffusivity D_e).
/// analyse() by default puts the faces on the innermost held boundary planes, where the discrete
/// operator holds C = 0, and the free diffusivity at the operator's own, M D_e (kernel.hpp's
/// latticeSecondMoment): METHOD.md section 4 as amended, docs/SPHDIFF.md.
///
/// \code
///   double c = poresph::slabConcentration(0.5, 0.05);          // tau = 1, 20 terms
///   double d = poresph::slabConcentration(0.5, 0.2, 1.7, 50);  // tau = 1.7, 50 terms
///   poresph::SlabFrame held{-0.5 / 88, 89.0 / 88, 1.02};       // faces dx/2 outside, N = 88
///   double e = poresph::slabConcentration(held, 0.5, 0.2, 1.7);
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

/// The slab's faces at X = start and X = start + length, in units of the column length L, and
/// its free diffusivity in units of D_e.
struct SlabFrame {
  double start = 0.0;
  double length = 1.0;
  double diffusivity = 1.0;
  /// Position factor within the slab of a profile point at X = x/L.
  double X(double x_over_L) const { return (x_over_L - start) / length; }
  /// The slab's own time factor (diffusivity D_e) t / (length L)^2 of a profile at T_v = D_e t / L^2.
  double tv(double tv_of_L) const { return tv_of_L * diffusivity / (length * length); }
};

/// C/C_0 of the slab placed by `frame`, at the profile coordinates X = x/L and T_v = D_e t / L^2.
inline double slabConcentration(const SlabFrame& frame, double X, double tv, double tau = 1.0,
                                int terms = kDefaultSeriesTerms) {
  return slabConcentration(frame.X(X), frame.tv(tv), tau, terms);
}

}  // namespace poresph
