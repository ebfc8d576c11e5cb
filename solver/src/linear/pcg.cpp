#include "linear/pcg.hpp"

#include <utility>

#include <cmath>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/parallel.hpp"
#include "common/team.hpp"
#include "poresph/discretisation.hpp"

namespace poresph::detail {

Pcg::Pcg(const Operator& op) : Pcg(op, op.preconditioner()) {}

Pcg::Pcg(const Operator& op, std::unique_ptr<Preconditioner> pre) : op_(op), pre_(std::move(pre)) {
  const long n = long(op.size());
  z_.setZero(n);
  p_.setZero(n);
}

template <class Run>
Pcg::Result Pcg::solo(Run&& run) {
  Result out;
  watch_ = cancel_;
  Team(op_.threads()).run([&](const Member& m) {
    const Result r = run(m);
    if (m.leader()) out = r;
  });
  watch_ = nullptr;
  if (cancelled_) throw Cancelled("CG solve cancelled at iteration " + std::to_string(out.iterations));
  if (!failure_.empty()) throw std::runtime_error(failure_);
  return out;
}

Pcg::Result Pcg::solve(double a, double s, Eigen::VectorXd&& b, Eigen::VectorXd& x, double tolerance,
                       int max_iterations) {
  r_.swap(b);
  struct SwapBack {  // b gets the final residual back, also when the solve throws
    Eigen::VectorXd& r;
    Eigen::VectorXd& b;
    ~SwapBack() { r.swap(b); }
  } swap_back{r_, b};
  return solo([&](const Member& m) { return iterate(m, a, s, nullptr, x, tolerance, max_iterations); });
}

Pcg::Result Pcg::solve(double a, double s, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance,
                       int max_iterations) {
  return solo([&](const Member& m) { return solve(m, a, s, b, x, tolerance, max_iterations); });
}

Pcg::Result Pcg::solve(const Member& m, double a, double s, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                       double tolerance, int max_iterations) {
  if (m.leader() && r_.size() != b.size()) r_.setZero(b.size());
  m.sync();
  return iterate(m, a, s, &b, x, tolerance, max_iterations);
}

Pcg::Result Pcg::iterate(const Member& m, double a, double s, const Eigen::VectorXd* bp, Eigen::VectorXd& x,
                         double tolerance, int max_iterations) {
  // Every member runs the same iteration on its pieces, and every dot product gives each member
  // the same value, so all take the same branches and return the same result.
  if (max_iterations <= 0) max_iterations = op_.defaultMaxIterations();
  const std::size_t lo = 0, hi = op_.size();
  Result out;
  if (m.leader()) cancelled_ = false;
  // Whether to stop: the leader's reading, so that every member takes the same branch.
  auto stop = [&] {
    if (!watch_) return false;
    if (m.leader()) cancelled_ = watch_->load(std::memory_order_relaxed);
    m.sync();
    return cancelled_;
  };
  const double* b = bp ? bp->data() : r_.data();
  const double bnorm = std::sqrt(m.dot(b, b, lo, hi));
  if (bnorm == 0.0) {
    if (m.leader()) x.setZero();
    m.sync();
    out.converged = true;
    return out;
  }
  if (m.leader()) {
    // An exception must not leave the parallel region: the leader keeps it for the caller.
    failure_.clear();
    try {
      pre_->setShift(a, s);
    } catch (const std::exception& e) {
      failure_ = e.what();
    }
  }
  m.sync();
  if (!failure_.empty()) return out;  // not converged; failure() says why
  const double threshold = tolerance * bnorm;
  double* xp = x.data();
  double* r = r_.data();
  double* z = z_.data();
  double* p = p_.data();
  // q = A p shares z's storage: z is dead from the update of p until the next preconditioner
  // apply, q from the update of x and r until the next product.
  Eigen::VectorXd& ap = z_;
  double* q = ap.data();
  const auto [i0, i1] = m.range(lo, hi);
  op_.apply(m, x, r_, a, s, 1.0, -1.0, bp);  // bp null: r_ = r_ - A x
  double rnorm = std::sqrt(m.dot(r, r, lo, hi));
  if (rnorm <= threshold) {
    out.residual = rnorm / bnorm;
    out.converged = true;
    return out;
  }
  pre_->apply(m, r_, z_);
  for (std::size_t i = i0; i < i1; ++i) p[i] = z[i];
  double rz = m.dot(r, z, lo, hi);  // its first sync publishes p
  int it = 1;
  for (; it <= max_iterations; ++it) {
    op_.apply(m, p_, ap, a, s, 0.0, 1.0);
    const double alpha = rz / m.dot(p, q, lo, hi);
    for (std::size_t i = i0; i < i1; ++i) {
      xp[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
    rnorm = std::sqrt(m.dot(r, r, lo, hi));
    if (rnorm <= threshold || stop()) break;
    pre_->apply(m, r_, z_);
    const double rz_new = m.dot(r, z, lo, hi), beta = rz_new / rz;
    rz = rz_new;
    for (std::size_t i = i0; i < i1; ++i) p[i] = z[i] + beta * p[i];
    m.sync();
  }
  m.sync();  // x complete on every member
  out.iterations = std::min(it, max_iterations);
  out.residual = rnorm / bnorm;
  out.converged = rnorm <= threshold;
  return out;
}

}  // namespace poresph::detail
