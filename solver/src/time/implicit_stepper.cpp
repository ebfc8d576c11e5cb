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
// particle set included); on the general one K is assembled and CG is Jacobi-preconditioned.
#include <stdexcept>
#include <string>

#include "discretisation/operator.hpp"
#include "linear/pcg.hpp"
#include "time/stepper.hpp"

namespace poresph::detail {

namespace {

class ImplicitStepper final : public Stepper {
 public:
  ImplicitStepper(const Operator& op, const std::vector<double>& c, Integrator scheme, double tolerance)
      : op_(op), cg_(op), scheme_(scheme), tolerance_(tolerance), f_(op.heldSource(c)), c_(op.scatter(c)) {
    op_.massTimes(f_);
  }

  void advance(long steps, double dt, double dt_last) override {
    for (long k = 0; k < steps; ++k) {
      const double h = k + 1 < steps ? dt : dt_last;
      if (scheme_ == Integrator::BDF2) {
        if (h_prev_ == 0.0)
          backwardEuler(h);
        else
          bdf2(h);
      } else if (rannacher_left_ > 0) {
        backwardEuler(0.5 * h);
        backwardEuler(0.5 * h);
        --rannacher_left_;
      } else {
        crankNicolson(h);
      }
    }
  }

  void gather(std::vector<double>& out) const override { op_.gather(c_, out); }
  std::size_t interactions() const override { return op_.interactions(); }
  long linearIterations() const override { return iterations_; }
  long linearSolves() const override { return solves_; }

 private:
  // rhs_ and x_ are kept between steps: allocating (and first touching) dense vectors each step
  // would cost page faults comparable to the solve.
  void backwardEuler(double h) {
    rhs_ = c_;
    op_.massTimes(rhs_);
    rhs_ += h * f_;
    x_ = c_;
    solve(1.0, h);
  }

  void bdf2(double h) {
    const double w = h / h_prev_;
    const double a0 = (1.0 + 2.0 * w) / (1.0 + w);
    rhs_ = (1.0 + w) * c_ - (w * w / (1.0 + w)) * c_prev_;
    op_.massTimes(rhs_);
    rhs_ += h * f_;
    x_ = c_ + w * (c_ - c_prev_);  // guess: linear extrapolation
    solve(a0, h);
  }

  void crankNicolson(double h) {
    rhs_ = c_;
    op_.massTimes(rhs_);
    stiff_.setZero(c_.size());
    op_.apply(c_, stiff_, 0.0, 1.0, 0.0, 1.0);  // K c
    rhs_ += h * f_ - (0.5 * h) * stiff_;
    x_ = c_ + (h / h_prev_) * (c_ - c_prev_);
    // The system has step h / 2 but the state advances by h.
    iterations_ += linearSolve(1.0, 0.5 * h);
    rotate(h);
  }

  /// Solves (a M + s K) x = rhs_ from the guess in x_, then advances the state by s.
  void solve(double a, double s) {
    iterations_ += linearSolve(a, s);
    rotate(s);
  }

  long linearSolve(double a, double s) {
    const Pcg::Result r = cg_.solve(a, s, rhs_, x_, tolerance_);
    if (!r.converged)
      throw std::runtime_error("implicit step: CG did not converge, residual " + std::to_string(r.residual) +
                               " after " + std::to_string(r.iterations) + " iterations");
    return r.iterations;
  }

  void rotate(double h) {
    ++solves_;
    c_prev_.swap(c_);
    c_.swap(x_);
    h_prev_ = h;
  }

  const Operator& op_;
  Pcg cg_;
  Integrator scheme_;
  double tolerance_;
  Eigen::VectorXd f_;  // M b: the held particles' source
  Eigen::VectorXd c_, c_prev_, rhs_, x_, stiff_;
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
