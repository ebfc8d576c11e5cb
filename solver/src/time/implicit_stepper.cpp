// Implicit time integration of dC/dt = A C + b, solved each step with preconditioned conjugate
// gradients on the discretisation's symmetric form (discretisation/operator.hpp):
// M dC/dt = -K C + f, so every step's matrix  a M + dt K  (a > 0) is symmetric positive definite.
//   backward Euler: (M + dt K) x = M c + dt f
//   BDF2, variable step (w = dt / dt_prev):
//     (a0 M + dt K) x = M ((1 + w) c - w^2 / (1 + w) c_prev) + dt f,   a0 = (1 + 2w) / (1 + w)
//   Crank-Nicolson: (M + dt/2 K) x = (M - dt/2 K) c + dt f
// The start (C = 1 beside held C = 0) is discontinuous, so CN alone rings at large dt (its
// amplification tends to -1 for stiff modes). BDF2 takes its first step by backward Euler (both are
// L-stable); CN takes its first two steps as four backward-Euler half steps (Rannacher start-up).
// Either way the global error stays second order.
// On a lattice discretisation the operator is matrix-free with an aggregation-multigrid
// preconditioner whose coarse levels hold K and M apart, so a step-size change costs nothing but
// refactoring the small coarsest level (about 360 to 480 bytes per open particle at the peak,
// particle set included); on the general one K is assembled and the same multigrid is built on it.
#include <stdexcept>
#include <string>

#include "discretisation/operator.hpp"
#include "common/team.hpp"
#include "linear/pcg.hpp"
#include "time/stepper.hpp"

namespace poresph::detail {

namespace {

class ImplicitStepper final : public Stepper {
 public:
  ImplicitStepper(const Operator& op, const std::vector<double>& c, Integrator scheme, double tolerance)
      : op_(op), cg_(op), scheme_(scheme), tolerance_(tolerance), f_(op.heldSource(c)), c_(op.scatter(c)) {
    op_.massTimes(f_);
    stiff_.setZero(c_.size());
  }

  void advance(long steps, double dt, double dt_last) override {
    // One parallel region for the whole batch: the right-hand sides, the guesses and the CG
    // solves are split over the same team; every member takes the same branches.
    if (c_prev_.size() == 0) c_prev_.setZero(c_.size()), rhs_.setZero(c_.size()), x_.setZero(c_.size());
    bool failed = false;
    Pcg::Result failure;
    Team(op_.threads()).run([&](const Member& m) {
      for (long k = 0; k < steps; ++k) {
        const double h = k + 1 < steps ? dt : dt_last;
        Pcg::Result r;
        if (scheme_ == Integrator::BDF2) {
          r = h_prev_ == 0.0 ? backwardEuler(m, h) : bdf2(m, h);
        } else if (rannacher_left_ > 0) {
          r = backwardEuler(m, 0.5 * h);
          if (r.converged) r = backwardEuler(m, 0.5 * h);
          if (m.leader()) --rannacher_left_;
        } else {
          r = crankNicolson(m, h);
        }
        m.sync();
        if (!r.converged) {
          if (m.leader()) failed = true, failure = r;
          return;
        }
      }
    });
    if (failed && !cg_.failure().empty()) throw std::runtime_error("implicit step: " + cg_.failure());
    if (failed)
      throw std::runtime_error("implicit step: CG did not converge, residual " + std::to_string(failure.residual) +
                               " after " + std::to_string(failure.iterations) + " iterations");
  }

  void gather(std::vector<double>& out) const override { op_.gather(c_, out); }
  std::size_t interactions() const override { return op_.interactions(); }
  long linearIterations() const override { return iterations_; }
  long linearSolves() const override { return solves_; }

 private:
  // Every step below is run by every member of the team on its piece [lo, hi) of the state; the
  // arithmetic of each entry is that of the vector formula in the file comment, in that order.
  // rhs_ and x_ are kept between steps: allocating (and first touching) dense vectors each step
  // would cost page faults comparable to the solve.
  Pcg::Result backwardEuler(const Member& m, double h) {
    const double* mv = op_.mass() ? op_.mass()->data() : nullptr;
    const auto [i0, i1] = m.range(0, std::size_t(c_.size()));
    for (std::size_t i = i0; i < i1; ++i) {
      double r = c_[long(i)];
      if (mv) r *= mv[i];
      rhs_[long(i)] = r + h * f_[long(i)];
      x_[long(i)] = c_[long(i)];
    }
    return solve(m, 1.0, h, h);
  }

  Pcg::Result bdf2(const Member& m, double h) {
    const double w = h / h_prev_;
    const double a0 = (1.0 + 2.0 * w) / (1.0 + w), wc = 1.0 + w, wp = w * w / (1.0 + w);
    const double* mv = op_.mass() ? op_.mass()->data() : nullptr;
    const auto [i0, i1] = m.range(0, std::size_t(c_.size()));
    for (std::size_t i = i0; i < i1; ++i) {
      const long j = long(i);
      double r = wc * c_[j] - wp * c_prev_[j];
      if (mv) r *= mv[i];
      rhs_[j] = r + h * f_[j];
      x_[j] = c_[j] + w * (c_[j] - c_prev_[j]);  // guess: linear extrapolation
    }
    return solve(m, a0, h, h);
  }

  Pcg::Result crankNicolson(const Member& m, double h) {
    op_.apply(m, c_, stiff_, 0.0, 1.0, 0.0, 1.0);  // K c
    const double* mv = op_.mass() ? op_.mass()->data() : nullptr;
    const double g = h / h_prev_;
    const auto [i0, i1] = m.range(0, std::size_t(c_.size()));
    for (std::size_t i = i0; i < i1; ++i) {
      const long j = long(i);
      double r = c_[j];
      if (mv) r *= mv[i];
      rhs_[j] = r + (h * f_[j] - (0.5 * h) * stiff_[j]);
      x_[j] = c_[j] + g * (c_[j] - c_prev_[j]);
    }
    // The system has step h / 2 but the state advances by h.
    return solve(m, 1.0, 0.5 * h, h);
  }

  /// Solves (a M + s K) x = rhs_ from the guess in x_, then advances the state by `advance`.
  Pcg::Result solve(const Member& m, double a, double s, double advance) {
    m.sync();  // rhs_ and x_ complete
    const Pcg::Result r = cg_.solve(m, a, s, rhs_, x_, tolerance_);
    if (!r.converged) return r;
    if (m.leader()) {
      iterations_ += r.iterations;
      ++solves_;
      c_prev_.swap(c_);
      c_.swap(x_);
      h_prev_ = advance;
    }
    m.sync();
    return r;
  }

  const Operator& op_;
  Pcg cg_;
  Integrator scheme_;
  double tolerance_;
  Eigen::VectorXd f_;  // M b: the held particles' source
  Eigen::VectorXd c_, c_prev_, rhs_, x_, stiff_;  // stiff_: K c (Crank-Nicolson)
  double h_prev_ = 0.0;  ///< size of the last solve's step (0 before the first)
  int rannacher_left_ = 2;
  long iterations_ = 0, solves_ = 0;
};

}  // namespace

std::unique_ptr<Stepper> makeImplicitStepper(const Discretisation& d, const std::vector<double>& c,
                                             Integrator scheme, double tolerance) {
  return std::make_unique<ImplicitStepper>(d.op(), c, scheme, tolerance);
}

}  // namespace poresph::detail
