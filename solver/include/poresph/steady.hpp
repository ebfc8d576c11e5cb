#pragma once
/// \file steady.hpp
/// Steady-state tortuosity on the transient solver's own operator (METHOD.md section 7):
/// C = 1 on inlet boundary particles, 0 on outlet ones; tau_ss = n_open J_open / J_medium,
/// with J_open the flux through the same column with no solid. Two paths, chosen automatically:
///  - lattice sets (every particle on the dx lattice, one volume, one diffusivity, h <= dx: what
///    mkmedium emits): flood-fill connectivity on the dense box, a matrix-free 27-point operator
///    and conjugate gradients preconditioned by an aggregation multigrid W-cycle
///    (solver/src/multigrid.hpp); 100^3 sites in about a second, 256^3 in a few GB;
///  - any other set: the general sparse operator (cell-list neighbours) with Eigen's conjugate
///    gradients and a diagonal preconditioner.
/// Both stop at ||b - K x|| <= tolerance ||b|| and give the same tau to ~1e-9.
/// Closed pores are excluded. Not connected: connected = false, tau = +infinity,
/// flux = 0 (flux_open is still computed). CG failing to reach `tolerance` throws std::runtime_error.
/// At h <= dx the solid-free column needs no solve: its steady profile is exactly linear between
/// the held planes (only neighbouring planes interact), so its flux is a closed-form lattice sum;
/// for larger h it is solved like the medium.
///
/// \code
///   poresph::SteadySettings s;          // D_e = 1e-9, h = dx
///   poresph::SteadyResult r = poresph::solveSteady(particles, s);
///   if (r.connected) use(r.tau);        // n_open J_open / J
/// \endcode
#include <cstddef>
#include <optional>

#include "poresph/connectivity.hpp"
#include "poresph/particle_set.hpp"

namespace poresph {

struct SteadySettings {
  double D_e = 1e-9;
  double h_factor = 1.0;
  double tolerance = 1e-10;  ///< CG relative residual
  int max_iterations = 0;    ///< 0 = default: 2 n on the general path (Eigen's), 1000 on the lattice path
  int threads = 0;          ///< 0 = all cores; the result does not depend on it
  bool general_path = false; ///< use the general sparse operator even where the lattice path applies
  std::optional<Connectivity> connectivity;  ///< findConnectivity(particles, h) when the caller has it; empty =
                                             ///< found here
};

struct SteadyResult {
  bool connected = false;     ///< an open path joins inlet and outlet; if false, tau = +inf
  double tau = 0.0;           ///< +infinity when not connected
  double flux = 0.0;          ///< J_medium [mol/(m^2 s) per unit C_0], per total cross-section
  double flux_open = 0.0;     ///< J_open, same column with no solid
  double porosity_open = 0.0; ///< open fluid volume / column volume
  int iterations = 0;         ///< CG iterations of the medium's solve
  double residual = 0.0;      ///< its final relative residual
  bool lattice_path = false;  ///< the matrix-free lattice solver ran (else the general sparse operator)
  double wall_seconds = 0.0;
  /// Where the wall time went: connectivity, operator (and multigrid) set-up, the CG solve, the outlet flux.
  double connectivity_seconds = 0.0, setup_seconds = 0.0, solve_seconds = 0.0, flux_seconds = 0.0;
};

SteadyResult solveSteady(const ParticleSet& particles, const SteadySettings& settings);

}  // namespace poresph
