#pragma once
/// \file kernel.hpp
/// The cubic B-spline smoothing kernel of METHOD.md section 3 (support 2h) in 1, 2 and 3 dimensions:
///   W(q) = sigma_d / h^d * { 1 - 1.5 q^2 + 0.75 q^3 (0 <= q < 1); 0.25 (2 - q)^3 (1 <= q < 2); 0 },
///   q = r / h, sigma_1 = 2/3, sigma_2 = 10/(7 pi), sigma_3 = 1/pi.
/// The diffusion operator uses F(r) = -(1/r) dW/dr >= 0, which the lattice second moment
/// sum_j V_j F(r_j) (r_j)_a (r_j)_b = delta_ab (exact in the continuum) ties to D nabla^2 C.
///
/// \code
///   poresph::CubicSpline k(3, 2e-4);   // 3-D, h = 0.2 mm
///   double w = k.W(1e-4), g = k.dWdr(1e-4), f = k.F(1e-4);
/// \endcode
#include <cmath>
#include <stdexcept>
#include <string>

#include "poresph/stencil.hpp"  // kSupportTolerance

namespace poresph {

/// sigma_d, the normalisation of the cubic spline in d = 1, 2, 3 dimensions.
inline double cubicSplineSigma(int dim) {
  const double pi = 3.14159265358979323846;
  switch (dim) {
    case 1: return 2.0 / 3.0;
    case 2: return 10.0 / (7.0 * pi);
    case 3: return 1.0 / pi;
    default: throw std::invalid_argument("kernel dim = " + std::to_string(dim) + " must be 1, 2 or 3");
  }
}

class CubicSpline {
 public:
  CubicSpline(int dim, double h) : dim_(dim), h_(h) {
    if (!(h > 0.0) || !std::isfinite(h))
      throw std::invalid_argument("kernel h must be positive and finite");
    double hd = 1.0;
    for (int a = 0; a < dim; ++a) hd *= h;
    norm_ = cubicSplineSigma(dim) / hd;
  }
  int dim() const { return dim_; }
  double h() const { return h_; }
  double support() const { return 2.0 * h_; }

  double W(double r) const {
    const double q = r / h_;
    if (q < 1.0) return norm_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    if (q < 2.0) return norm_ * 0.25 * (2.0 - q) * (2.0 - q) * (2.0 - q);
    return 0.0;
  }
  double dWdr(double r) const {
    const double q = r / h_;
    if (q < 1.0) return norm_ / h_ * (-3.0 * q + 2.25 * q * q);
    if (q < 2.0) return norm_ / h_ * (-0.75 * (2.0 - q) * (2.0 - q));
    return 0.0;
  }
  /// F(r) = -(1/r) dW/dr, for r > 0.
  double F(double r) const { return -dWdr(r) / r; }

 private:
  int dim_;
  double h_;
  double norm_;
};

/// The pair coefficient of the diffusion operator (METHOD.md section 3, paper eq. 6): 4 D_i D_j /
/// (D_i + D_j), twice the harmonic mean, so that interfaces between diffusivities are exact.
inline double pairDiffusivity(double Di, double Dj) { return 4.0 * Di * Dj / (Di + Dj); }

/// The lattice second moment M = sum_j F(r_j) x_j^2 over the sites of the unit cubic lattice
/// (spacing 1, volume 1) around one site, for h = h_factor (in units of the spacing): in a
/// particle set on the dx lattice the operator diffuses a smooth field with M D, not D
/// (M = 1.0131 in 2-D, 1.0200 in 3-D at h = dx; tests/solver/test_kernel.cpp). Pairs at r >= 2h
/// do not interact, as in the operator.
inline double latticeSecondMoment(int dim, double h_factor) {
  const CubicSpline k(dim, h_factor);
  const int R = int(std::ceil(2.0 * h_factor));
  const double lim = k.support() * (1.0 - kSupportTolerance);
  double m = 0.0;
  for (int z = (dim == 3 ? -R : 0); z <= (dim == 3 ? R : 0); ++z)
    for (int y = (dim >= 2 ? -R : 0); y <= (dim >= 2 ? R : 0); ++y)
      for (int x = -R; x <= R; ++x) {
        const double r = std::sqrt(double(x * x + y * y + z * z));
        if (r > 0.0 && r < lim) m += k.F(r) * double(x * x);
      }
  return m;
}

}  // namespace poresph
