#pragma once
/// \file steady_tau.hpp
/// The steady-state tortuosity from its fluxes (METHOD.md section 7), shared by solveSteady
/// (steady.hpp) and the distributed steady solve (solver/petsc): tau_ss = n_open J_open / J, with
/// J_open the flux through the same column with no solid, which at h <= dx has a closed form
/// (its steady profile is linear between the held planes, so only the last fluid plane feeds the
/// first outlet plane). Both fluxes are per total cross-section and per unit C_0.
///
/// \code
///   double j_open = poresph::openColumnFluxLinear(particles.frame(), 1e-9, dx, wrap, mirror);
///   double tau = poresph::steadyTau(porosity_open, j_open, flow / area);   // +inf when flow <= 0
/// \endcode
#include <array>

#include "poresph/particle_set.hpp"

namespace poresph {

/// J_open [mol/(m^2 s) per unit C_0] of the solid-free column of `column`'s frame (dim, axis,
/// dx, box; no particle is read) at h <= dx, D_e the free diffusivity, laterally wrapped or
/// mirrored where `wrap` / `mirror` say (every site then has all its neighbours or their images).
double openColumnFluxLinear(const ParticleSet& column, double D_e, double h, const std::array<bool, 3>& wrap,
                            const std::array<bool, 3>& mirror);

/// n_open J_open / J; +infinity when J <= 0 (no open path from inlet to outlet).
double steadyTau(double porosity_open, double flux_open, double flux);

}  // namespace poresph
