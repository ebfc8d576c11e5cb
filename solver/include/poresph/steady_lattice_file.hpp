#pragma once
/// \file steady_lattice_file.hpp
/// The steady solve of a lattice medium file from its sites alone: the file's fluid grid is read
/// as one byte per site (poresph/lattice_box.hpp) and the lattice operator is built from it, with
/// the implied inlet and outlet layers held at 1 and 0. No particle set is made, so a large image
/// costs what the solve needs (about 120 bytes per open site on the lattice path instead of 175
/// through readMedium and solveSteady). The operator, the multigrid-preconditioned CG, the outlet
/// flux and tau are solveSteady's (steady.hpp): on the same file and settings the result is the
/// same to the last bit.
///
/// What it takes: a schema-3 lattice file with flood_filled set, h <= dx, the lattice operator
/// (general_path unset), and lateral conditions that keep every pore the file's flood fill kept
/// (mkmedium removes every pore that reaches neither end face, with its --h-factor, wrapping its
/// periodic axes): then each fluid site joins a held layer and no connectivity search is needed.
/// That holds when the solve's h is at least the fill's (generator_params.h_factor, where given)
/// and the solve wraps every lateral axis the file is periodic along. latticeFileSteadyRefusal
/// says why a file or settings are not taken; the distributed solve (solver/petsc) takes the same.
///
/// \code
///   poresph::SteadySettings s;                                      // D_e, h_factor, wrap, mirror
///   poresph::LatticeLayout l = poresph::readLatticeLayout("medium.vdb");
///   if (poresph::latticeFileSteadyRefusal(l, s).empty()) {
///     poresph::LatticeFileSteady r = poresph::solveSteadyFromLatticeFile("medium.vdb", s);
///     use(r.steady.tau);
///   }
/// \endcode
#include <cstddef>
#include <string>

#include "poresph/lattice_box.hpp"
#include "poresph/steady.hpp"

namespace poresph {

struct LatticeFileSteady {
  SteadyResult steady;      ///< as solveSteady gives it (connectivity_seconds: the read)
  LatticeLayout layout;     ///< the file's metadata
  std::size_t voxels_read = 0;  ///< the fluid and solid sites the read kept
};

/// Why a steady solve from the sites alone does not take this file with these settings (one
/// line), or "" when it does (above).
std::string latticeFileSteadyRefusal(const LatticeLayout& layout, const SteadySettings& settings);

/// Throws std::invalid_argument for settings or a file it does not take (the refusal's line),
/// MediumError for a damaged file, std::runtime_error when CG does not converge.
LatticeFileSteady solveSteadyFromLatticeFile(const std::string& path, const SteadySettings& settings);
/// The same on the layout of the file at layout.path that the caller has read already (the read
/// of the metadata, a forked reader of its own, is then not made twice; steady.wall_seconds
/// starts from the sites' read). The sites' counts are checked against it.
LatticeFileSteady solveSteadyFromLatticeFile(const LatticeLayout& layout, const SteadySettings& settings);

}  // namespace poresph
