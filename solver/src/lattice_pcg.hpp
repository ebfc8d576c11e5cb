#pragma once
// Conjugate gradients on the lattice systems (a I + s K) x = b (lattice_operator.hpp),
// preconditioned by one multigrid V-cycle per iteration (multigrid.hpp). The stopping rule is
// Eigen's: ||b - A x||_2 <= tolerance ||b||_2. Vectors are dense over the padded box (0 off the
// dynamic sites); the four work vectors are kept between solves, so time steps allocate nothing.
// Dot products are summed in fixed chunks: the thread count cannot change a result.
//
//   LatticePcg pcg(op);
//   LatticePcg::Result r = pcg.solve(0.0, 1.0, op.source(), x, 1e-10, 500);   // K x = b
#include <Eigen/Core>

#include "lattice_operator.hpp"
#include "multigrid.hpp"

namespace poresph::detail {

class LatticePcg {
 public:
  explicit LatticePcg(const LatticeOperator& op, MultigridSettings settings = {});

  struct Result {
    int iterations = 0;
    double residual = 0.0;  ///< final ||r|| / ||b||
    bool converged = false;
  };
  /// Solves from the guess in x (which must vanish off the dynamic sites).
  Result solve(double a, double s, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, int max_iterations);

  const LatticeMultigrid& multigrid() const { return mg_; }

 private:
  const LatticeOperator& op_;
  LatticeMultigrid mg_;
  Eigen::VectorXd r_, z_, p_, q_;
};

}  // namespace poresph::detail
