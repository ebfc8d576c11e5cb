// Implicit time integration of dC/dt = A C + b on the general sparse operator (sph_operator.hpp),
// solved each step with Eigen's preconditioned conjugate gradients. Multiplying by M = diag(V)
// makes the operator symmetric: M dC/dt = -K C + f with K = -M A symmetric positive semi-definite
// and f = M b, so every step's matrix  a M + dt K  (a > 0) is symmetric positive definite.
//   backward Euler: (M + dt K) x = M c + dt f
//   BDF2, variable step (w = dt / dt_prev):
//     (a0 M + dt K) x = M ((1 + w) c - w^2 / (1 + w) c_prev) + dt f,   a0 = (1 + 2w) / (1 + w)
//   Crank-Nicolson: (M + dt/2 K) x = (M - dt/2 K) c + dt f
// The start (C = 1 beside held C = 0) is discontinuous, so CN alone rings at large dt (its
// amplification tends to -1 for stiff modes). BDF2 takes its first step by backward Euler (both are
// L-stable); CN takes its first two steps as four backward-Euler half steps (Rannacher start-up).
// Either way the global error stays second order. The matrix only changes when the step size
// changes (start-up and the shortened step before an output time); the preconditioner is rebuilt
// then. Row-parallel products and serial dot products keep the result independent of threads.
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/IterativeLinearSolvers>

#include "sph_operator.hpp"
#include "stepper.hpp"

namespace poresph::detail {

namespace {
class ImplicitStepper final : public Stepper {
 public:
  ImplicitStepper(const StepperInput& in, Integrator scheme, double tolerance)
      : sys_(buildSphSystem(*in.particles, *in.dynamic, *in.c, in.D_e, in.h, in.threads)), scheme_(scheme) {
    const long n = sys_.A.rows();
    v_.resize(n);
    c_.resize(n);
    for (long r = 0; r < n; ++r) {
      const std::size_t i = sys_.particle[std::size_t(r)];
      v_[r] = in.particles->volume[i];
      c_[r] = (*in.c)[i];
    }
    // K = -diag(V) A, scaled in place: two matrices (K and the step's system) instead of three.
    K_.swap(sys_.A);
    for (long r = 0; r < n; ++r)
      for (RowMatrix::InnerIterator it(K_, r); it; ++it) it.valueRef() *= -v_[r];
    f_ = v_.cwiseProduct(sys_.b);
    system_ = K_;
    threads_ = threadsFor(std::size_t(n), in.threads);
    sys_.b.resize(0);
    cg_.setTolerance(tolerance);
  }

  void advance(long steps, double dt, double dt_last) override {
    Eigen::setNbThreads(threads_);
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

  void gather(std::vector<double>& out) const override {
    for (std::size_t r = 0; r < sys_.particle.size(); ++r) out[sys_.particle[r]] = c_[long(r)];
  }

  std::size_t interactions() const override { return sys_.interactions; }
  long linearIterations() const override { return iterations_; }
  long linearSolves() const override { return solves_; }

 private:
  void backwardEuler(double h) {
    const Eigen::VectorXd rhs = v_.cwiseProduct(c_) + h * f_;
    solve(1.0, h, rhs, c_);
    h_prev_ = h;
  }

  void bdf2(double h) {
    const double w = h / h_prev_;
    const double a0 = (1.0 + 2.0 * w) / (1.0 + w);
    const Eigen::VectorXd rhs = v_.cwiseProduct((1.0 + w) * c_ - (w * w / (1.0 + w)) * c_prev_) + h * f_;
    solve(a0, h, rhs, c_ + w * (c_ - c_prev_));  // guess: linear extrapolation
    h_prev_ = h;
  }

  void crankNicolson(double h) {
    const Eigen::VectorXd rhs = v_.cwiseProduct(c_) - (0.5 * h) * (K_ * c_) + h * f_;
    solve(1.0, 0.5 * h, rhs, c_ + (h / h_prev_) * (c_ - c_prev_));
    h_prev_ = h;
  }

  /// Solves (a M + s K) x = rhs from the guess; the previous state moves to c_prev_.
  void solve(double a, double s, const Eigen::VectorXd& rhs, const Eigen::VectorXd& guess) {
    if (a != a_ || s != s_) {
      const double* k = K_.valuePtr();
      double* m = system_.valuePtr();
      for (long j = 0; j < K_.nonZeros(); ++j) m[j] = s * k[j];
      system_.diagonal() += a * v_;
      cg_.compute(system_);
      a_ = a;
      s_ = s;
    }
    Eigen::VectorXd x = cg_.solveWithGuess(rhs, guess);
    if (cg_.info() != Eigen::Success)
      throw std::runtime_error("implicit step: CG did not converge, residual " + std::to_string(cg_.error()) +
                               " after " + std::to_string(cg_.iterations()) + " iterations");
    iterations_ += cg_.iterations();
    ++solves_;
    c_prev_.swap(c_);
    c_.swap(x);
  }

  SphSystem sys_;
  Integrator scheme_;
  RowMatrix K_, system_;
  Eigen::VectorXd v_, f_, c_, c_prev_;
  Eigen::ConjugateGradient<RowMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> cg_;
  double a_ = 0.0, s_ = 0.0;
  double h_prev_ = 0.0;  ///< size of the last solve's step (0 before the first)
  int rannacher_left_ = 2;
  int threads_ = 1;
  long iterations_ = 0, solves_ = 0;
};
}  // namespace

std::unique_ptr<Stepper> makeImplicitStepper(const StepperInput& in, Integrator scheme, double tolerance) {
  return std::make_unique<ImplicitStepper>(in, scheme, tolerance);
}

}  // namespace poresph::detail
