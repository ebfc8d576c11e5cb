// splitBox: a DMDA without stencil or periodic faces, kept only for its ownership ranges.
#include "box_split.hpp"

#include <petscdmda.h>

#include <stdexcept>
#include <string>

#include "petsc_error.hpp"

namespace poresph::petsc::detail {

std::pair<std::array<PetscInt, 3>, std::array<PetscInt, 3>> BoxSplit::box(int rank) const {
  std::array<PetscInt, 3> lo{0, 0, 0}, hi{1, 1, 1};
  const int at[3] = {rank % ranks_per_axis[0], (rank / ranks_per_axis[0]) % ranks_per_axis[1],
                     rank / (ranks_per_axis[0] * ranks_per_axis[1])};
  for (std::size_t a = 0; a < 3; ++a) {
    for (int r = 0; r < at[a]; ++r) lo[a] += widths[a][std::size_t(r)];
    hi[a] = lo[a] + widths[a][std::size_t(at[a])];
  }
  return {lo, hi};
}

BoxSplit splitBox(const std::array<PetscInt, 3>& n, int dim) {
  int ranks = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  const std::string box =
      std::to_string(n[0]) + " x " + std::to_string(n[1]) + (dim == 3 ? " x " + std::to_string(n[2]) : "");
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
  struct Destroy {
    DM& da;
    ~Destroy() { DMDestroy(&da); }
  } destroy{da};
  check<std::invalid_argument>(DMSetFromOptions(da), "DMDA options");
  check<std::invalid_argument>(DMSetUp(da), split_what);
  PetscInt m = 1, mn = 1, mp = 1;
  check(DMDAGetInfo(da, nullptr, nullptr, nullptr, nullptr, &m, &mn, &mp, nullptr, nullptr, nullptr, nullptr, nullptr,
                    nullptr),
        "DMDAGetInfo");
  const PetscInt *lx = nullptr, *ly = nullptr, *lz = nullptr;
  check(DMDAGetOwnershipRanges(da, &lx, &ly, &lz), "DMDAGetOwnershipRanges");
  BoxSplit s;
  s.dim = dim;
  s.n = {n[0], n[1], dim == 3 ? n[2] : 1};
  s.widths = {std::vector<PetscInt>(lx, lx + m), std::vector<PetscInt>(ly, ly + mn),
              dim == 3 ? std::vector<PetscInt>(lz, lz + mp) : std::vector<PetscInt>{1}};
  s.ranks_per_axis = {int(m), int(mn), int(mp)};
  return s;
}

}  // namespace poresph::petsc::detail
