#include "lattice_pcg.hpp"

#include <cmath>

#include <omp.h>

namespace poresph::detail {

namespace {
/// fn(i0, i1) on one contiguous piece of [begin, end) per thread.
template <class Fn>
void forRange(std::size_t begin, std::size_t end, int threads, Fn&& fn) {
  const std::size_t len = end > begin ? end - begin : 0;
  const int nt = len < 40000 ? 1 : threads;
#pragma omp parallel num_threads(nt)
  {
    const std::size_t id = std::size_t(omp_get_thread_num()), n = std::size_t(omp_get_num_threads());
    fn(begin + len * id / n, begin + len * (id + 1) / n);
  }
}
}  // namespace

LatticePcg::LatticePcg(const LatticeOperator& op, MultigridSettings settings) : op_(op), mg_(op, settings) {
  const long n = long(op.sites());
  r_.setZero(n);
  z_.setZero(n);
  p_.setZero(n);
  q_.setZero(n);
}

LatticePcg::Result LatticePcg::solve(double a, double s, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                     double tolerance, int max_iterations) {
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
  mg_.setShift(a, s);
  op_.apply(x, r_, a, s, 1.0, -1.0, &b);
  double rnorm = std::sqrt(chunkedDot(r, r, lo, hi, nt));
  const double threshold = tolerance * bnorm;
  if (rnorm <= threshold) {
    out.residual = rnorm / bnorm;
    out.converged = true;
    return out;
  }
  mg_.apply(r_, z_);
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
    mg_.apply(r_, z_);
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
