// PetscSolver: the lattice operator (solver/src/discretisation/lattice_operator.hpp) assembled
// over its unknowns alone and solved by a PETSc KSP. A DMDA over the box's sites (without the
// one-site padding) says which rank owns which sites; a coupling across a wrapped or mirrored face
// is the operator's own (to the image's site), so the matrix needs no periodic stencil.
#include "poresph/petsc_solver.hpp"

#include <petscdmda.h>
#include <petscmat.h>
#include <petscksp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "discretisation/lattice_operator.hpp"
#include "petsc_error.hpp"

namespace poresph::petsc {

using detail::check;
using Clock = std::chrono::steady_clock;

namespace {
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

struct PetscSolver::State {
  Mat A = nullptr;
  KSP ksp = nullptr;
  Vec b = nullptr, x = nullptr, r = nullptr, all = nullptr;
  VecScatter to_all = nullptr;
  std::vector<PetscInt> unknown;  // per dense site: its row of A, or -1 (not an unknown)
  std::vector<long> rows;         // this rank's rows: their dense sites, in row order
  struct Csr {
    std::vector<PetscInt> start, column;
    std::vector<PetscScalar> value;
  } own, other;  // A's storage (MatCreateMPIAIJWithSplitArrays): the blocks of this rank's columns and the rest
  // What the assembled system is (a solve on the same operator and shift reuses it: the tensor's axes).
  const poresph::detail::Operator* op = nullptr;
  double shift = std::nan("");
  std::vector<double> diag;
  std::vector<std::string> settings;  // options this solver put in PETSc's database (kBoomerAmgSettings)
  PetscSolveStats stats;

  ~State() { release(); }
  void release() {
    for (const std::string& name : settings) PetscOptionsClearValue(nullptr, name.c_str());
    settings.clear();
    VecScatterDestroy(&to_all);
    VecDestroy(&all);
    VecDestroy(&r);
    VecDestroy(&x);
    VecDestroy(&b);
    KSPDestroy(&ksp);
    MatDestroy(&A);
    op = nullptr;
  }
  bool holds(const poresph::detail::LatticeOperator& lop, double s) const {
    return op == &lop && shift == s && diag.size() == lop.sites() &&
           std::memcmp(diag.data(), lop.diag().data(), diag.size() * sizeof(double)) == 0;
  }
  void number(const poresph::detail::LatticeOperator& lop);
  void assemble(const poresph::detail::LatticeOperator& lop, double s);
};

// The ranks' boxes are a DMDA's split of the lattice box (without the padding; the DMDA only
// splits, so it needs no stencil and no periodic faces); each rank's rows are the unknowns in its
// box, in the box's x-fastest order, after those of the ranks before it. Every rank holds the
// whole operator, so every rank numbers every site alike, without messages.
void PetscSolver::State::number(const poresph::detail::LatticeOperator& lop) {
  const std::array<long, 3>& dims = lop.dims();
  const int dim = dims[2] > 1 ? 3 : 2;
  const std::array<long, 3> pad{1, 1, dim == 3 ? 1 : 0};
  std::array<PetscInt, 3> n{1, 1, 1};
  for (int a = 0; a < dim; ++a) n[std::size_t(a)] = PetscInt(dims[std::size_t(a)] - 2 * pad[std::size_t(a)]);
  int ranks = 1, rank = 0;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  const std::string box = std::to_string(n[0]) + " x " + std::to_string(n[1]) + (dim == 3 ? " x " + std::to_string(n[2]) : "");
  const std::string split_what = "the lattice box " + box + " cannot be split over " + std::to_string(ranks) + " ranks";
  DM da = nullptr;
  if (dim == 3)
    check<std::invalid_argument>(DMDACreate3d(PETSC_COMM_WORLD, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE,
                                              DMDA_STENCIL_STAR, n[0], n[1], n[2], PETSC_DECIDE, PETSC_DECIDE,
                                              PETSC_DECIDE, 1, 0, nullptr, nullptr, nullptr, &da),
                                 split_what);
  else
    check<std::invalid_argument>(DMDACreate2d(PETSC_COMM_WORLD, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_STAR,
                                              n[0], n[1], PETSC_DECIDE, PETSC_DECIDE, 1, 0, nullptr, nullptr, &da),
                                 split_what);
  check<std::invalid_argument>(DMSetFromOptions(da), "DMDA options");
  check<std::invalid_argument>(DMSetUp(da), split_what);
  PetscInt m = 1, mn = 1, mp = 1;
  check(DMDAGetInfo(da, nullptr, nullptr, nullptr, nullptr, &m, &mn, &mp, nullptr, nullptr, nullptr, nullptr, nullptr,
                    nullptr),
        "DMDAGetInfo");
  const PetscInt *lx = nullptr, *ly = nullptr, *lz = nullptr;
  check(DMDAGetOwnershipRanges(da, &lx, &ly, &lz), "DMDAGetOwnershipRanges");
  const std::array<std::vector<PetscInt>, 3> widths{std::vector<PetscInt>(lx, lx + m), std::vector<PetscInt>(ly, ly + mn),
                                                    dim == 3 ? std::vector<PetscInt>(lz, lz + mp) : std::vector<PetscInt>{1}};
  DMDestroy(&da);
  stats.ranks = ranks;
  stats.grid = {n[0], n[1], n[2]};
  stats.split = {int(m), int(mn), int(mp)};

  const Eigen::VectorXd& diag_k = lop.diag();
  const long nx = dims[0], ny = dims[1];
  unknown.assign(lop.sites(), -1);
  rows.clear();
  PetscInt next = 0;
  int owner = 0;  // DMDA ranks run x-fastest over the split
  PetscInt z0 = 0;
  for (PetscInt rz : widths[2]) {
    PetscInt y0 = 0;
    for (PetscInt ry : widths[1]) {
      PetscInt x0 = 0;
      for (PetscInt rx : widths[0]) {
        for (PetscInt k = z0; k < z0 + rz; ++k)
          for (PetscInt j = y0; j < y0 + ry; ++j)
            for (PetscInt i = x0; i < x0 + rx; ++i) {
              const long site = (long(i) + pad[0]) + nx * ((long(j) + pad[1]) + ny * (long(k) + pad[2]));
              if (diag_k[site] < 0.0) continue;
              unknown[std::size_t(site)] = next++;
              if (owner == rank) rows.push_back(site);
            }
        x0 += rx;
        ++owner;
      }
      y0 += ry;
    }
    z0 += rz;
  }
  stats.unknowns = (long long)next;
}

void PetscSolver::State::assemble(const poresph::detail::LatticeOperator& lop, double s) {
  const auto t0 = Clock::now();
  release();
  number(lop);
  // This rank's rows in the split CSR form MATMPIAIJ keeps (the columns this rank owns, numbered
  // from its first row, and the others by their global row), which PETSc takes without a copy.
  // Columns are sorted within a row; a column reached twice (two images of one site, or a site's
  // own mirror image on the diagonal) is one entry with the weights summed.
  const Eigen::VectorXd& diag_k = lop.diag();
  const PetscInt local = PetscInt(rows.size());
  const PetscInt first = local > 0 ? unknown[std::size_t(rows.front())] : 0;
  const std::size_t most = rows.size() * (lop.neighbours().size() + 1);  // reserved, touched only as filled
  for (Csr* c : {&own, &other}) {
    c->start.assign(1, 0);
    c->start.reserve(rows.size() + 1);
    c->column.clear();
    c->value.clear();
  }
  own.column.reserve(most + 1);  // never a null array, also for a rank without unknowns
  own.value.reserve(most + 1);
  other.column.reserve(1);
  other.value.reserve(1);
  std::vector<std::pair<PetscInt, double>> row;
  for (long site : rows) {
    row.assign(1, {unknown[std::size_t(site)], diag_k[site] + s});
    lop.forEachCoupling(site, [&](long j, const std::array<int, 3>&, double w) {
      // insertion into the sorted row: the couplings come nearly in column order
      const PetscInt c = unknown[std::size_t(j)];
      std::size_t at = row.size();
      while (at > 0 && row[at - 1].first > c) --at;
      if (at > 0 && row[at - 1].first == c)
        row[at - 1].second -= w;
      else
        row.insert(row.begin() + std::ptrdiff_t(at), {c, -w});
    });
    for (const auto& [c, v] : row) {
      const bool mine = c >= first && c < first + local;
      Csr& to = mine ? own : other;
      to.column.push_back(mine ? c - first : c);
      to.value.push_back(v);
    }
    own.start.push_back(PetscInt(own.column.size()));
    other.start.push_back(PetscInt(other.column.size()));
  }
  check(MatCreateMPIAIJWithSplitArrays(PETSC_COMM_WORLD, local, local, PETSC_DETERMINE, PETSC_DETERMINE,
                                       own.start.data(), own.column.data(), own.value.data(), other.start.data(),
                                       other.column.data(), other.value.data(), &A),
        "MatCreateMPIAIJWithSplitArrays");
  check(MatSetOption(A, MAT_SPD, PETSC_TRUE), "MatSetOption");
  check(MatCreateVecs(A, &x, &b), "MatCreateVecs");
  check(VecDuplicate(b, &r), "VecDuplicate");
  check(VecScatterCreateToAll(x, &to_all, &all), "VecScatterCreateToAll");
  stats.assembly_seconds += since(t0);

  const auto t1 = Clock::now();
  check(KSPCreate(PETSC_COMM_WORLD, &ksp), "KSPCreate");
  check(KSPSetOperators(ksp, A, A), "KSPSetOperators");
  check(KSPSetType(ksp, KSPCG), "KSPSetType");
  PC pc;
  check(KSPGetPC(ksp, &pc), "KSPGetPC");
  // BoomerAMG where PETSc has hypre, else GAMG: on these media GAMG's defaults need 83 to 149
  // iterations from 64^3 to 128^3 (docs/PERFORMANCE.md, PETSc engine).
  stats.engine_options.clear();
  if (PCSetType(pc, PCHYPRE) != 0) {
    detail::takeError();
    check(PCSetType(pc, PCGAMG), "PCSetType");
  } else if (boomerAmgChosen()) {
    // Set as options, PETSc's only way to them; each given option wins. Cleared with the solver.
    for (const auto& [name, value] : kBoomerAmgSettings) {
      PetscBool given = PETSC_FALSE;
      check(PetscOptionsHasName(nullptr, nullptr, name, &given), "PetscOptionsHasName");
      if (given) continue;
      check(PetscOptionsSetValue(nullptr, name, value), "PetscOptionsSetValue");
      settings.emplace_back(name);
      stats.engine_options += (stats.engine_options.empty() ? "" : " ") + std::string(name) + " " + value;
    }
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

  {
    PetscScalar *bv, *xv;
    check(VecGetArray(st.b, &bv), "VecGetArray");
    check(VecGetArray(st.x, &xv), "VecGetArray");
    for (std::size_t l = 0; l < st.rows.size(); ++l) {
      bv[l] = f[st.rows[l]];
      xv[l] = xs_out[st.rows[l]];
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
  check(VecScatterBegin(st.to_all, st.x, st.all, INSERT_VALUES, SCATTER_FORWARD), "VecScatter");
  check(VecScatterEnd(st.to_all, st.x, st.all, INSERT_VALUES, SCATTER_FORWARD), "VecScatter");
  const PetscScalar* av;
  check(VecGetArrayRead(st.all, &av), "VecGetArrayRead");
  for (std::size_t site = 0; site < st.unknown.size(); ++site)
    xs_out[site] = st.unknown[site] < 0 ? 0.0 : double(av[st.unknown[site]]);
  check(VecRestoreArrayRead(st.all, &av), "VecRestoreArrayRead");
  return out;
}

}  // namespace poresph::petsc
