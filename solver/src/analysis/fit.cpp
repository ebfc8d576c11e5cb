// One-parameter least-squares fit of eq. 12 to a profile (see fit.hpp).
#include "poresph/fit.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace poresph {
namespace {

// ln tau is clamped to this range inside the model: beyond it exp(-k^2 pi^2 T_v / tau) underflows
// or is 1 to double precision, and the clamp keeps the Jacobian finite (it is 0 outside).
constexpr double kMinLogTau = -13.8;  // tau ~ 1e-6
constexpr double kMaxLogTau = 13.8;   // tau ~ 1e6

struct Data {
  const std::vector<double>* X;
  const std::vector<double>* C;
  double tv;
  int terms;
};

bool clamped(double p) { return p < kMinLogTau || p > kMaxLogTau; }
double tauOf(double p) { return std::exp(std::clamp(p, kMinLogTau, kMaxLogTau)); }

int residuals(const gsl_vector* x, void* params, gsl_vector* f) {
  const auto& d = *static_cast<const Data*>(params);
  const double tau = tauOf(gsl_vector_get(x, 0));
  for (std::size_t i = 0; i < d.X->size(); ++i)
    gsl_vector_set(f, i, slabConcentration((*d.X)[i], d.tv, tau, d.terms) - (*d.C)[i]);
  return GSL_SUCCESS;
}

int jacobian(const gsl_vector* x, void* params, gsl_matrix* J) {
  const auto& d = *static_cast<const Data*>(params);
  const double p = gsl_vector_get(x, 0);
  const double tau = tauOf(p);
  for (std::size_t i = 0; i < d.X->size(); ++i) {
    // d r / d ln tau = tau * d C / d tau
    const double dp = clamped(p) ? 0.0 : tau * slabConcentrationDtau((*d.X)[i], d.tv, tau, d.terms);
    gsl_matrix_set(J, i, 0, dp);
  }
  return GSL_SUCCESS;
}

double sumOfSquares(const Data& d, double tau) {
  double s = 0.0;
  for (std::size_t i = 0; i < d.X->size(); ++i) {
    const double r = slabConcentration((*d.X)[i], d.tv, tau, d.terms) - (*d.C)[i];
    s += r * r;
  }
  return s;
}

// The best ln tau on a geometric grid from 0.05 to 1e4: the trust region then only refines,
// so a profile far from tau = 1 cannot trap it in a flat region of the model.
double scanStart(const Data& d) {
  constexpr int kSteps = 96;
  const double lo = std::log(0.05), hi = std::log(1e4);
  double best_p = 0.0, best_s = HUGE_VAL;
  for (int s = 0; s <= kSteps; ++s) {
    const double p = lo + (hi - lo) * s / kSteps;
    const double ss = sumOfSquares(d, std::exp(p));
    if (ss < best_s) best_s = ss, best_p = p;
  }
  return best_p;
}

// GSL's default handler aborts the process; the fit reports failures through its status instead.
struct GslHandlerOff {
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  ~GslHandlerOff() { gsl_set_error_handler(previous); }
};

}  // namespace

void validateFitSettings(const FitSettings& s) {
  if (s.terms < 1 || s.terms > 10000)
    throw std::invalid_argument("fit: terms must be in 1..10000 (got " + std::to_string(s.terms) +
                                "; the series of eq. 12 converges within a few dozen)");
  if (!(s.xtol > 0.0) || !(s.gtol > 0.0)) throw std::invalid_argument("fit: xtol and gtol must be > 0");
  if (s.max_iterations < 1) throw std::invalid_argument("fit: max_iterations must be >= 1");
}

FitResult fitTau(const std::vector<double>& X, const std::vector<double>& C, double tv, const FitSettings& settings) {
  validateFitSettings(settings);
  if (!std::isfinite(tv) || tv <= 0.0)
    throw std::invalid_argument("fit: T_v must be finite and > 0 (got " + std::to_string(tv) + ")");
  if (X.size() != C.size())
    throw std::invalid_argument("fit: profile has " + std::to_string(X.size()) + " positions but " +
                                std::to_string(C.size()) + " concentrations");
  if (X.size() < 2) throw std::invalid_argument("fit: profile needs at least 2 points");
  for (std::size_t i = 0; i < X.size(); ++i)
    if (!std::isfinite(X[i]) || !std::isfinite(C[i]))
      throw std::invalid_argument("fit: profile point " + std::to_string(i) + " is not finite");

  Data data{&X, &C, tv, settings.terms};
  const std::size_t n = X.size();

  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residuals;
  fdf.df = jacobian;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = 1;
  fdf.params = &data;

  GslHandlerOff handler_off;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, 1);
  if (!w) throw std::runtime_error("fit: could not allocate the GSL workspace");
  gsl_vector* x0 = gsl_vector_alloc(1);
  gsl_vector_set(x0, 0, scanStart(data));

  int info = 0;
  int status = gsl_multifit_nlinear_init(x0, &fdf, w);
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(std::size_t(settings.max_iterations), settings.xtol, settings.gtol, 0.0,
                                         nullptr, nullptr, &info, w);

  FitResult r;
  r.points = n;
  r.converged = status == GSL_SUCCESS;
  r.iterations = int(gsl_multifit_nlinear_niter(w));
  const double p = gsl_vector_get(gsl_multifit_nlinear_position(w), 0);
  gsl_vector_free(x0);
  gsl_multifit_nlinear_free(w);

  r.tau = tauOf(p);
  r.ss_res = sumOfSquares(data, r.tau);
  double mean = 0.0;
  for (double c : C) mean += c;
  mean /= double(n);
  for (double c : C) r.ss_tot += (c - mean) * (c - mean);
  r.r2 = r.ss_tot > 0.0 ? 1.0 - r.ss_res / r.ss_tot : 0.0;

  double jtj = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double j = slabConcentrationDtau(X[i], tv, r.tau, settings.terms);
    jtj += j * j;
  }
  r.tau_stderr = jtj > 0.0 ? std::sqrt(r.ss_res / double(n - 1) / jtj) : HUGE_VAL;
  return r;
}

FitResult fitTau(const Profile& profile, const FitSettings& settings, const SlabFrame& frame) {
  std::vector<double> X(profile.X.size());
  for (std::size_t i = 0; i < X.size(); ++i) X[i] = frame.X(profile.X[i]);
  return fitTau(X, profile.C, frame.tv(profile.tv), settings);
}

}  // namespace poresph
