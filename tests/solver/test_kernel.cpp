// Kernel normalisation, the continuum and lattice second moments, and the operator on a quadratic.
//
// Why the second moment: with K = 2D (uniform D) the operator is
//   dC_i/dt = 2D sum_j V_j F(r_ij) (C_j - C_i),  F = -(1/r) dW/dr >= 0.
// Taylor-expanding C_j about x_i, the first-order term cancels on a symmetric neighbourhood and
//   dC_i/dt = D sum_ab M_ab d_a d_b C,   M_ab = sum_j V_j F(r_ij) r_a r_b   (r = x_j - x_i).
// So the operator is D nabla^2 C exactly when M_ab = delta_ab. In the continuum
//   M_aa = (1/d) int F r^2 dV = -(1/d) int r W'(r) dV = int W dV = 1   (integration by parts),
// and on a cubic lattice M_ab = M delta_ab by symmetry, with M -> 1 as h/dx grows.
#include <gtest/gtest.h>
#include <gsl/gsl_integration.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "discretisation/general_operator.hpp"
#include "lattice_column.hpp"
#include "poresph/kernel.hpp"

namespace {

const double kPi = 3.14159265358979323846;

/// Surface of the unit sphere in d dimensions times r^(d-1).
double shell(int d, double r) { return d == 1 ? 2.0 : d == 2 ? 2.0 * kPi * r : 4.0 * kPi * r * r; }

double integrate(const std::function<double(double)>& f, double a, double b) {
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
  gsl_function g;
  g.function = [](double x, void* p) { return (*static_cast<const std::function<double(double)>*>(p))(x); };
  g.params = const_cast<std::function<double(double)>*>(&f);
  double result = 0.0, error = 0.0;
  gsl_integration_qag(&g, a, b, 1e-13, 1e-13, 1000, GSL_INTEG_GAUSS61, w, &result, &error);
  gsl_integration_workspace_free(w);
  return result;
}

/// M_ab of the cubic lattice of spacing 1 around a site, kernel h = h_factor.
std::array<std::array<double, 3>, 3> latticeMoment(int d, double h_factor) {
  const poresph::CubicSpline k(d, h_factor);
  std::array<std::array<double, 3>, 3> m{};
  const int R = int(std::ceil(2.0 * h_factor));
  for (int z = (d == 3 ? -R : 0); z <= (d == 3 ? R : 0); ++z)
    for (int y = -R; y <= R; ++y)
      for (int x = -R; x <= R; ++x) {
        const std::array<double, 3> r{double(x), double(y), double(z)};
        const double dist = std::sqrt(x * x + y * y + z * z);
        if (dist == 0.0 || dist >= 2.0 * h_factor) continue;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) m[a][b] += k.F(dist) * r[a] * r[b];
      }
  return m;
}

}  // namespace

TEST(Kernel, NormalisedInOneTwoThreeDimensions) {
  for (int d = 1; d <= 3; ++d) {
    const poresph::CubicSpline k(d, 0.37);
    const double total = integrate([&](double r) { return k.W(r) * shell(d, r); }, 0.0, 2.0 * 0.37);
    EXPECT_NEAR(total, 1.0, 1e-10) << "d = " << d;
  }
}

TEST(Kernel, DerivativeMatchesFiniteDifferenceAndVanishesAtSupport) {
  for (int d = 1; d <= 3; ++d) {
    const poresph::CubicSpline k(d, 2e-4);
    for (double q : {0.1, 0.5, 0.99, 1.01, 1.5, 1.9}) {
      const double r = q * 2e-4, e = 1e-9;
      EXPECT_NEAR(k.dWdr(r), (k.W(r + e) - k.W(r - e)) / (2 * e), 1e-6 * std::abs(k.dWdr(r))) << d << " " << q;
      EXPECT_LT(k.dWdr(r), 0.0);
    }
    EXPECT_EQ(k.dWdr(4e-4), 0.0);
    EXPECT_EQ(k.W(4e-4), 0.0);
  }
  EXPECT_THROW(poresph::CubicSpline(4, 1.0), std::invalid_argument);
  EXPECT_THROW(poresph::CubicSpline(3, 0.0), std::invalid_argument);
}

TEST(Kernel, ContinuumSecondMomentIsOne) {
  for (int d = 1; d <= 3; ++d) {
    const poresph::CubicSpline k(d, 0.37);
    const double m = integrate([&](double r) { return k.F(r) * r * r * shell(d, r); }, 0.0, 2.0 * 0.37) / d;
    EXPECT_NEAR(m, 1.0, 1e-10) << "d = " << d;
  }
}

TEST(Kernel, LatticeSecondMomentIsIsotropicAndNearOne) {
  // Measured: M(h = dx) = 1.01310 (2-D), 1.02004 (3-D); M(h = 2 dx) = 0.99910 (2-D), 0.99995 (3-D).
  for (int d = 2; d <= 3; ++d)
    for (double hf : {1.0, 1.5, 2.0}) {
      const auto m = latticeMoment(d, hf);
      for (int a = 0; a < d; ++a) {
        EXPECT_NEAR(m[a][a], m[0][0], 1e-12);
        for (int b = 0; b < d; ++b)
          if (a != b) EXPECT_NEAR(m[a][b], 0.0, 1e-12);
      }
      std::printf("lattice second moment d = %d, h = %.1f dx: M = %.6f\n", d, hf, m[0][0]);
      EXPECT_NEAR(m[0][0], 1.0, hf == 1.0 ? 0.025 : hf == 1.5 ? 0.012 : 1e-3) << "d = " << d << " h/dx = " << hf;
    }
}

TEST(Operator, QuadraticFieldGivesDTimesMTimesLaplacian) {
  // C = x^2 + 2 y^2 + 3 z^2 (in units of dx): the Taylor series stops, so at an interior particle
  // A C + b = D_e M nabla^2 C = 12 D_e M / dx^2 to round-off, for a heterogeneity-free lattice.
  for (int d = 2; d <= 3; ++d) {
    const double dx = 1e-4, D = 1e-9;
    const auto set = poresph::test::latticeColumn(d, {9, 9, 9}, dx, d - 1);
    std::vector<bool> dynamic(set.size());
    std::vector<double> c(set.size());
    for (std::size_t i = 0; i < set.size(); ++i) {
      dynamic[i] = set.kind[i] == poresph::Kind::Fluid;
      const auto& x = set.position[i];
      const double u = x[0] / dx - 4.5, v = x[1] / dx - 4.5, w = d == 3 ? x[2] / dx - 4.5 : 0.0;
      c[i] = u * u + 2 * v * v + 3 * w * w;
    }
    const auto sys = poresph::detail::buildSphSystem(set, dynamic, c, D, dx, 1);
    Eigen::VectorXd cv(sys.A.rows());
    for (long r = 0; r < cv.size(); ++r) cv[r] = c[sys.particle[std::size_t(r)]];
    const Eigen::VectorXd f = sys.A * cv + sys.b;
    const double M = latticeMoment(d, 1.0)[0][0];
    const double lap = d == 3 ? 12.0 : 6.0;
    int checked = 0;
    for (long r = 0; r < cv.size(); ++r) {
      const auto& x = set.position[sys.particle[std::size_t(r)]];
      const int i = int(x[0] / dx), j = int(x[1] / dx), k = int(x[2] / dx);
      if (i == 4 && j == 4 && (d == 2 || k == 4)) {
        EXPECT_NEAR(f[r] * dx * dx / D, lap * M, 1e-9) << "d = " << d;
        ++checked;
      }
    }
    EXPECT_EQ(checked, 1);
  }
}
