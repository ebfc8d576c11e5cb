#pragma once
// CG on an assembled SPD matrix with the engine's preconditioner: hypre's BoomerAMG with this
// operator's settings (PMIS, one aggressive level, ext+i; each given option wins), GAMG when PETSc
// has no hypre; stopping at the built-in rule ||f - A x|| <= tolerance ||f|| on the
// unpreconditioned residual, options (-ksp_*, -pc_*) overriding. One set-up for every
// distributed path (PetscSolver, the distributed steady solve). Collective.
//
//   KspSolve ksp(A, stats);                               // set-up: KSP type, PC type into stats
//   SystemSolve r = ksp.solve(b, x, 1e-10, 1000, stats);  // x: initial guess in, solution out
#include <petscksp.h>

#include <string>
#include <vector>

#include "poresph/petsc_solver.hpp"
#include "poresph/system_solver.hpp"

namespace poresph::petsc::detail {

class KspSolve {
 public:
  /// Throws std::invalid_argument for PETSc options it refuses, std::runtime_error otherwise.
  /// Fills stats' ksp_type, pc_type, engine_options and adds to setup_seconds.
  KspSolve(Mat A, PetscSolveStats& stats);
  ~KspSolve();
  KspSolve(const KspSolve&) = delete;
  KspSolve& operator=(const KspSolve&) = delete;
  /// Solves A x = b; converged, iterations and the true relative residual as the built-in
  /// measures it. Updates stats' iterations, converged_reason and solve_seconds.
  SystemSolve solve(Vec b, Vec x, double tolerance, PetscInt max_iterations, PetscSolveStats& stats);

 private:
  void setUp(PetscSolveStats& stats);
  void release();
  Mat A_ = nullptr;
  KSP ksp_ = nullptr;
  Vec r_ = nullptr;
  std::vector<std::string> settings_;  // options this solver put in PETSc's database, cleared with it
};

}  // namespace poresph::petsc::detail
