// tau_powerfit: fits the paper's Fig. 11 relation tau = n^(1-b) (tau = (a n^(1-b))^c with a = c = 1)
// to porosity-tortuosity pairs, by GSL nonlinear least squares on tau, and cross-checks it with
// GSL's linear fit through the origin of ln tau = (1-b) ln n.
//
//   printf '0.45,1.9\n0.60,1.5\n' | tau_powerfit
//   b = 1.80...            (written as gnuplot assignments, so a plot script can `load` the output)
//
// Input on stdin: "n,tau" per line; lines that do not parse, and pairs with n outside (0, 1) or tau
// not finite and positive (e.g. an unconnected medium), are skipped and counted.
// Output: b, its standard error b_se (from the Jacobian, scaled by the residual variance), R^2 of
// tau, the point count, and b_log, b_log_se of the log-linear fit. Exit 2 on fewer than 2 points.
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Data {
  std::vector<double> n, tau;
};

int residuals(const gsl_vector* x, void* p, gsl_vector* f) {
  const auto& d = *static_cast<const Data*>(p);
  const double b = gsl_vector_get(x, 0);
  for (std::size_t i = 0; i < d.n.size(); ++i) gsl_vector_set(f, i, std::pow(d.n[i], 1.0 - b) - d.tau[i]);
  return GSL_SUCCESS;
}

int jacobian(const gsl_vector* x, void* p, gsl_matrix* J) {
  const auto& d = *static_cast<const Data*>(p);
  const double b = gsl_vector_get(x, 0);
  for (std::size_t i = 0; i < d.n.size(); ++i)
    gsl_matrix_set(J, i, 0, -std::log(d.n[i]) * std::pow(d.n[i], 1.0 - b));
  return GSL_SUCCESS;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) {
    std::cout << "usage: tau_powerfit < pairs.csv   (lines 'n,tau'; prints b, b_se, r2, n_points, b_log, b_log_se)\n";
    return std::string(argv[1]) == "--help" ? 0 : 2;
  }
  gsl_set_error_handler_off();
  Data d;
  int skipped = 0;
  std::string line;
  while (std::getline(std::cin, line)) {
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream ss(line);
    double n = 0, tau = 0;
    if (!(ss >> n >> tau) || !(n > 0.0 && n < 1.0) || !std::isfinite(tau) || !(tau > 0.0)) {
      ++skipped;
      continue;
    }
    d.n.push_back(n);
    d.tau.push_back(tau);
  }
  const std::size_t N = d.n.size();
  if (N < 2) {
    std::cerr << "tau_powerfit: need at least 2 valid (n, tau) pairs, got " << N << '\n';
    return 2;
  }

  // Log-linear fit through the origin: ln tau = c1 ln n, c1 = 1 - b; also the starting point.
  std::vector<double> x(N), y(N);
  for (std::size_t i = 0; i < N; ++i) x[i] = std::log(d.n[i]), y[i] = std::log(d.tau[i]);
  double c1 = 0, cov11 = 0, sumsq_log = 0;
  gsl_fit_mul(x.data(), 1, y.data(), 1, N, &c1, &cov11, &sumsq_log);

  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residuals;
  fdf.df = jacobian;
  fdf.n = N;
  fdf.p = 1;
  fdf.params = &d;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, N, 1);
  gsl_vector* b0 = gsl_vector_alloc(1);
  gsl_vector_set(b0, 0, 1.0 - c1);
  gsl_multifit_nlinear_init(b0, &fdf, w);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(200, 1e-12, 1e-12, 1e-12, nullptr, nullptr, &info, w);
  const double b = gsl_vector_get(gsl_multifit_nlinear_position(w), 0);
  double chisq = 0;
  gsl_blas_ddot(gsl_multifit_nlinear_residual(w), gsl_multifit_nlinear_residual(w), &chisq);
  gsl_matrix* cov = gsl_matrix_alloc(1, 1);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, cov);
  const double b_se = std::sqrt(gsl_matrix_get(cov, 0, 0) * chisq / double(N > 1 ? N - 1 : 1));

  double mean = 0, sst = 0;
  for (double t : d.tau) mean += t / double(N);
  for (double t : d.tau) sst += (t - mean) * (t - mean);

  std::printf("b = %.6f\nb_se = %.6f\nr2 = %.6f\nn_points = %zu\nn_skipped = %d\nb_log = %.6f\nb_log_se = %.6f\n", b,
              b_se, sst > 0 ? 1.0 - chisq / sst : 0.0, N, skipped, 1.0 - c1, std::sqrt(cov11));
  std::printf("fit_status = \"%s\"\n", gsl_strerror(status));
  gsl_matrix_free(cov);
  gsl_vector_free(b0);
  gsl_multifit_nlinear_free(w);
  return status == GSL_SUCCESS ? 0 : 1;
}
