#pragma once
// Test helper: the least-squares tau of one profile against eq. 12, by golden-section search on
// the sum of squared residuals over tau in [0.5, 4] (the project's fit is GSL's, in fit.cpp; this
// independent one keeps the solver tests free of it).
#include <cmath>

#include "poresph/slab_solution.hpp"
#include "poresph/transient.hpp"

namespace poresph::test {

inline double goldenTau(const Profile& p) {
  auto ss = [&](double tau) {
    double s = 0.0;
    for (std::size_t k = 0; k < p.X.size(); ++k) {
      const double r = p.C[k] - slabConcentration(p.X[k], p.tv, tau);
      s += r * r;
    }
    return s;
  };
  double a = 0.5, b = 4.0;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 100; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (ss(c) < ss(d))
      b = d;
    else
      a = c;
  }
  return 0.5 * (a + b);
}

}  // namespace poresph::test
