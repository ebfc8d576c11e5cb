// Implicit time integration of dC/dt = A C + b, solved each step with preconditioned conjugate
// gradients. Multiplying by M = diag(V) makes the operator symmetric: M dC/dt = -K C + f with
// K = -M A symmetric positive semi-definite and f = M b, so every step's matrix  a M + dt K
// (a > 0) is symmetric positive definite.
//   backward Euler: (M + dt K) x = M c + dt f
//   BDF2, variable step (w = dt / dt_prev):
//     (a0 M + dt K) x = M ((1 + w) c - w^2 / (1 + w) c_prev) + dt f,   a0 = (1 + 2w) / (1 + w)
//   Crank-Nicolson: (M + dt/2 K) x = (M - dt/2 K) c + dt f
// The start (C = 1 beside held C = 0) is discontinuous, so CN alone rings at large dt (its
// amplification tends to -1 for stiff modes). BDF2 takes its first step by backward Euler (both are
// L-stable); CN takes its first two steps as four backward-Euler half steps (Rannacher start-up).
// Either way the global error stays second order.
// Two linear systems behind one scheme:
//  - lattice sets (lattice_detect.hpp): V uniform, so M = V I and the system divided by V is
//    (a I + dt K~) x = rhs / V with K~ = -A matrix-free (lattice_operator.hpp), solved by CG with the
//    aggregation multigrid preconditioner (multigrid.hpp). Its coarse levels hold K and M apart,
//    so a step-size change costs nothing but refactoring the small coarsest level. About 360 to
//    480 bytes per open particle at the peak (particle set included), against 730 to 1,000 for
//    the assembled operator.
//  - any other set: the general sparse operator (sph_operator.hpp) and Eigen's CG with a Jacobi
//    preconditioner; the matrix and preconditioner are rebuilt only when the step size changes.
// Row-parallel products and fixed-order dot products keep the result independent of threads.
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/IterativeLinearSolvers>

#include "lattice_detect.hpp"
#include "lattice_operator.hpp"
#include "lattice_pcg.hpp"
#include "sph_operator.hpp"
#include "stepper.hpp"

namespace poresph::detail {

namespace {

[[noreturn]] void notConverged(double residual, long iterations) {
  throw std::runtime_error("implicit step: CG did not converge, residual " + std::to_string(residual) + " after " +
                           std::to_string(iterations) + " iterations");
}

/// The general sparse operator: unknowns in cell-list order, K assembled, Jacobi CG.
class GeneralSystem {
 public:
  static constexpr bool kLattice = false;
  GeneralSystem(const StepperInput& in, double tolerance)
      : sys_(buildSphSystem(*in.particles, *in.dynamic, *in.c, in.D_e, in.h, in.threads)) {
    const long n = sys_.A.rows();
    v_.resize(n);
    c0_.resize(n);
    for (long r = 0; r < n; ++r) {
      const std::size_t i = sys_.particle[std::size_t(r)];
      v_[r] = in.particles->volume[i];
      c0_[r] = (*in.c)[i];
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

  Eigen::VectorXd initial() const { return c0_; }
  void massTimes(Eigen::VectorXd& x) const { x.array() *= v_.array(); }
  Eigen::VectorXd stiffness(const Eigen::VectorXd& x) const { return K_ * x; }
  const Eigen::VectorXd& source() const { return f_; }
  std::size_t interactions() const { return sys_.interactions; }

  /// x = (a M + s K)^{-1} rhs from the guess in x; returns the CG iterations.
  long solve(double a, double s, const Eigen::VectorXd& rhs, Eigen::VectorXd& x) {
    Eigen::setNbThreads(threads_);
    if (a != a_ || s != s_) {
      const double* k = K_.valuePtr();
      double* m = system_.valuePtr();
      for (long j = 0; j < K_.nonZeros(); ++j) m[j] = s * k[j];
      system_.diagonal() += a * v_;
      cg_.compute(system_);
      a_ = a;
      s_ = s;
    }
    x = cg_.solveWithGuess(rhs, x);
    if (cg_.info() != Eigen::Success) notConverged(cg_.error(), cg_.iterations());
    return cg_.iterations();
  }

  void gather(const Eigen::VectorXd& c, std::vector<double>& out) const {
    for (std::size_t r = 0; r < sys_.particle.size(); ++r) out[sys_.particle[r]] = c[long(r)];
  }

 private:
  SphSystem sys_;
  RowMatrix K_, system_;
  Eigen::VectorXd v_, f_, c0_;
  Eigen::ConjugateGradient<RowMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> cg_;
  double a_ = 0.0, s_ = 0.0;
  int threads_ = 1;
};

/// A uniform lattice set: dense vectors over the padded box, M = I after dividing by V.
class LatticeSystem {
 public:
  static constexpr bool kLattice = true;
  LatticeSystem(const StepperInput& in, LatticeGrid grid, double tolerance)
      : op_(grid, *in.dynamic, *in.c, threadsFor(in.particles->size(), in.threads)),
        pcg_(op_),
        site_(std::move(grid.site)),
        dynamic_(*in.dynamic),
        c_in_(in.c),
        tolerance_(tolerance) {}

  /// The starting state (reads the input's C, so call it while the input lives).
  Eigen::VectorXd initial() const {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(long(op_.sites()));
    for (std::size_t i = 0; i < site_.size(); ++i)
      if (dynamic_[i]) c[site_[i]] = (*c_in_)[i];
    return c;
  }
  void massTimes(Eigen::VectorXd&) const {}  // M = I
  Eigen::VectorXd stiffness(const Eigen::VectorXd& x) const {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(x.size());
    op_.apply(x, y, 0.0, 1.0, 0.0, 1.0);
    return y;
  }
  const Eigen::VectorXd& source() const { return op_.source(); }
  std::size_t interactions() const { return op_.interactions(); }

  long solve(double a, double s, const Eigen::VectorXd& rhs, Eigen::VectorXd& x) {
    const LatticePcg::Result r = pcg_.solve(a, s, rhs, x, tolerance_, 1000);
    if (!r.converged) notConverged(r.residual, r.iterations);
    return r.iterations;
  }

  void gather(const Eigen::VectorXd& c, std::vector<double>& out) const {
    for (std::size_t i = 0; i < site_.size(); ++i)
      if (dynamic_[i]) out[i] = c[site_[i]];
  }

 private:
  LatticeOperator op_;
  LatticePcg pcg_;
  std::vector<std::int64_t> site_;
  std::vector<bool> dynamic_;
  const std::vector<double>* c_in_;
  double tolerance_;
};

template <class System>
class ImplicitStepper final : public Stepper {
 public:
  ImplicitStepper(std::unique_ptr<System> system, Integrator scheme) : sys_(std::move(system)), scheme_(scheme) {
    c_ = sys_->initial();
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

  void gather(std::vector<double>& out) const override { sys().gather(c_, out); }
  std::size_t interactions() const override { return sys().interactions(); }
  long linearIterations() const override { return iterations_; }
  long linearSolves() const override { return solves_; }
  bool onLattice() const override { return System::kLattice; }

 private:
  System& sys() { return *sys_; }
  const System& sys() const { return *sys_; }

  // rhs_ and x_ are kept between steps: allocating (and first touching) dense vectors each step
  // would cost page faults comparable to the solve.
  void backwardEuler(double h) {
    rhs_ = c_;
    sys().massTimes(rhs_);
    rhs_ += h * sys().source();
    x_ = c_;
    solve(1.0, h);
  }

  void bdf2(double h) {
    const double w = h / h_prev_;
    const double a0 = (1.0 + 2.0 * w) / (1.0 + w);
    rhs_ = (1.0 + w) * c_ - (w * w / (1.0 + w)) * c_prev_;
    sys().massTimes(rhs_);
    rhs_ += h * sys().source();
    x_ = c_ + w * (c_ - c_prev_);  // guess: linear extrapolation
    solve(a0, h);
  }

  void crankNicolson(double h) {
    rhs_ = c_;
    sys().massTimes(rhs_);
    rhs_ += h * sys().source() - (0.5 * h) * sys().stiffness(c_);
    x_ = c_ + (h / h_prev_) * (c_ - c_prev_);
    // The system has step h / 2 but the state advances by h.
    iterations_ += sys().solve(1.0, 0.5 * h, rhs_, x_);
    rotate(h);
  }

  /// Solves (a M + s K) x = rhs_ from the guess in x_, then advances the state by s.
  void solve(double a, double s) {
    iterations_ += sys().solve(a, s, rhs_, x_);
    rotate(s);
  }

  void rotate(double h) {
    ++solves_;
    c_prev_.swap(c_);
    c_.swap(x_);
    h_prev_ = h;
  }

  std::unique_ptr<System> sys_;
  Integrator scheme_;
  Eigen::VectorXd c_, c_prev_, rhs_, x_;
  double h_prev_ = 0.0;  ///< size of the last solve's step (0 before the first)
  int rannacher_left_ = 2;
  long iterations_ = 0, solves_ = 0;
};

}  // namespace

std::unique_ptr<Stepper> makeImplicitStepper(const StepperInput& in, Integrator scheme, double tolerance,
                                             bool allow_lattice) {
  if (allow_lattice)
    if (std::optional<LatticeGrid> grid = detectLattice(*in.particles, in.h, in.D_e))
      return std::make_unique<ImplicitStepper<LatticeSystem>>(std::make_unique<LatticeSystem>(in, std::move(*grid), tolerance),
                                                              scheme);
  return std::make_unique<ImplicitStepper<GeneralSystem>>(std::make_unique<GeneralSystem>(in, tolerance), scheme);
}

}  // namespace poresph::detail
