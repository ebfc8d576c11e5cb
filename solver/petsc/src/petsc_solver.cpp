// PetscSolver: the lattice operator (solver/src/discretisation/lattice_operator.hpp) assembled
// over its unknowns alone and solved by a PETSc KSP. A DMDA over the box's sites (without the
// one-site padding) says which rank owns which sites; a coupling across a wrapped or mirrored face
// is the operator's own (to the image's site), so the matrix needs no periodic stencil.
#include "poresph/petsc_solver.hpp"

#include <petscmat.h>
#include <petscksp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "box_split.hpp"
#include "discretisation/lattice_operator.hpp"
#include "ksp_solve.hpp"
#include "petsc_error.hpp"
#include "split_csr.hpp"

namespace poresph::petsc {

using detail::check;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

struct PetscSolver::State {
  Mat A = nullptr;
  Vec b = nullptr, x = nullptr, all = nullptr;
  VecScatter to_all = nullptr;
  std::unique_ptr<detail::KspSolve> ksp;
  std::vector<PetscInt> global;   // per unknown of the operator: its row of A
  std::vector<long> rows;         // this rank's rows: their box sites, in row order
  detail::SplitCsr csr;           // A's storage
  // What the assembled system is (a solve on the same operator and shift reuses it: the tensor's axes).
  const poresph::detail::Operator* op = nullptr;
  double shift = std::nan("");
  std::vector<double> diag;
  PetscSolveStats stats;

  ~State() { release(); }
  void release() {
    ksp.reset();
    VecScatterDestroy(&to_all);
    VecDestroy(&all);
    VecDestroy(&x);
    VecDestroy(&b);
    MatDestroy(&A);
    op = nullptr;
  }
  bool holds(const poresph::detail::LatticeOperator& lop, double s) const {
    return op == &lop && shift == s && diag.size() == lop.size() &&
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
  const detail::BoxSplit split = detail::splitBox(n, dim);
  const std::array<std::vector<PetscInt>, 3>& widths = split.widths;
  stats.ranks = ranks;
  stats.grid = {n[0], n[1], n[2]};
  stats.split = split.ranks_per_axis;

  const std::vector<std::int32_t>& unknown = lop.unknownAt();
  const long nx = dims[0], ny = dims[1];
  global.assign(lop.size(), -1);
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
              const std::int32_t u = unknown[std::size_t(site)];
              if (u < 0) continue;
              global[std::size_t(u)] = next++;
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
  // This rank's rows, each the operator's own couplings (detail::SplitCsr merges a column met twice).
  const Eigen::VectorXd& diag_k = lop.diag();
  const PetscInt local = PetscInt(rows.size());
  const std::vector<std::int32_t>& unknown = lop.unknownAt();
  const PetscInt first = local > 0 ? global[std::size_t(unknown[std::size_t(rows.front())])] : 0;
  csr.reset(first, local, lop.neighbours().size() + 1);
  for (long site : rows) {
    const std::int32_t u = unknown[std::size_t(site)];
    csr.beginRow(global[std::size_t(u)], diag_k[u] + s);
    lop.forEachCoupling(site, [&](std::int32_t J, const std::array<int, 3>&, double w) { csr.add(global[std::size_t(J)], -w); });
    csr.endRow();
  }
  A = csr.create();
  check(MatCreateVecs(A, &x, &b), "MatCreateVecs");
  check(VecScatterCreateToAll(x, &to_all, &all), "VecScatterCreateToAll");
  stats.assembly_seconds += since(t0);

  ksp = std::make_unique<detail::KspSolve>(A, stats);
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
    const std::vector<std::int32_t>& unknown = lop->unknownAt();
    for (std::size_t l = 0; l < st.rows.size(); ++l) {
      const std::int32_t u = unknown[std::size_t(st.rows[l])];
      bv[l] = f[u];
      xv[l] = xs_out[u];
    }
    check(VecRestoreArray(st.x, &xv), "VecRestoreArray");
    check(VecRestoreArray(st.b, &bv), "VecRestoreArray");
  }
  const PetscInt max_it = PetscInt(max_iterations > 0 ? max_iterations : op.defaultMaxIterations());
  const SystemSolve out = st.ksp->solve(st.b, st.x, tolerance, max_it, st.stats);

  // The whole solution on every rank, in the operator's layout.
  check(VecScatterBegin(st.to_all, st.x, st.all, INSERT_VALUES, SCATTER_FORWARD), "VecScatter");
  check(VecScatterEnd(st.to_all, st.x, st.all, INSERT_VALUES, SCATTER_FORWARD), "VecScatter");
  const PetscScalar* av;
  check(VecGetArrayRead(st.all, &av), "VecGetArrayRead");
  for (std::size_t u = 0; u < st.global.size(); ++u) xs_out[u] = double(av[st.global[u]]);
  check(VecRestoreArrayRead(st.all, &av), "VecRestoreArrayRead");
  return out;
}

}  // namespace poresph::petsc
