#pragma once
/// \file steady.hpp
/// Steady-state tortuosity on the transient solver's own operator (METHOD.md section 7):
/// C = 1 on inlet boundary particles, 0 on outlet ones; tau_ss = n_open J_open / J_medium,
/// with J_open the flux through the same column with no solid. One conjugate-gradient solve on the
/// Discretisation's operator (discretisation.hpp):
///  - lattice sets (what mkmedium emits): the matrix-free 27-point operator, preconditioned by an
///    aggregation multigrid W-cycle (solver/src/linear/multigrid.hpp); 100^3 sites in about a
///    second, 256^3 in a few GB;
///  - any other set (sub-voxel cut cells, per-particle V and D, off-lattice positions): the
///    assembled general operator with the same multigrid, its unknowns aggregated by position.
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
#include <array>
#include <cstddef>

#include "poresph/discretisation.hpp"
#include "poresph/particle_set.hpp"
#include "poresph/system_solver.hpp"

namespace poresph {

/// D_e, h_factor, threads and general_path (DiscretisationSettings) define the operator;
/// exclude_closed must stay true (closed pores would make the system singular).
struct SteadySettings : DiscretisationSettings {
  double tolerance = 1e-10;  ///< CG relative residual
  int max_iterations = 0;    ///< 0 = default: 2 n on the general path, 1000 on the lattice path
  /// The medium's linear solve (system_solver.hpp); nullptr = the built-in CG. Not owned. The
  /// solid-free column, where it needs a solve (h > dx), always uses the built-in one.
  const SystemSolver* solver = nullptr;
};

struct SteadyResult {
  bool connected = false;     ///< an open path joins inlet and outlet; if false, tau = +inf
  double tau = 0.0;           ///< +infinity when not connected
  double flux = 0.0;          ///< J_medium [mol/(m^2 s) per unit C_0], per total cross-section
  double flux_open = 0.0;     ///< J_open, same column with no solid
  double porosity_open = 0.0; ///< open fluid volume / column volume
  /// The column's volume-mean flux vector over the axial flux (1 on the gradient axis): with
  /// periodic lateral faces the lateral entries are the mean lateral flux an anisotropic medium
  /// carries (d_p,ba / d_p,aa of the tensor for a long column); between walls they are ~0.
  std::array<double, 3> flux_direction{0, 0, 0};
  int iterations = 0;         ///< CG iterations of the medium's solve
  double residual = 0.0;      ///< its final relative residual
  bool lattice_path = false;  ///< the matrix-free lattice solver ran (else the general sparse operator)
  double wall_seconds = 0.0;
  /// Where the wall time went: the discretisation (lattice detection, connectivity), operator and
  /// preconditioner set-up, the CG solve, the outlet flux.
  double connectivity_seconds = 0.0, setup_seconds = 0.0, solve_seconds = 0.0, flux_seconds = 0.0;
};

SteadyResult solveSteady(const ParticleSet& particles, const SteadySettings& settings);

/// Throws std::invalid_argument (one line) for settings no steady solve takes (D_e, h_factor,
/// tolerance, max_iterations, exclude_closed): what solveSteady checks before any work.
void validateSteadySettings(const SteadySettings& settings);

/// The same on a discretisation already built (analyse() shares one with the transient); its
/// settings must equal the DiscretisationSettings part of `settings` (std::invalid_argument).
SteadyResult solveSteady(const Discretisation& discretisation, const SteadySettings& settings);

}  // namespace poresph
