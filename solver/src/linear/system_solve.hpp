#pragma once
// The steady and tensor solves' one entry to a linear solver: the settings' SystemSolver
// (poresph/system_solver.hpp) when one is given, else the built-in preconditioned CG (pcg.hpp),
// built on first use so that an outside solver never pays for the built-in multigrid.
//
//   SystemSolveOn solve(d.op(), settings.solver);
//   SystemSolve r = solve(0.0, d.op().inletSource(), x, 1e-10, 0);   // K x = f
#include <atomic>
#include <memory>

#include <Eigen/Core>

#include "discretisation/operator.hpp"
#include "linear/pcg.hpp"
#include "poresph/system_solver.hpp"

namespace poresph::detail {

class SystemSolveOn {
 public:
  /// op must outlive this; solver may be null (the built-in CG), and so may cancel (else the
  /// built-in CG stops between iterations once it is set: Pcg::cancelOn).
  SystemSolveOn(const Operator& op, const SystemSolver* solver, const std::atomic<bool>* cancel = nullptr)
      : op_(op), solver_(solver), cancel_(cancel) {}
  /// Builds the built-in CG and its preconditioner now (else on the first solve), so that their
  /// set-up can be timed apart from the solve; nothing with an outside solver.
  void prepare();
  /// (shift M + K) x = f from the guess in x; max_iterations 0 = the operator's default.
  SystemSolve operator()(double shift, const Eigen::VectorXd& f, Eigen::VectorXd& x, double tolerance,
                         int max_iterations);
  /// The same with f's storage as the built-in CG's residual (one vector fewer); f is consumed.
  SystemSolve operator()(double shift, Eigen::VectorXd&& f, Eigen::VectorXd& x, double tolerance,
                         int max_iterations);

 private:
  const Operator& op_;
  const SystemSolver* solver_;
  const std::atomic<bool>* cancel_;
  std::unique_ptr<Pcg> cg_;
  SystemSolve report(const Pcg::Result& r) const;
};

}  // namespace poresph::detail
