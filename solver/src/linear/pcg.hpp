#pragma once
// Preconditioned conjugate gradients on the systems (a M + s K) x = b of an Operator
// (discretisation/operator.hpp), with the operator's own preconditioner (one aggregation
// multigrid cycle per iteration on either operator, multigrid.hpp). The stopping rule is
// Eigen's: ||b - A x||_2 <= tolerance ||b||_2. The work vectors z and p (A p shares z's storage)
// are kept between solves, and so is r once a solve has needed it, so time steps allocate
// nothing; a right-hand side handed over as an rvalue becomes r itself (one vector fewer for a
// solve that does not need b afterwards). A one-member solve can be cancelled between iterations
// (cancelOn). Dot products are summed in fixed chunks and every
// vector update is split statically: the thread count cannot change a result.
//
//   Pcg cg(op);
//   Pcg::Result r = cg.solve(0.0, 1.0, op.inletSource(), x, 1e-10);   // K x = f, the steady problem
#include <atomic>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "discretisation/operator.hpp"

namespace poresph::detail {

class Pcg {
 public:
  /// With the operator's own preconditioner, or with `pre` (e.g. a multigrid of other settings).
  explicit Pcg(const Operator& op);
  Pcg(const Operator& op, std::unique_ptr<Preconditioner> pre);

  struct Result {
    int iterations = 0;
    double residual = 0.0;  ///< final ||r|| / ||b||
    bool converged = false;
  };
  /// Solves from the guess in x; max_iterations 0 = the operator's default. One parallel region
  /// for the whole solve.
  Result solve(double a, double s, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance,
               int max_iterations = 0);
  /// The same with b's storage as the residual's: on return b holds the final b - A x.
  Result solve(double a, double s, Eigen::VectorXd&& b, Eigen::VectorXd& x, double tolerance,
               int max_iterations = 0);
  /// The same, run by every member of a team (common/team.hpp): each gets the same result. A
  /// preconditioner that cannot be set up (the one-member overload throws std::runtime_error)
  /// gives converged = false and the reason in failure().
  Result solve(const Member& m, double a, double s, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance,
               int max_iterations = 0);
  /// Why the last solve could not start, or "".
  const std::string& failure() const { return failure_; }
  /// The one-member solves stop between iterations once *flag is set and throw Cancelled
  /// (discretisation.hpp); null: never. The team overload does not look (its caller does).
  void cancelOn(const std::atomic<bool>* flag) { cancel_ = flag; }

 private:
  /// run(member) on a team of the operator's threads, watching the cancel flag; throws Cancelled
  /// or the set-up's failure after the team is done.
  template <class Run>
  Result solo(Run&& run);
  /// The iteration on every member; b null: r_ holds b.
  Result iterate(const Member& m, double a, double s, const Eigen::VectorXd* b, Eigen::VectorXd& x,
                 double tolerance, int max_iterations);

  const Operator& op_;
  std::unique_ptr<Preconditioner> pre_;
  std::string failure_;
  const std::atomic<bool>* cancel_ = nullptr;
  const std::atomic<bool>* watch_ = nullptr;  // cancel_ during a one-member solve
  bool cancelled_ = false;                     // the leader's reading of *watch_, shared by the team
  Eigen::VectorXd r_, z_, p_;
};

}  // namespace poresph::detail
