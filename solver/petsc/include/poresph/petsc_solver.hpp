#pragma once
/// \file petsc_solver.hpp
/// The lattice operator's systems (shift I + K) x = f (poresph/system_solver.hpp) on PETSc,
/// distributed over the ranks of PETSC_COMM_WORLD. The unknowns (the operator's dynamic sites)
/// are the matrix's rows: a DMDA's split of the lattice box says which rank owns which sites, and
/// each rank's rows are the unknowns in its box. The rows are the lattice operator's own couplings
/// (across wrapped and mirrored faces too), handed to PETSc as CSR arrays without a copy
/// (MatCreateMPIAIJWithSplitArrays). CG with hypre's BoomerAMG by default (PMIS, one aggressive
/// level, ext+i interpolation: PetscSolveStats::engine_options; GAMG when PETSc has no hypre),
/// stopping at the built-in rule ||f - A x|| <= tolerance ||f|| on the unpreconditioned residual.
/// PETSc options (-ksp_type, -pc_type gamg, -ksp_rtol, -pc_hypre_boomeramg_*, ...) override those
/// defaults. Every rank holds the whole discretisation and gets the whole solution back, so what
/// follows the solve (fluxes, tau) is the built-in code on every rank. Collective: every rank
/// calls solve() alike.
///
/// \code
///   poresph::petsc::Session session;                 // petsc_session.hpp
///   poresph::petsc::PetscSolver solver;
///   poresph::SteadySettings s;
///   s.solver = &solver;
///   poresph::SteadyResult r = poresph::solveSteady(particles, s);   // same tau as built-in
///   solver.stats().pc_type;                           // "hypre"
/// \endcode
#include <array>
#include <memory>
#include <string>

#include "poresph/system_solver.hpp"

namespace poresph::petsc {

/// What the last solve ran on.
struct PetscSolveStats {
  int ranks = 1;
  std::array<long long, 3> grid{1, 1, 1};   ///< DMDA points per axis (the lattice box without padding)
  std::array<int, 3> split{1, 1, 1};        ///< ranks per axis
  long long unknowns = 0;                   ///< the matrix's rows: the open fluid sites
  std::string ksp_type, pc_type;
  std::string engine_options;               ///< the engine's BoomerAMG settings in force ("-name value ..."; given options win)
  int iterations = 0;                       ///< of the last solve
  int total_iterations = 0;                 ///< over every solve since construction
  std::string converged_reason;             ///< PETSc's KSPConvergedReason, e.g. CONVERGED_RTOL
  double assembly_seconds = 0.0, setup_seconds = 0.0, solve_seconds = 0.0;  ///< summed over solves
};

class PetscSolver final : public SystemSolver {
 public:
  PetscSolver();
  ~PetscSolver() override;
  /// Throws std::invalid_argument for an operator that is not the lattice one (off-lattice sets,
  /// h > dx), a box PETSc cannot split over the ranks, or PETSc options it refuses;
  /// std::runtime_error for other PETSc errors.
  SystemSolve solve(const poresph::detail::Operator& op, double shift, const double* f, double* x, double tolerance,
                    int max_iterations) const override;
  const PetscSolveStats& stats() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace poresph::petsc
