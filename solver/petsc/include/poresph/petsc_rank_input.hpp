#pragma once
/// \file petsc_rank_input.hpp
/// What one rank of a distributed solve read of a lattice medium file (solveSteadyByBox,
/// solveTensorByBox): its box of the DMDA split, its rows, and what its read of the box and halo kept.
///
/// \code
///   for (const poresph::petsc::RankInput& in : result.ranks) report(in.lo, in.hi, in.sites_read);
/// \endcode
#include <array>

namespace poresph::petsc {

struct RankInput {
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};  ///< its box of lattice sites [lo, hi)
  long long fluid_sites = 0;                    ///< fluid sites in its box: its matrix rows
  long long voxels_read = 0;                    ///< active voxels its read kept (box and halo, both grids)
  long long sites_read = 0;                     ///< lattice sites of the box and halo it read
};

}  // namespace poresph::petsc
