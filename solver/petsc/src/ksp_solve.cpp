// KspSolve (ksp_solve.hpp): the PC choice and BoomerAMG's settings, and one solve.
#include "ksp_solve.hpp"

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "petsc_error.hpp"

namespace poresph::petsc::detail {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// BoomerAMG's settings for this operator, where the options do not say otherwise: PMIS coarsening
// with one level of aggressive coarsening (two paths), extended+i interpolation of at most 4
// entries a row, and relaxation in the natural order: 16 to 17 CG iterations from 64^3 to 256^3
// on porous columns. hypre's defaults take 8 to 9 at 64^3 to 128^3 with each iteration and the
// set-up several times dearer; HMIS instead of PMIS 11 to 14, with a set-up twice as long
// (docs/PERFORMANCE.md, PETSc engine).
constexpr std::pair<const char*, const char*> kBoomerAmgSettings[] = {
    {"-pc_hypre_boomeramg_coarsen_type", "PMIS"}, {"-pc_hypre_boomeramg_agg_nl", "1"},
    {"-pc_hypre_boomeramg_agg_num_paths", "2"},   {"-pc_hypre_boomeramg_interp_type", "ext+i"},
    {"-pc_hypre_boomeramg_P_max", "4"},           {"-pc_hypre_boomeramg_no_CF", "true"}};

// True when the options leave the preconditioner at BoomerAMG (PETSc's -pc_type and -pc_hypre_type).
bool boomerAmgChosen() {
  char value[64] = "";
  PetscBool set = PETSC_FALSE;
  PetscOptionsGetString(nullptr, nullptr, "-pc_type", value, sizeof value, &set);
  if (set && std::strcmp(value, PCHYPRE) != 0) return false;
  PetscOptionsGetString(nullptr, nullptr, "-pc_hypre_type", value, sizeof value, &set);
  return !set || std::strcmp(value, "boomeramg") == 0;
}
}  // namespace

KspSolve::KspSolve(Mat A, PetscSolveStats& stats) : A_(A) {
  try {
    setUp(stats);
  } catch (...) {
    release();  // no destructor runs for a half-made solver
    throw;
  }
}

void KspSolve::setUp(PetscSolveStats& stats) {
  const auto t1 = Clock::now();
  Mat A = A_;
  check(MatCreateVecs(A, &r_, nullptr), "MatCreateVecs");
  check(KSPCreate(PETSC_COMM_WORLD, &ksp_), "KSPCreate");
  check(KSPSetOperators(ksp_, A, A), "KSPSetOperators");
  check(KSPSetType(ksp_, KSPCG), "KSPSetType");
  PC pc;
  check(KSPGetPC(ksp_, &pc), "KSPGetPC");
  // BoomerAMG where PETSc has hypre, else GAMG: on these media GAMG's defaults need 83 to 149
  // iterations from 64^3 to 128^3 (docs/PERFORMANCE.md, PETSc engine).
  stats.engine_options.clear();
  if (PCSetType(pc, PCHYPRE) != 0) {
    takeError();
    check(PCSetType(pc, PCGAMG), "PCSetType");
  } else if (boomerAmgChosen()) {
    // Set as options, PETSc's only way to them; each given option wins. Cleared with the solver.
    for (const auto& [name, value] : kBoomerAmgSettings) {
      PetscBool given = PETSC_FALSE;
      check(PetscOptionsHasName(nullptr, nullptr, name, &given), "PetscOptionsHasName");
      if (given) continue;
      check(PetscOptionsSetValue(nullptr, name, value), "PetscOptionsSetValue");
      settings_.emplace_back(name);
      stats.engine_options += (stats.engine_options.empty() ? "" : " ") + std::string(name) + " " + value;
    }
  }
  // The built-in's stopping rule is on the true residual.
  check(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
  check(KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE), "KSPSetInitialGuessNonzero");
  check<std::invalid_argument>(KSPSetFromOptions(ksp_), "PETSc solver options");
  check<std::invalid_argument>(KSPSetUp(ksp_), "PETSc solver set-up");
  KSPType kt;
  PCType pt;
  check(KSPGetType(ksp_, &kt), "KSPGetType");
  check(PCGetType(pc, &pt), "PCGetType");
  stats.ksp_type = kt ? kt : "";
  stats.pc_type = pt ? pt : "";
  stats.setup_seconds += since(t1);
}

KspSolve::~KspSolve() { release(); }

void KspSolve::release() {
  for (const std::string& name : settings_) PetscOptionsClearValue(nullptr, name.c_str());
  VecDestroy(&r_);
  KSPDestroy(&ksp_);
}

SystemSolve KspSolve::solve(Vec b, Vec x, double tolerance, PetscInt max_iterations, PetscSolveStats& stats) {
  check(KSPSetTolerances(ksp_, tolerance, 0.0, PETSC_DEFAULT, max_iterations), "KSPSetTolerances");
  // Options given for the tolerances still win over the call's.
  check<std::invalid_argument>(KSPSetFromOptions(ksp_), "PETSc solver options");

  SystemSolve out;
  PetscReal bnorm = 0.0;
  check(VecNorm(b, NORM_2, &bnorm), "VecNorm");
  const auto t0 = Clock::now();
  if (bnorm == 0.0) {
    check(VecSet(x, 0.0), "VecSet");
    out.converged = true;
    stats.converged_reason = "ZERO_RHS";
  } else {
    check(KSPSolve(ksp_, b, x), "KSPSolve");
    PetscInt it = 0;
    KSPConvergedReason reason;
    check(KSPGetIterationNumber(ksp_, &it), "KSPGetIterationNumber");
    check(KSPGetConvergedReason(ksp_, &reason), "KSPGetConvergedReason");
    out.iterations = int(it);
    out.converged = reason > 0;
    stats.converged_reason = KSPConvergedReasons[reason];
    if (!out.converged) out.failure = "PETSc " + stats.ksp_type + "/" + stats.pc_type + ": " + stats.converged_reason;
    // The residual as the built-in measures it, whatever norm the KSP was told to watch.
    PetscReal rnorm = 0.0;
    check(MatMult(A_, x, r_), "MatMult");
    check(VecAYPX(r_, -1.0, b), "VecAYPX");
    check(VecNorm(r_, NORM_2, &rnorm), "VecNorm");
    out.residual = double(rnorm / bnorm);
  }
  stats.solve_seconds += since(t0);
  stats.iterations = out.iterations;
  stats.total_iterations += out.iterations;
  return out;
}

}  // namespace poresph::petsc::detail
