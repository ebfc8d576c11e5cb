#include "linear/system_solve.hpp"

namespace poresph::detail {

void SystemSolveOn::prepare() {
  if (!solver_ && !cg_) {
    cg_ = std::make_unique<Pcg>(op_);
    cg_->cancelOn(cancel_);
  }
}

SystemSolve SystemSolveOn::operator()(double shift, const Eigen::VectorXd& f, Eigen::VectorXd& x, double tolerance,
                                      int max_iterations) {
  if (solver_) return solver_->solve(op_, shift, f.data(), x.data(), tolerance, max_iterations);
  prepare();
  return report(cg_->solve(shift, 1.0, f, x, tolerance, max_iterations));
}

SystemSolve SystemSolveOn::operator()(double shift, Eigen::VectorXd&& f, Eigen::VectorXd& x, double tolerance,
                                      int max_iterations) {
  if (solver_) return solver_->solve(op_, shift, f.data(), x.data(), tolerance, max_iterations);
  prepare();
  return report(cg_->solve(shift, 1.0, std::move(f), x, tolerance, max_iterations));
}

SystemSolve SystemSolveOn::report(const Pcg::Result& r) const {
  SystemSolve out;
  out.iterations = r.iterations;
  out.residual = r.residual;
  out.converged = r.converged;
  out.failure = cg_->failure();
  return out;
}

}  // namespace poresph::detail
