#pragma once
// The ranks' boxes of a lattice box: PETSc's DMDA split of n[0] x n[1] (x n[2]) points over the
// ranks of PETSC_COMM_WORLD, ranks running x-fastest over the split. One split for every
// distributed path (PetscSolver's rows, the distributed steady solve's boxes). Collective.
//
//   BoxSplit s = splitBox({64, 64, 128}, 3);   // std::invalid_argument if it cannot be split
//   auto [lo, hi] = s.box(rank);               // this rank's points [lo, hi)
#include <petscsys.h>

#include <array>
#include <utility>
#include <vector>

namespace poresph::petsc::detail {

struct BoxSplit {
  int dim = 3;
  std::array<PetscInt, 3> n{1, 1, 1};             ///< points per axis (n[2] = 1 in 2-D)
  std::array<std::vector<PetscInt>, 3> widths;    ///< per axis, the widths of the ranks' slabs
  std::array<int, 3> ranks_per_axis{1, 1, 1};
  /// Rank r's box [lo, hi) (ranks x-fastest over the split).
  std::pair<std::array<PetscInt, 3>, std::array<PetscInt, 3>> box(int rank) const;
};

/// Throws std::invalid_argument "the lattice box N x M x K cannot be split over R ranks: ..."
/// when PETSc cannot give every rank a box, or refuses the -da_* options.
BoxSplit splitBox(const std::array<PetscInt, 3>& n, int dim);

}  // namespace poresph::petsc::detail
