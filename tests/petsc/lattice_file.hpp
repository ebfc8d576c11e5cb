#pragma once
// A test medium file as mkmedium writes a lattice medium (../solver/lattice_medium_file.hpp), under
// mpirun: rank 0 writes, every rank returns once the file is there.
//
//   poresph::SteadySettings walls;
//   writeLatticeFile(path, 3, {10, 9, 14}, 2, media::speckle, &walls, {false, false, false});
//   writeLatticeFile(path, 3, {10, 9, 14}, 2, media::cavity, nullptr, {true, true, true});  // pores kept
//   expectEveryRankReadItsRows(result.stats, result.ranks, result.layout, "cavity");  // a by-box solve's
#include <gtest/gtest.h>
#include <petscsys.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "../solver/lattice_medium_file.hpp"
#include "poresph/lattice_box.hpp"
#include "poresph/petsc_rank_input.hpp"
#include "poresph/petsc_solver.hpp"

namespace poresph::test {

inline void writeLatticeFile(const std::filesystem::path& path, int dim, std::array<int, 3> n, int axis,
                             const std::function<bool(int, int, int)>& solid, const DiscretisationSettings* fill,
                             std::array<bool, 3> periodic) {
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) writeLatticeMedium(path, dim, n, axis, solid, fill, periodic);
  MPI_Barrier(PETSC_COMM_WORLD);
}

// A distributed solve of a lattice file ran on every rank (CG + BoomerAMG), each rank's rows its
// box's fluid sites, together the file's.
inline void expectEveryRankReadItsRows(const petsc::PetscSolveStats& stats, const std::vector<petsc::RankInput>& ranks,
                                       const LatticeLayout& layout, const std::string& what) {
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  EXPECT_EQ(stats.ranks, size) << what;
  EXPECT_EQ(stats.ksp_type, "cg") << what;
  EXPECT_EQ(stats.pc_type, "hypre") << what;
  EXPECT_EQ(ranks.size(), std::size_t(size)) << what;
  long long rows = 0;
  for (const petsc::RankInput& in : ranks) rows += in.fluid_sites;
  EXPECT_EQ(rows, layout.fluid_site_count) << what;
  EXPECT_EQ(stats.unknowns, rows) << what;
}

}  // namespace poresph::test
