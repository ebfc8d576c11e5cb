#pragma once
/// \file petsc_box_steady.hpp
/// The steady solve of a lattice medium file with distributed input: each rank of
/// PETSC_COMM_WORLD reads only its box of the file (poresph/lattice_box.hpp), builds the matrix
/// rows of the fluid sites it owns from that box alone, and no rank ever holds the whole medium,
/// a particle list or the whole solution. The boxes are the DMDA split PetscSolver uses; the
/// couplings to the neighbours' sites come from a DMDA ghost exchange of their row numbers
/// (across periodic faces too). The operator is the built-in lattice one (METHOD.md's 26-neighbour
/// stencil with the weights of the lattice path, the implied inlet and outlet layers held at 1 and
/// 0, lateral faces walls, periodic or mirror as `settings` wrap and mirror say), solved by the
/// engine's KSP (CG + BoomerAMG, PETSc options override: petsc_solver.hpp). The outlet flux is
/// summed over owned sites and reduced; tau is the built-in formula (steady_tau.hpp), so tau
/// equals solveSteady's on the same file to the solve's tolerance.
///
/// What it takes: the files and settings the built-in solve from a file's sites takes
/// (latticeFileSteadyRefusal, poresph/steady_lattice_file.hpp: a flood-filled schema-3 lattice
/// file, h <= dx, lateral conditions that keep every pore its flood fill kept), so each fluid
/// component touches a held layer and the matrix is SPD without a flood fill of the whole medium.
/// Anything else is refused (std::invalid_argument, one line): sphdiff then reads the medium whole.
/// Collective: every rank calls it alike and every rank throws alike (the message of the lowest
/// rank that failed), MediumError for a file fault.
///
/// \code
///   poresph::petsc::Session session;                       // under mpirun -np N
///   poresph::SteadySettings s;                             // D_e, h_factor, wrap, mirror, tolerance
///   poresph::petsc::BoxSteadyResult r = poresph::petsc::solveSteadyByBox("medium.vdb", s);
///   if (session.rank() == 0) report(r.steady.tau, r.ranks);   // every rank's box and sites
/// \endcode
#include <array>
#include <string>
#include <vector>

#include "poresph/lattice_box.hpp"
#include "poresph/petsc_rank_input.hpp"
#include "poresph/petsc_solver.hpp"
#include "poresph/steady.hpp"

namespace poresph::petsc {

struct BoxSteadyResult {
  SteadyResult steady;  ///< as solveSteady gives it (connectivity_seconds: the reads)
  PetscSolveStats stats;
  LatticeLayout layout;         ///< the file's metadata
  std::vector<RankInput> ranks;  ///< every rank's, on every rank
};

/// Why solveSteadyByBox does not take this file with these settings (one line), or "" when it
/// does: the media and lateral conditions above, h <= dx. Local: no rank talks to another.
std::string boxSteadyRefusal(const LatticeLayout& layout, const SteadySettings& settings);

/// Throws std::invalid_argument for settings or media it does not take (above), a box PETSc
/// cannot split, or options PETSc refuses; MediumError for the file; std::runtime_error when CG
/// does not converge or PETSc fails.
BoxSteadyResult solveSteadyByBox(const std::string& path, const SteadySettings& settings);

}  // namespace poresph::petsc
