#pragma once
/// \file steady.hpp
/// Steady-state tortuosity on the transient solver's own operator (METHOD.md section 7):
/// C = 1 on inlet boundary particles, 0 on outlet ones; tau_ss = n_open J_open / J_medium,
/// with J_open the flux through the same column with no solid. Solved with Eigen's
/// preconditioned conjugate gradients (diagonal preconditioner, Lower|Upper so the product runs on
/// every thread). Closed pores are excluded. Not connected: connected = false, tau = +infinity,
/// flux = 0 (flux_open is still computed). CG failing to reach `tolerance` throws std::runtime_error.
/// At h <= dx the solid-free column needs no solve: its steady profile is exactly linear between
/// the held planes (only neighbouring planes interact); for larger h it is solved like the medium.
///
/// \code
///   poresph::SteadySettings s;          // D_e = 1e-9, h = dx
///   poresph::SteadyResult r = poresph::solveSteady(particles, s);
///   if (r.connected) use(r.tau);        // n_open J_open / J
/// \endcode
#include <cstddef>

#include "poresph/particle_set.hpp"

namespace poresph {

struct SteadySettings {
  double D_e = 1e-9;
  double h_factor = 1.0;
  double tolerance = 1e-10;  ///< CG relative residual
  int max_iterations = 0;    ///< 0 = Eigen's default (2 n)
  int threads = 0;          ///< 0 = all cores
};

struct SteadyResult {
  bool connected = false;     ///< an open path joins inlet and outlet; if false, tau = +inf
  double tau = 0.0;           ///< +infinity when not connected
  double flux = 0.0;          ///< J_medium [mol/(m^2 s) per unit C_0], per total cross-section
  double flux_open = 0.0;     ///< J_open, same column with no solid
  double porosity_open = 0.0; ///< open fluid volume / column volume
  int iterations = 0;         ///< CG iterations of the medium's solve
  double residual = 0.0;      ///< its final relative residual
  double wall_seconds = 0.0;
};

SteadyResult solveSteady(const ParticleSet& particles, const SteadySettings& settings);

}  // namespace poresph
