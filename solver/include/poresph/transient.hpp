#pragma once
/// \file transient.hpp
/// Transient SPH diffusion of METHOD.md section 3: C = 1 on the open fluid particles at t = 0,
/// boundary particles held at C = 0, integrated with Heun's predictor-corrector; slice-averaged
/// profiles recorded at the requested time factors T_v = D_e t / L^2.
/// Heun is the default; BDF2 and Crank-Nicolson are implicit (one preconditioned CG solve per
/// step), their step not bound by beta: see docs/PERFORMANCE.md for choosing dt.
/// Every integrator runs on a Discretisation (discretisation.hpp), which chooses between the
/// lattice implementation (Heun: one fused stencil sweep per step; implicit: matrix-free CG with
/// an aggregation-multigrid preconditioner) and the general sparse one (any positions,
/// per-particle D and V; implicit: CG with the multigrid built on the assembled operator).
/// `general_path` forces the second.
///
/// \code
///   poresph::TransientSettings s;
///   s.output_tv = {0.05, 0.1, 0.2};
///   s.integrator = poresph::Integrator::BDF2;  // optional: implicit, 200 steps per unit T_v by default
///   poresph::TransientResult r = poresph::runTransient(particles, s);
///   for (const auto& p : r.profiles) use(p.tv, p.X, p.C);
/// \endcode
#include <cstddef>
#include <functional>
#include <vector>

#include "poresph/discretisation.hpp"
#include "poresph/particle_set.hpp"

namespace poresph {

/// Slice-averaged concentration at one output time: one entry per lattice slice normal to the
/// gradient axis that holds at least one averaged particle (open fluid; all fluid with profile_closed).
struct Profile {
  double tv = 0.0;           ///< time factor reached
  std::vector<double> X;     ///< slice centre / L
  std::vector<double> C;     ///< volume-weighted mean C / C_0 over the slice's open (profile_closed: all) fluid particles
  std::vector<int> count;    ///< particles averaged in each slice
};

struct TransientProgress {
  long step = 0, total_steps = 0;
  double tv = 0.0;
  double elapsed_seconds = 0.0;
};

/// Time integrator. Heun: explicit, dt = beta h^2 / D_max. BDF2 (started by one backward-Euler step)
/// and CrankNicolson (started by four backward-Euler half steps, Rannacher): implicit, second order,
/// L-stable start so the discontinuous initial state does not ring; dt = TransientSettings::dt,
/// dt_factor times Heun's step, or L^2 / (D_e steps_per_tv).
enum class Integrator { Heun, BDF2, CrankNicolson };

/// D_e, h_factor, threads, general_path and exclude_closed (DiscretisationSettings) define the
/// operator; exclude_closed = false makes every fluid particle dynamic (for sets without boundary
/// particles, e.g. conservation checks). Results are bit-identical for any thread count.
struct TransientSettings : DiscretisationSettings {
  double beta = 0.0;         ///< dt = beta h^2 / D_max; 0 = default (0.125 in 3-D, 0.1 in 2-D)
  bool force_beta = false;   ///< allow beta >= 0.15 (unstable territory)
  std::vector<double> output_tv;    ///< output times, ascending, > 0
  std::vector<double> initial;      ///< optional per-particle initial C / C_0 of the fluid particles (empty = 1)
  std::vector<double> snapshot_tv;  ///< times at which to keep every particle's C (subset of output_tv)
  bool profile_closed = false;      ///< also average closed fluid particles (at their initial C) into the
                                    ///< profiles, as the paper did: shows how closed pores spoil the fit
  bool single_precision = false;    ///< lattice stencil: float state (half the memory traffic, 1.3-1.7x less CPU);
                                    ///< profiles move by < 2e-5, tau by 1e-5 to 4e-5 (docs/PERFORMANCE.md). Ignored on the
                                    ///< general path.
  Integrator integrator = Integrator::Heun;
  double dt = 0.0;                  ///< implicit step [s]; 0 = from dt_factor or steps_per_tv. Must be 0 for Heun.
  double dt_factor = 0.0;           ///< implicit step / Heun's step, when dt = 0 and this is > 0. Must be 0 for Heun.
  double steps_per_tv = 200.0;      ///< implicit, when dt = dt_factor = 0: dt = L^2 / (D_e steps_per_tv). tau's
                                    ///< error falls as 1/steps_per_tv^2, about 2e-4 relative at 200 whatever the
                                    ///< medium's size (docs/PERFORMANCE.md, "Choosing the implicit step").
                                    ///< Each output interval is split into equal steps of at most dt.
  double cg_tolerance = 1e-6;       ///< implicit: CG relative residual per step (moves tau by ~4e-6 relative
                                    ///< against 1e-8 on the paper column; 1e-4 is too loose: 1 %)
  std::function<void(const TransientProgress&)> progress;  ///< called now and then, may be empty
};

struct TransientResult {
  std::vector<Profile> profiles;              ///< one per output time
  std::vector<std::vector<double>> snapshots; ///< per snapshot time: C of every particle (input order)
  std::vector<bool> open;                     ///< per particle: dynamic fluid (connected to a boundary)
  bool lattice_path = false;                  ///< the lattice operator ran (Heun stencil or implicit matrix-free CG)
  double dt = 0.0, beta = 0.0, h = 0.0;       ///< dt: the step used (implicit: before splitting intervals evenly)
  double dt_explicit = 0.0;                   ///< beta h^2 / D_max (= dt for Heun)
  Integrator integrator = Integrator::Heun;
  long steps = 0;
  long linear_solves = 0, cg_iterations = 0;  ///< implicit integrators: CG solves and their total iterations
  std::size_t n_fluid_open = 0, n_fluid_closed = 0, n_boundary = 0;
  std::size_t n_interactions = 0;             ///< interacting ordered pairs in the operator
  double wall_seconds = 0.0;
};

/// Throws std::invalid_argument with a one-line message naming the bad setting or particle data.
/// Snapshots hold 0 on boundary particles and C_0 = 1 on closed fluid particles. When no fluid
/// particle is open, no step is taken and every profile is empty (X, C, count of size 0).
/// Output times are hit exactly: the last step before each is shortened.
TransientResult runTransient(const ParticleSet& particles, const TransientSettings& settings);

/// The same on a discretisation already built; its settings must equal the DiscretisationSettings
/// part of `settings` (std::invalid_argument otherwise, so that no typed value is silently ignored).
TransientResult runTransient(const Discretisation& discretisation, const TransientSettings& settings);

/// Throws std::invalid_argument (one line naming the setting) unless runTransient can run these
/// settings on the particles; runs nothing.
void validateTransientSettings(const ParticleSet& particles, const TransientSettings& settings);

/// Default beta for the dimension: 0.125 in 3-D, 0.1 in 2-D (the paper's choices).
double defaultBeta(int dim);

}  // namespace poresph
