// PetscSolver: the lattice operator (solver/src/discretisation/lattice_operator.hpp) assembled on
// a DMDA over its box and solved by a PETSc KSP. The DMDA's points are the box's sites without
// the one-site padding; along a wrapped axis the DMDA is periodic, so a coupling across the face
// is set at its raw lattice offset (-1 or N) and PETSc maps it to the far side; across a mirrored
// face the image is a site beside the row's own, inside the box stencil.
#include "poresph/petsc_solver.hpp"

#include <petscdmda.h>
#include <petscksp.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "discretisation/lattice_operator.hpp"
#include "petsc_error.hpp"

namespace poresph::petsc {

using detail::check;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

struct PetscSolver::State {
  DM da = nullptr;
  Mat A = nullptr;
  KSP ksp = nullptr;
  Vec b = nullptr, x = nullptr, r = nullptr, natural = nullptr, all = nullptr;
  VecScatter to_all = nullptr;
  // What the assembled system is (a solve on the same operator and shift reuses it: the tensor's axes).
  const poresph::detail::Operator* op = nullptr;
  double shift = std::nan("");
  std::vector<double> diag;
  PetscSolveStats stats;

  ~State() { release(); }
  void release() {
    VecScatterDestroy(&to_all);
    VecDestroy(&all);
    VecDestroy(&natural);
    VecDestroy(&r);
    VecDestroy(&x);
    VecDestroy(&b);
    KSPDestroy(&ksp);
    MatDestroy(&A);
    DMDestroy(&da);
    op = nullptr;
  }
  bool holds(const poresph::detail::LatticeOperator& lop, double s) const {
    return op == &lop && shift == s && diag.size() == lop.sites() &&
           std::memcmp(diag.data(), lop.diag().data(), diag.size() * sizeof(double)) == 0;
  }
  void assemble(const poresph::detail::LatticeOperator& lop, double s);
};

void PetscSolver::State::assemble(const poresph::detail::LatticeOperator& lop, double s) {
  const auto t0 = Clock::now();
  release();
  const poresph::detail::LatticeGrid& g = lop.grid();
  const std::array<long, 3>& dims = lop.dims();
  const int dim = dims[2] > 1 ? 3 : 2;
  // DMDA point p along axis a is dense site p + pad[a] (no padding along z of a 2-D box).
  const std::array<long, 3> pad{1, 1, dim == 3 ? 1 : 0};
  std::array<PetscInt, 3> n{1, 1, 1};
  std::array<DMBoundaryType, 3> bt{DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE};
  for (int a = 0; a < dim; ++a) {
    n[std::size_t(a)] = PetscInt(dims[std::size_t(a)] - 2 * pad[std::size_t(a)]);
    if (g.wrap[std::size_t(a)]) bt[std::size_t(a)] = DM_BOUNDARY_PERIODIC;
  }
  int ranks = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  const std::string box = std::to_string(n[0]) + " x " + std::to_string(n[1]) + (dim == 3 ? " x " + std::to_string(n[2]) : "");
  const std::string split_what = "the lattice box " + box + " cannot be split over " + std::to_string(ranks) + " ranks";
  if (dim == 3)
    check<std::invalid_argument>(DMDACreate3d(PETSC_COMM_WORLD, bt[0], bt[1], bt[2], DMDA_STENCIL_BOX, n[0], n[1], n[2],
                                              PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE, 1, 1, nullptr, nullptr, nullptr,
                                              &da),
                                 split_what);
  else
    check<std::invalid_argument>(DMDACreate2d(PETSC_COMM_WORLD, bt[0], bt[1], DMDA_STENCIL_BOX, n[0], n[1],
                                              PETSC_DECIDE, PETSC_DECIDE, 1, 1, nullptr, nullptr, &da),
                                 split_what);
  check<std::invalid_argument>(DMSetFromOptions(da), "DMDA options");
  check<std::invalid_argument>(DMSetUp(da), split_what);
  PetscInt m = 1, nn = 1, p = 1;
  check(DMDAGetInfo(da, nullptr, nullptr, nullptr, nullptr, &m, &nn, &p, nullptr, nullptr, nullptr, nullptr, nullptr,
                    nullptr),
        "DMDAGetInfo");
  stats.ranks = ranks;
  stats.grid = {n[0], n[1], n[2]};
  stats.split = {int(m), int(nn), int(p)};
  stats.unknowns = (long long)lop.dynamicCount();

  check(DMCreateMatrix(da, &A), "DMCreateMatrix");
  check(MatSetOption(A, MAT_SPD, PETSC_TRUE), "MatSetOption");
  PetscInt xs, ys, zs, xm, ym, zm;
  check(DMDAGetCorners(da, &xs, &ys, &zs, &xm, &ym, &zm), "DMDAGetCorners");
  // Rows that are not unknowns: identity scaled like a full row, so that the spectrum of the
  // decoupled block sits inside the operator's (the multigrid smoothers estimate its top).
  double full_row = 0.0;
  for (const auto& nb : lop.neighbours()) full_row += nb.second;
  const Eigen::VectorXd& diag_k = lop.diag();
  const long nx = dims[0], ny = dims[1];
  std::vector<MatStencil> cols;
  std::vector<PetscScalar> vals;
  for (PetscInt k = zs; k < zs + zm; ++k)
    for (PetscInt j = ys; j < ys + ym; ++j)
      for (PetscInt i = xs; i < xs + xm; ++i) {
        const std::array<long, 3> c{long(i) + pad[0], long(j) + pad[1], long(k) + pad[2]};
        const long site = c[0] + nx * (c[1] + ny * c[2]);
        MatStencil row{};
        row.i = i;
        row.j = j;
        row.k = k;
        cols.assign(1, row);
        if (diag_k[site] < 0.0) {
          vals.assign(1, full_row);
        } else {
          vals.assign(1, diag_k[site] + s);
          lop.forEachCoupling(site, [&](long js, const std::array<int, 3>& d, double w) {
            const std::array<long, 3> cj{js % nx, (js / nx) % ny, js / (nx * ny)};
            PetscInt at[3];
            for (int a = 0; a < 3; ++a)  // periodic: the raw offset (PETSc wraps it); else the image's own point
              at[a] = PetscInt(g.wrap[std::size_t(a)] ? c[std::size_t(a)] + d[std::size_t(a)] : cj[std::size_t(a)]) -
                      PetscInt(pad[std::size_t(a)]);
            MatStencil col{};
            col.i = at[0];
            col.j = at[1];
            col.k = at[2];
            cols.push_back(col);
            vals.push_back(-w);
          });
        }
        check(MatSetValuesStencil(A, 1, &row, PetscInt(cols.size()), cols.data(), vals.data(), ADD_VALUES),
              "MatSetValuesStencil");
      }
  check(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  check(DMCreateGlobalVector(da, &b), "DMCreateGlobalVector");
  check(VecDuplicate(b, &x), "VecDuplicate");
  check(VecDuplicate(b, &r), "VecDuplicate");
  check(DMDACreateNaturalVector(da, &natural), "DMDACreateNaturalVector");
  check(VecScatterCreateToAll(natural, &to_all, &all), "VecScatterCreateToAll");
  stats.assembly_seconds += since(t0);

  const auto t1 = Clock::now();
  check(KSPCreate(PETSC_COMM_WORLD, &ksp), "KSPCreate");
  check(KSPSetOperators(ksp, A, A), "KSPSetOperators");
  check(KSPSetType(ksp, KSPCG), "KSPSetType");
  PC pc;
  check(KSPGetPC(ksp, &pc), "KSPGetPC");
  // BoomerAMG where PETSc has hypre: on these media it needs 8 to 9 iterations from 64^3 to 128^3
  // where GAMG's defaults need 83 to 149 (docs/PERFORMANCE.md, PETSc engine); else GAMG.
  if (PCSetType(pc, PCHYPRE) != 0) {
    detail::takeError();
    check(PCSetType(pc, PCGAMG), "PCSetType");
  }
  // The built-in's stopping rule is on the true residual.
  check(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
  check(KSPSetInitialGuessNonzero(ksp, PETSC_TRUE), "KSPSetInitialGuessNonzero");
  check<std::invalid_argument>(KSPSetFromOptions(ksp), "PETSc solver options");
  check<std::invalid_argument>(KSPSetUp(ksp), "PETSc solver set-up");
  KSPType kt;
  PCType pt;
  check(KSPGetType(ksp, &kt), "KSPGetType");
  check(PCGetType(pc, &pt), "PCGetType");
  stats.ksp_type = kt ? kt : "";
  stats.pc_type = pt ? pt : "";
  stats.setup_seconds += since(t1);
  op = &lop;
  shift = s;
  diag.assign(diag_k.data(), diag_k.data() + diag_k.size());
}

PetscSolver::PetscSolver() : state_(std::make_unique<State>()) {}
PetscSolver::~PetscSolver() = default;

const PetscSolveStats& PetscSolver::stats() const { return state_->stats; }

SystemSolve PetscSolver::solve(const poresph::detail::Operator& op, double shift, const double* f, double* xs_out,
                               double tolerance, int max_iterations) const {
  const auto* lop = dynamic_cast<const poresph::detail::LatticeOperator*>(&op);
  if (!lop)
    throw std::invalid_argument(
        "the PETSc engine takes lattice media only (every particle on the dx lattice, one volume, h <= dx); "
        "this set runs on the general operator");
  State& st = *state_;
  if (!st.holds(*lop, shift)) st.assemble(*lop, shift);

  const std::array<long, 3>& dims = lop->dims();
  const long nx = dims[0], ny = dims[1];
  const long pz = dims[2] > 1 ? 1 : 0;
  PetscInt xs, ys, zs, xm, ym, zm;
  check(DMDAGetCorners(st.da, &xs, &ys, &zs, &xm, &ym, &zm), "DMDAGetCorners");
  auto dense = [&](PetscInt i, PetscInt j, PetscInt k) { return (long(i) + 1) + nx * ((long(j) + 1) + ny * (long(k) + pz)); };
  {
    PetscScalar *bv, *xv;
    check(VecGetArray(st.b, &bv), "VecGetArray");
    check(VecGetArray(st.x, &xv), "VecGetArray");
    std::size_t l = 0;
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i, ++l) {
          const long s = dense(i, j, k);
          bv[l] = f[s];
          xv[l] = xs_out[s];
        }
    check(VecRestoreArray(st.x, &xv), "VecRestoreArray");
    check(VecRestoreArray(st.b, &bv), "VecRestoreArray");
  }
  const PetscInt max_it = PetscInt(max_iterations > 0 ? max_iterations : op.defaultMaxIterations());
  check(KSPSetTolerances(st.ksp, tolerance, 0.0, PETSC_DEFAULT, max_it), "KSPSetTolerances");
  // Options given for the tolerances still win over the call's.
  check<std::invalid_argument>(KSPSetFromOptions(st.ksp), "PETSc solver options");

  SystemSolve out;
  PetscReal bnorm = 0.0;
  check(VecNorm(st.b, NORM_2, &bnorm), "VecNorm");
  const auto t0 = Clock::now();
  if (bnorm == 0.0) {
    check(VecSet(st.x, 0.0), "VecSet");
    out.converged = true;
    st.stats.converged_reason = "ZERO_RHS";
  } else {
    check(KSPSolve(st.ksp, st.b, st.x), "KSPSolve");
    PetscInt it = 0;
    KSPConvergedReason reason;
    check(KSPGetIterationNumber(st.ksp, &it), "KSPGetIterationNumber");
    check(KSPGetConvergedReason(st.ksp, &reason), "KSPGetConvergedReason");
    out.iterations = int(it);
    out.converged = reason > 0;
    st.stats.converged_reason = KSPConvergedReasons[reason];
    if (!out.converged) out.failure = "PETSc " + st.stats.ksp_type + "/" + st.stats.pc_type + ": " + st.stats.converged_reason;
    // The residual as the built-in measures it, whatever norm the KSP was told to watch.
    PetscReal rnorm = 0.0;
    check(MatMult(st.A, st.x, st.r), "MatMult");
    check(VecAYPX(st.r, -1.0, st.b), "VecAYPX");
    check(VecNorm(st.r, NORM_2, &rnorm), "VecNorm");
    out.residual = double(rnorm / bnorm);
  }
  st.stats.solve_seconds += since(t0);
  st.stats.iterations = out.iterations;
  st.stats.total_iterations += out.iterations;

  // The whole solution on every rank, in the operator's layout.
  check(DMDAGlobalToNaturalBegin(st.da, st.x, INSERT_VALUES, st.natural), "DMDAGlobalToNatural");
  check(DMDAGlobalToNaturalEnd(st.da, st.x, INSERT_VALUES, st.natural), "DMDAGlobalToNatural");
  check(VecScatterBegin(st.to_all, st.natural, st.all, INSERT_VALUES, SCATTER_FORWARD), "VecScatter");
  check(VecScatterEnd(st.to_all, st.natural, st.all, INSERT_VALUES, SCATTER_FORWARD), "VecScatter");
  const PetscScalar* av;
  check(VecGetArrayRead(st.all, &av), "VecGetArrayRead");
  const PetscInt M = PetscInt(st.stats.grid[0]), N = PetscInt(st.stats.grid[1]), P = PetscInt(st.stats.grid[2]);
  const Eigen::VectorXd& dg = lop->diag();
  for (PetscInt k = 0; k < P; ++k)
    for (PetscInt j = 0; j < N; ++j)
      for (PetscInt i = 0; i < M; ++i) {
        const long s = dense(i, j, k);
        xs_out[s] = dg[s] < 0.0 ? 0.0 : double(av[i + M * (j + N * k)]);
      }
  check(VecRestoreArrayRead(st.all, &av), "VecRestoreArrayRead");
  return out;
}

}  // namespace poresph::petsc
