#pragma once
/// \file system_solver.hpp
/// The linear solver behind the steady solve and the tensor: the symmetric systems
/// (shift M + K) x = f of a discretisation's operator (K = -M A, M = diag(V) or I on the lattice),
/// solved to ||f - (shift M + K) x||_2 <= tolerance ||f||_2. Settings that leave it null use the
/// built-in one (CG with the operator's own preconditioner, an aggregation multigrid on either
/// operator); poresph::petsc::PetscSolver (petsc/, optional) distributes the lattice systems
/// over MPI ranks. Whatever runs it, every caller's process ends with the whole solution.
///
/// \code
///   poresph::SteadySettings s;
///   s.solver = &my_solver;                       // any SystemSolver; nullptr = built-in CG
///   poresph::SteadyResult r = poresph::solveSteady(particles, s);
/// \endcode
#include <cstddef>
#include <string>

namespace poresph {

namespace detail {
class Operator;
}  // namespace detail

struct SystemSolve {
  int iterations = 0;
  double residual = 0.0;  ///< final ||f - A x|| / ||f||
  bool converged = false;
  std::string failure;    ///< why the solve could not start or stopped, or ""
};

class SystemSolver {
 public:
  virtual ~SystemSolver() = default;
  /// Solves from the guess in x; f and x have op.size() entries (the operator's own layout,
  /// 0 off the unknowns). max_iterations 0 = the operator's default. Throws std::invalid_argument
  /// for an operator it cannot take.
  virtual SystemSolve solve(const detail::Operator& op, double shift, const double* f, double* x, double tolerance,
                            int max_iterations) const = 0;
};

}  // namespace poresph
