#pragma once
/// \file discretisation.hpp
/// The SPH diffusion operator of METHOD.md section 3 on one particle set, built once and shared
/// by every solver: the transient integrators (runTransient), the steady solve (solveSteady) and
/// analyse(), which builds one and runs both on it. It owns what those solvers have in common:
/// the connectivity (closed pores), which particles are unknowns, the choice between the lattice
/// implementation (every particle on the dx lattice with one volume and one diffusivity, h <= dx:
/// what mkmedium emits; dense-box stencil, flood fill, multigrid) and the general one (any
/// particle set: cell-list neighbours, assembled sparse operator), and the operator itself.
///
/// The boundary conditions are METHOD.md's: boundary (inlet and outlet) particles are held, fluid
/// particles are the unknowns, except closed pores when exclude_closed is set (fluid that no
/// interaction path joins to a boundary particle: it would make the steady system singular and it
/// never exchanges mass).
///
/// The particle set is referenced, not copied: it must outlive the discretisation. Parts that
/// only some solvers need (the assembled or matrix-free operator) are built on first use, so a
/// discretisation is not for concurrent use by several threads.
///
/// \code
///   poresph::DiscretisationSettings d;  // D_e = 1e-9, h = dx
///   poresph::Discretisation disc(particles, d);
///   if (disc.connectivity().spans) {
///     poresph::TransientResult t = poresph::runTransient(disc, transient_settings);
///     poresph::SteadyResult s = poresph::solveSteady(disc, steady_settings);
///   }
/// \endcode
#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <vector>

#include "poresph/connectivity.hpp"
#include "poresph/particle_set.hpp"

namespace poresph {

namespace detail {
class Operator;
struct LatticeGrid;
}  // namespace detail

/// Thrown by a solver whose settings' `cancel` flag was set while it ran: the run stops at its
/// next check (between batches of time steps, between iterations of the built-in CG) and its
/// results are lost; nothing else is.
struct Cancelled : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// What a discretisation is built from, besides the particles. TransientSettings and
/// SteadySettings extend it, so a solver run on a particle set builds its own from them.
struct DiscretisationSettings {
  double D_e = 1e-9;          ///< free-solution diffusivity [m^2/s]
  double h_factor = 1.0;      ///< smoothing length h = h_factor * dx
  int threads = 0;            ///< 0 = all cores; no result depends on it
  bool general_path = false;  ///< use the general sparse operator even where the lattice one applies
  /// Hold closed fluid particles fixed (not unknowns). false: every fluid particle is an unknown
  /// (for sets without boundary particles, e.g. conservation checks); the steady solve needs true.
  bool exclude_closed = true;
  /// Axes the operator wraps: a particle near one face interacts with those near the opposite
  /// face, the period being the box (hi - lo). The column solvers wrap lateral axes only (the
  /// gradient axis has its boundary layers); a set without boundary particles may wrap every axis
  /// (the tensor's cell). Every particle must lie in the box along a wrapped axis.
  std::array<bool, 3> wrap{false, false, false};
  /// Lateral axes whose faces are mirror planes: a particle near a face also interacts with the
  /// mirror images of its neighbours across it, so a no-flux wall that is a symmetry plane of the
  /// medium has the kernel support of the medium's interior (without them the wall drops the
  /// support beyond it, which reads as extra resistance). Not with wrap on the same axis, nor on
  /// the gradient axis; every particle must lie in the box along a mirrored axis.
  std::array<bool, 3> mirror{false, false, false};
  /// May be set (from another thread) to stop the run: the transient looks at it between batches
  /// of steps (about 0.1 s each), the steady and tensor solves between CG iterations (the built-in
  /// CG; not an outside SystemSolver), and they throw Cancelled. Set-up (connectivity, multigrid
  /// hierarchy) runs to its end first. Not owned; null: never cancelled.
  const std::atomic<bool>* cancel = nullptr;
  bool wrapsAny() const { return wrap[0] || wrap[1] || wrap[2]; }
  /// Some axis is wrapped or mirrored: the operator reaches across a face.
  bool imagesAny() const { return wrapsAny() || mirror[0] || mirror[1] || mirror[2]; }
};

class Discretisation {
 public:
  /// Validates the particles and settings (std::invalid_argument, one line), detects the lattice
  /// and finds the connectivity.
  Discretisation(const ParticleSet& particles, const DiscretisationSettings& settings = {});
  ~Discretisation();
  /// The operator refers to the discretisation's own members: it stays where it was built.
  Discretisation(const Discretisation&) = delete;
  Discretisation& operator=(const Discretisation&) = delete;

  const ParticleSet& particles() const { return *particles_; }
  const DiscretisationSettings& settings() const { return settings_; }
  double h() const { return settings_.h_factor * particles_->dx; }
  /// Threads the solvers use: the setting resolved, and no more than the set's size is worth.
  int threads() const { return threads_; }
  const Connectivity& connectivity() const { return connectivity_; }
  /// Per particle: an unknown (open fluid, or every fluid particle when exclude_closed is false).
  const std::vector<bool>& unknowns() const { return unknowns_; }
  /// Wall time the constructor took (validation, lattice detection, connectivity).
  double buildSeconds() const { return build_seconds_; }
  /// The lattice implementation applies (and general_path is not set).
  bool onLattice() const { return lattice_ != nullptr; }

  /// The dense box of a lattice set, or nullptr (the solvers' access; see solver/src).
  const detail::LatticeGrid* lattice() const { return lattice_.get(); }
  /// The operator in the solvers' symmetric form, built on first use (solver/src/discretisation).
  const detail::Operator& op() const;

 private:
  const ParticleSet* particles_;
  DiscretisationSettings settings_;
  int threads_ = 1;
  double build_seconds_ = 0.0;
  std::unique_ptr<detail::LatticeGrid> lattice_;
  Connectivity connectivity_;
  std::vector<bool> unknowns_;
  mutable std::unique_ptr<detail::Operator> op_;
};

}  // namespace poresph
