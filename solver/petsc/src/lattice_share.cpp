// LatticeShare (lattice_share.hpp): the box read, the rows' numbering by an exclusive scan, the
// DMDA ghost exchanges, and the loops over the owned sites' lattice couplings.
#include "lattice_share.hpp"

#include <cmath>
#include <string>

#include "collective.hpp"
#include "discretisation/lattice_detect.hpp"
#include "petsc_error.hpp"
#include "poresph/stencil.hpp"

namespace poresph::petsc::detail {

LatticeShare::LatticeShare(const LatticeLayout& l, const LatticeEnds& e, double h, double D_e)
    : layout(l), ends(e), dim(l.frame.dim), n(l.dims), dx(l.frame.dx) {
  const std::array<double, 3> w = poresph::detail::latticePairWeights(dim, dx, h, std::pow(dx, dim), D_e);
  for (const StencilOffset& o : interactionStencil(dim, 1.0))  // h <= dx: the 3^d cube at most
    if (w[std::size_t(o.r2 - 1)] != 0.0) stencil.push_back({o.d, w[std::size_t(o.r2 - 1)]});
}

LatticeShare::~LatticeShare() {
  VecDestroy(&x);
  VecDestroy(&b);
  MatDestroy(&A);
  releaseVectors();
  DMDestroy(&da);
}

void LatticeShare::read(const std::array<bool, 3>& halo_wrap, PetscSolveStats& stats) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  split = splitBox({n[0], n[1], n[2]}, dim);
  const auto [lo, hi] = split.box(rank);
  for (std::size_t a = 0; a < 3; ++a) box.lo[a] = int(lo[a]), box.hi[a] = int(hi[a]);
  sites = collectively([&] { return readLatticeBox(layout, box, 1, halo_wrap); });
  stats.ranks = ranks;
  stats.grid = {n[0], n[1], n[2]};
  stats.split = split.ranks_per_axis;

  // The boxes partition the lattice, so together they hold the file's counts.
  long long counts[2] = {(long long)sites.box_fluid_sites, (long long)sites.box_solid_sites}, sums[2] = {0, 0};
  MPI_Allreduce(counts, sums, 2, MPI_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD);
  checkPartitionCounts(layout, sums[0], sums[1]);
  long long mine[9] = {box.lo[0], box.lo[1], box.lo[2], box.hi[0], box.hi[1], box.hi[2],
                       counts[0], (long long)sites.voxels_read, (long long)sites.read.sites()};
  std::vector<long long> all(std::size_t(9 * ranks));
  MPI_Allgather(mine, 9, MPI_LONG_LONG, all.data(), 9, MPI_LONG_LONG, PETSC_COMM_WORLD);
  inputs.clear();
  for (int r = 0; r < ranks; ++r) {
    const long long* v = &all[std::size_t(9 * r)];
    inputs.push_back({{int(v[0]), int(v[1]), int(v[2])}, {int(v[3]), int(v[4]), int(v[5])}, v[6], v[7], v[8]});
  }
  fluid_total = sums[0];
  stats.unknowns = fluid_total;
}

template <class Fn>
void LatticeShare::forEachOwnedSite(Fn&& fn) const {
  PetscInt l_row = 0;
  for (int k = box.lo[2]; k < box.hi[2]; ++k)
    for (int j = box.lo[1]; j < box.hi[1]; ++j)
      for (int i = box.lo[0]; i < box.hi[0]; ++i) {
        const std::size_t q = boxIndex(i, j, k);
        if (row[q] < 0) continue;
        fn(i, j, k, q, l_row++);
      }
}

// Rows: this rank's fluid sites in its box's x-fastest order, after those of the ranks before it.
void LatticeShare::numberRows() {
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  row.assign(box.sites(), -1);
  owned = 0;
  for (int k = box.lo[2]; k < box.hi[2]; ++k)
    for (int j = box.lo[1]; j < box.hi[1]; ++j)
      for (int i = box.lo[0]; i < box.hi[0]; ++i)
        if (sites.fluid(i, j, k)) row[boxIndex(i, j, k)] = owned++;
  MPI_Exscan(&owned, &first, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
  if (rank == 0) first = 0;
  for (PetscInt& q : row)
    if (q >= 0) q += first;
  createDmda();
  exchange([&](std::size_t q) { return double(row[q]); });
}

// The split's own ownership ranges, one ghost site, periodic where the solve wraps.
void LatticeShare::createDmda() {
  auto boundary = [&](int a) { return ends.wrap[std::size_t(a)] ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE; };
  const std::array<std::vector<PetscInt>, 3>& w = split.widths;
  if (dim == 3)
    check(DMDACreate3d(PETSC_COMM_WORLD, boundary(0), boundary(1), boundary(2), DMDA_STENCIL_BOX, n[0], n[1], n[2],
                       split.ranks_per_axis[0], split.ranks_per_axis[1], split.ranks_per_axis[2], 1, 1, w[0].data(),
                       w[1].data(), w[2].data(), &da),
          "DMDACreate3d");
  else
    check(DMDACreate2d(PETSC_COMM_WORLD, boundary(0), boundary(1), DMDA_STENCIL_BOX, n[0], n[1],
                       split.ranks_per_axis[0], split.ranks_per_axis[1], 1, 1, w[0].data(), w[1].data(), &da),
          "DMDACreate2d");
  check(DMSetUp(da), "DMSetUp");
  check(DMDAGetGhostCorners(da, &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]), "DMDAGetGhostCorners");
}

// The vectors over every box site are made for an exchange and let go during the solve, where
// PETSc's and hypre's memory peaks.
void LatticeShare::releaseVectors() {
  VecDestroy(&local);
  VecDestroy(&global);
}

// The owned values (per box site, x fastest) into the ghosted local vector.
void LatticeShare::exchange(const std::function<double(std::size_t)>& value) {
  if (!global) check(DMCreateGlobalVector(da, &global), "DMCreateGlobalVector");
  if (!local) check(DMCreateLocalVector(da, &local), "DMCreateLocalVector");
  PetscScalar* g = nullptr;
  check(VecGetArray(global, &g), "VecGetArray");
  for (std::size_t q = 0; q < box.sites(); ++q) g[q] = value(q);
  check(VecRestoreArray(global, &g), "VecRestoreArray");
  check(DMGlobalToLocalBegin(da, global, INSERT_VALUES, local), "DMGlobalToLocal");
  check(DMGlobalToLocalEnd(da, global, INSERT_VALUES, local), "DMGlobalToLocal");
}

std::size_t LatticeShare::boxIndex(int i, int j, int k) const {
  const std::size_t nx = std::size_t(box.hi[0] - box.lo[0]), ny = std::size_t(box.hi[1] - box.lo[1]);
  return std::size_t(i - box.lo[0]) + nx * (std::size_t(j - box.lo[1]) + ny * std::size_t(k - box.lo[2]));
}

std::size_t LatticeShare::ghostIndex(const std::array<int, 3>& c) const {
  return std::size_t(c[0] - gs[0]) +
         std::size_t(gm[0]) * (std::size_t(c[1] - gs[1]) + std::size_t(gm[1]) * std::size_t(c[2] - gs[2]));
}

bool LatticeShare::reach(std::array<int, 3>& c, Reach& kind) const {
  for (int a = 0; a < dim; ++a) {
    const std::size_t u = std::size_t(a);
    if (a == ends.held_axis || (c[u] >= 0 && c[u] < n[u])) continue;
    if (ends.mirror[u]) c[u] = c[u] < 0 ? 0 : n[u] - 1;
    else if (!ends.wrap[u]) return false;
  }
  kind = Reach::Site;
  if (ends.held_axis >= 0) {
    const int along = c[std::size_t(ends.held_axis)];
    if (along < 0) kind = Reach::Inlet;
    else if (along >= n[std::size_t(ends.held_axis)]) kind = Reach::Outlet;
  }
  return true;
}

void LatticeShare::assemble(double shift, const std::function<void(PetscInt, const LatticeOffset&, Reach)>& visit) {
  csr.reset(first, owned, stencil.size() + 1);
  collectively([&] {
    const PetscScalar* ghost = nullptr;
    check(VecGetArrayRead(local, &ghost), "VecGetArrayRead");
    forEachOwnedSite([&](int i, int j, int k, std::size_t q, PetscInt l_row) {
      csr.beginRow(row[q], 0.0);
      double diag = shift;
      for (const LatticeOffset& o : stencil) {
        std::array<int, 3> c{i + o.d[0], j + o.d[1], k + o.d[2]};
        Reach kind = Reach::Site;
        if (!reach(c, kind)) continue;
        if (kind == Reach::Site) {
          const PetscInt col = PetscInt(ghost[ghostIndex(c)]);
          // Where this rank read the site itself, the owner's number must agree with what it read.
          if (sites.read.contains(c[0], c[1], c[2]) && (col >= 0) != sites.fluid(c[0], c[1], c[2]))
            throw MediumError(layout.path + ": the ranks read different sites at (" + std::to_string(c[0]) + ", " +
                              std::to_string(c[1]) + ", " + std::to_string(c[2]) + ") (the file changed while read?)");
          if (col < 0) continue;
          csr.add(col, -o.w);
        }
        diag += o.w;
        visit(l_row, o, kind);
      }
      csr.add(row[q], diag);
      csr.endRow();
    });
    check(VecRestoreArrayRead(local, &ghost), "VecRestoreArrayRead");
    return 0;
  });
  releaseVectors();
  sites.site_fluid = std::vector<std::uint8_t>();
  A = csr.create();
  check(MatCreateVecs(A, &x, &b), "MatCreateVecs");
  check(VecSet(x, 0.0), "VecSet");
}

std::array<double, 3> LatticeShare::pairMoments(const std::function<double(const PairEnd&)>& weight) {
  const PetscScalar* xv = nullptr;
  check(VecGetArrayRead(x, &xv), "VecGetArrayRead");
  std::vector<double> x_box(box.sites(), 0.0);
  for (std::size_t q = 0; q < x_box.size(); ++q)
    if (row[q] >= 0) x_box[q] = xv[row[q] - first];
  check(VecRestoreArrayRead(x, &xv), "VecRestoreArrayRead");
  // The neighbours' row numbers (which of them are fluid) beside their solution values.
  exchange([&](std::size_t q) { return double(row[q]); });
  Vec rows_local = nullptr;
  check(VecDuplicate(local, &rows_local), "VecDuplicate");
  check(VecCopy(local, rows_local), "VecCopy");
  exchange([&](std::size_t q) { return x_box[q]; });  // local: the solution
  double sums[3] = {0, 0, 0}, all[3] = {0, 0, 0};
  const PetscScalar *xg = nullptr, *rows_g = nullptr;
  check(VecGetArrayRead(local, &xg), "VecGetArrayRead");
  check(VecGetArrayRead(rows_local, &rows_g), "VecGetArrayRead");
  forEachOwnedSite([&](int i, int j, int k, std::size_t q, PetscInt) {
    const double xs = x_box[q];
    for (const LatticeOffset& o : stencil) {
      std::array<int, 3> c{i + o.d[0], j + o.d[1], k + o.d[2]};
      Reach kind = Reach::Site;
      if (!reach(c, kind)) continue;
      double xj = 0.0;
      if (kind == Reach::Site) {
        if (rows_g[ghostIndex(c)] < 0) continue;
        xj = xg[ghostIndex(c)];
      }
      const double u = weight({xs, xj, kind, o});
      for (int b = 0; b < 3; ++b) sums[b] += o.w * o.d[std::size_t(b)] * dx * u;
    }
  });
  check(VecRestoreArrayRead(rows_local, &rows_g), "VecRestoreArrayRead");
  check(VecRestoreArrayRead(local, &xg), "VecRestoreArrayRead");
  VecDestroy(&rows_local);
  releaseVectors();
  MPI_Allreduce(sums, all, 3, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  return {all[0], all[1], all[2]};
}

}  // namespace poresph::petsc::detail
