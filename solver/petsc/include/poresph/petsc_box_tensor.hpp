#pragma once
/// \file petsc_box_tensor.hpp
/// The effective diffusivity tensor (tensor.hpp's homogenisation cell problem) of a lattice
/// medium file with distributed input: each rank of PETSC_COMM_WORLD reads only its box of the
/// file and a one-site halo wrapped across every face (poresph/lattice_box.hpp: the halo beyond a
/// face comes from the opposite side, the cell being one period of the medium), builds the rows
/// of K = the lattice path's 26-neighbour stencil over the fluid sites it owns (every axis
/// wrapped, every fluid site an unknown, closed pores too), the cell sources of the three axes and,
/// after each solve, its part of the three cell fluxes, summed over the ranks. The three solves
/// share one matrix and one preconditioner set-up (the engine's KSP: CG + BoomerAMG, PETSc options
/// override). K is singular (a constant per connected component): the solves are of
/// (shift I + K) chi = f with solveTensor's shift (cell_tensor.hpp), so d_p and tau equal
/// solveTensor's on the same file to the solves' tolerance. No rank holds the whole medium.
///
/// What it takes: a schema-3 lattice file (grid `fluid`) and h <= dx on the lattice operator
/// (not general_path); anything else is refused (std::invalid_argument, one line): sphdiff then
/// reads the medium whole. A file not periodic along some axis is wrapped anyway (seamed), as
/// solveTensor does. Collective: every rank calls it alike and every rank throws alike (the
/// message of the lowest rank that failed), MediumError for a file fault.
///
/// \code
///   poresph::petsc::Session session;                       // under mpirun -np N
///   poresph::TensorSettings s;                             // D_e, h_factor, tolerance
///   poresph::petsc::BoxTensorResult r = poresph::petsc::solveTensorByBox("medium.vdb", s);
///   if (session.rank() == 0) report(r.tensor.tau, r.ranks);   // every rank's box and sites
/// \endcode
#include <string>
#include <vector>

#include "poresph/lattice_box.hpp"
#include "poresph/petsc_rank_input.hpp"
#include "poresph/petsc_solver.hpp"
#include "poresph/tensor.hpp"

namespace poresph::petsc {

struct BoxTensorResult {
  TensorResult tensor;           ///< as solveTensor gives it
  PetscSolveStats stats;         ///< of the three solves (total_iterations: their sum)
  LatticeLayout layout;          ///< the file's metadata
  std::vector<RankInput> ranks;  ///< every rank's, on every rank
};

/// Why solveTensorByBox does not take these settings (one line), or "" when it does. Local.
std::string boxTensorRefusal(const LatticeLayout& layout, const TensorSettings& settings);

/// Throws std::invalid_argument for settings it refuses (above, and those solveTensor refuses),
/// a medium without fluid, a box PETSc cannot split, or options PETSc refuses; MediumError for
/// the file; std::runtime_error when CG does not converge or PETSc fails.
BoxTensorResult solveTensorByBox(const std::string& path, const TensorSettings& settings);

}  // namespace poresph::petsc
