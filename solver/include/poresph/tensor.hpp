#pragma once
/// \file tensor.hpp
/// The effective diffusivity tensor of a periodic medium: the homogenisation cell problem on the
/// transient solver's own SPH operator. The fluid particles are taken as one period of the medium
/// (the box [lo, hi], every axis wrapped); for each axis a, C = x_a + chi with chi periodic, so the
/// mean gradient is the unit vector e_a, and K chi = f is one CG solve (operator.hpp's cellSource).
/// The mean flux of that field is column a of D_eff; then
///   d_p = D_eff / (n D_free)  (pore-space diffusivity relative to free solution: the tensor form
///                              of 1 / tau; n the fluid fraction of the box, D_free the same
///                              operator's diffusivity on a solid-free lattice, so that a
///                              solid-free box gives d_p = I exactly),
///   tau = d_p^-1 (of d_p's symmetric part), principal values and axes by eigen-decomposition.
/// Boundary particles, if any, are ignored. A set whose geometry is not periodic along some axis
/// (ParticleSet::periodic) is wrapped anyway, with a seam: `seamed` says so.
/// A direction without a percolating path has a zero principal d_p: its tau is +infinity (any
/// principal d_p below 1e-6, i.e. tau above 10^6, is taken as such).
///
/// \code
///   poresph::TensorResult t = poresph::solveTensor(particles, {});
///   double tau_zz = t.tau[2][2];             // what a column with periodic sides reads along z
///   double confined = t.confined_tau[2];      // (d_p^-1)_zz ... see TensorResult
/// \endcode
#include <array>

#include "poresph/discretisation.hpp"
#include "poresph/particle_set.hpp"
#include "poresph/system_solver.hpp"

namespace poresph {

/// D_e, h_factor, threads and general_path define the operator; exclude_closed and wrap are set
/// by the solve (every fluid particle an unknown, every axis wrapped).
struct TensorSettings : DiscretisationSettings {
  double tolerance = 1e-10;  ///< CG relative residual per axis
  int max_iterations = 0;    ///< 0 = the operator's default
  const SystemSolver* solver = nullptr;  ///< the cell problems' linear solve; nullptr = built-in CG. Not owned.
};

using Matrix3 = std::array<std::array<double, 3>, 3>;

/// Entries beyond dim (the z row and column in 2-D) are 0; in 2-D principal values and axes are
/// the in-plane ones and the third entries are 0.
struct TensorResult {
  int dim = 3;
  Matrix3 d_p{};               ///< d_p[b][a]: mean flux along b per unit gradient along a, / (n D_free)
  Matrix3 tau{};               ///< inverse of d_p's symmetric part (+inf entries where it is singular)
  std::array<double, 3> principal_tau{};  ///< ascending; +inf along a non-percolating direction
  Matrix3 principal_axes{};    ///< row k: unit vector of principal_tau[k] (sign: positive on the gradient axis)
  std::array<double, 3> axis_angle_deg{};  ///< angle of principal axis k from the gradient axis, 0..90
  double symmetry_defect = 0.0;           ///< |d_p - d_p^T| / |d_p| (Frobenius)
  std::array<double, 3> open_sided_tau{}; ///< per lab axis: 1 / d_p[a][a] (periodic sides, gradient along a)
  std::array<double, 3> confined_tau{};   ///< per lab axis: (d_p^-1)[a][a] (a long column between no-flux walls)
  double porosity = 0.0;        ///< fluid volume / box volume
  double free_diffusivity = 0.0;  ///< D_free [m^2/s]
  bool seamed = false;          ///< some axis is wrapped though the geometry is not periodic along it
  std::array<int, 3> iterations{};
  std::array<double, 3> residual{};
  bool lattice_path = false;
  double wall_seconds = 0.0;
};

TensorResult solveTensor(const ParticleSet& particles, const TensorSettings& settings = {});

/// Throws std::invalid_argument (one line) for settings solveTensor refuses (D_e, h_factor,
/// tolerance in (0, 1), max_iterations >= 0), before any particle is read.
void validateTensorSettings(const TensorSettings& settings);

/// D_free: the SPH operator's diffusivity on the solid-free dx lattice of `dim` dimensions
/// (1/2 sum over the stencil of w r_a^2), which tends to D_e as h / dx grows [m^2/s].
double freeLatticeDiffusivity(int dim, double dx, double D_e, double h);

}  // namespace poresph
