#include "linear/pcg.hpp"

#include <cmath>

#include "common/parallel.hpp"

namespace poresph::detail {

Pcg::Pcg(const Operator& op) : op_(op), pre_(op.preconditioner()) {
  const long n = long(op.size());
  r_.setZero(n);
  z_.setZero(n);
  p_.setZero(n);
  q_.setZero(n);
}

Pcg::Result Pcg::solve(double a, double s, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance,
                       int max_iterations) {
  if (max_iterations <= 0) max_iterations = op_.defaultMaxIterations();
  const std::size_t lo = op_.begin(), hi = op_.end();
  const int nt = op_.threads();
  double* xp = x.data();
  double* r = r_.data();
  double* z = z_.data();
  double* p = p_.data();
  double* q = q_.data();
  Result out;
  const double bnorm = std::sqrt(chunkedDot(b.data(), b.data(), lo, hi, nt));
  if (bnorm == 0.0) {
    x.setZero();
    out.converged = true;
    return out;
  }
  pre_->setShift(a, s);
  op_.apply(x, r_, a, s, 1.0, -1.0, &b);
  double rnorm = std::sqrt(chunkedDot(r, r, lo, hi, nt));
  const double threshold = tolerance * bnorm;
  if (rnorm <= threshold) {
    out.residual = rnorm / bnorm;
    out.converged = true;
    return out;
  }
  pre_->apply(r_, z_);
  p_ = z_;
  double rz = chunkedDot(r, z, lo, hi, nt);
  for (int it = 1; it <= max_iterations; ++it) {
    op_.apply(p_, q_, a, s, 0.0, 1.0);
    const double alpha = rz / chunkedDot(p, q, lo, hi, nt);
    forRange(lo, hi, nt, [&](std::size_t i0, std::size_t i1) {
      for (std::size_t i = i0; i < i1; ++i) {
        xp[i] += alpha * p[i];
        r[i] -= alpha * q[i];
      }
    });
    rnorm = std::sqrt(chunkedDot(r, r, lo, hi, nt));
    out.iterations = it;
    if (rnorm <= threshold) break;
    pre_->apply(r_, z_);
    const double rz_new = chunkedDot(r, z, lo, hi, nt), beta = rz_new / rz;
    rz = rz_new;
    forRange(lo, hi, nt, [&](std::size_t i0, std::size_t i1) {
      for (std::size_t i = i0; i < i1; ++i) p[i] = z[i] + beta * p[i];
    });
  }
  out.residual = rnorm / bnorm;
  out.converged = rnorm <= threshold;
  return out;
}

}  // namespace poresph::detail
