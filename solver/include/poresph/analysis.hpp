#pragma once
/// \file analysis.hpp
/// The whole measurement in one call: connectivity check, transient SPH run (runTransient), the
/// eq. 12 fit at every output time (fitTau), the reported tau by the paper's rule (applyTauRule),
/// the steady-state estimate on the same operator (solveSteady) and the derived quantities
/// D_p = D_e / tau, D_eff,total = n_open D_e / tau and F = D_e / D_eff,total (METHOD.md 1, 5, 7).
///
/// A medium with no open path from inlet to outlet is not an error: the result says
/// connected = false, tau = +infinity, D_p = D_eff,total = 0, and nothing is simulated.
/// Bad particle data or settings throw std::invalid_argument (one line) before any work is done.
///
/// \code
///   poresph::AnalysisSettings s;
///   s.transient.output_tv = poresph::tvRange(0.02, 0.6, 0.02);
///   poresph::AnalysisResult r = poresph::analyse(particles, s);
///   if (r.connected) std::cout << "tau = " << r.tau << " (steady " << r.steady->tau << ")\n";
/// \endcode
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "poresph/fit.hpp"
#include "poresph/medium_file.hpp"
#include "poresph/particle_set.hpp"
#include "poresph/steady.hpp"
#include "poresph/tau_rule.hpp"
#include "poresph/tensor.hpp"
#include "poresph/transient.hpp"

namespace poresph {

/// Where eq. 12's C = 0 faces sit for the fit (METHOD.md section 4 as amended).
enum class SlabFaces {
  /// On the innermost held boundary planes: the inlet particles' largest and the outlet
  /// particles' smallest coordinate along the axis (for mkmedium's lattice, dx/2 outside each
  /// face, a slab of L + dx). That is where the operator holds C = 0, so an n = 1 column fits
  /// tau = 1 up to the kernel's own O(dx^2) error instead of (1 + dx/L)^2 (docs/SPHDIFF.md).
  HeldPlanes,
  /// On the column faces x = 0 and x = L, the literal X = x/L of METHOD.md section 4 (before
  /// the amendment): tau then carries a +2 dx/L bias.
  ColumnFaces,
};

/// The free diffusivity eq. 12's T_v / tau is measured against (METHOD.md section 4 as amended).
enum class FreeDiffusivity {
  /// The operator's own: M D_e, M the kernel's lattice second moment at h/dx (kernel.hpp), the
  /// diffusivity the discrete operator gives a column with no solid. tau is then the ratio of
  /// free to effective diffusivity of the same discrete operator, as the steady tau is (its J_open
  /// comes from the same operator), and an n = 1 column fits tau -> 1 as it widens.
  Operator,
  /// D_e itself (the paper's literal eq. 12): tau then carries the factor 1 / M.
  Nominal,
};

struct AnalysisSettings {
  TransientSettings transient;  ///< D_e, h_factor, beta, output and snapshot times, threads, progress
  FitSettings fit;              ///< series terms of eq. 12
  SlabFaces slab_faces = SlabFaces::HeldPlanes;  ///< where eq. 12's C = 0 faces sit
  FreeDiffusivity free_diffusivity = FreeDiffusivity::Operator;  ///< eq. 12's free diffusivity
  TauRuleSettings rule;         ///< |d tau/d T_v| and R^2 thresholds of the reported tau
  /// > 0: report tau at this output time instead of the rule's choice (the paper's porosity
  /// sweep takes T_v = 0.2); it must be one of transient.output_tv. The rule is still evaluated.
  double tau_at = 0.0;
  /// Run the transient and fit it. false: the steady estimate alone (steady must be set), which
  /// then is the reported tau (basis "steady only: ..."); series is empty and no rule is applied.
  bool transient_estimate = true;
  bool steady = true;           ///< also run solveSteady
  double steady_tolerance = 1e-10;
  /// The steady and tensor linear solves (system_solver.hpp); nullptr = the built-in CG. Not owned.
  const SystemSolver* solver = nullptr;
  /// Also compute the effective diffusivity tensor (solveTensor, with steady_tolerance) of the
  /// fluid particles as one period of the medium, whether or not the column is connected.
  bool tensor = false;
  /// Refuse fluid particles that are not connected to either end (closed pores): set when the
  /// medium file claims it was flood-filled, so a broken generator is caught, not silently fixed.
  bool refuse_closed = false;
};

/// One output time: the profile, its fit and the quantities derived from that fit.
struct TimePoint {
  Profile profile;
  FitResult fit;
  double d_p = 0.0;          ///< D_e / tau [m^2/s]
  double d_eff_total = 0.0;  ///< n_open D_e / tau [m^2/s]
};

struct AnalysisResult {
  bool connected = false;            ///< an open path joins inlet and outlet
  std::size_t n_particles = 0, n_fluid = 0, n_fluid_open = 0, n_fluid_closed = 0, n_boundary = 0;
  double porosity_fluid = 0.0;       ///< volume of all fluid particles / column volume
  double porosity_open = 0.0;        ///< volume of the open fluid particles / column volume

  SlabFrame slab;                    ///< eq. 12's slab in profile coordinates (from settings.slab_faces)
  std::vector<TimePoint> series;     ///< one per output time (empty when not connected)
  TauRuleResult rule;                ///< the rule's own choice and its inputs (slopes, holds)
  std::size_t chosen = 0;            ///< index into series of the reported tau
  std::string basis;                 ///< one line: how the reported tau was chosen
  double tau = 0.0;                  ///< reported tau; +infinity when not connected
  double r2 = 0.0, tv_chosen = 0.0;  ///< at the reported tau (0 when not connected)
  double d_p = 0.0, d_eff_total = 0.0;
  double formation_factor = 0.0;     ///< D_e / D_eff,total; +infinity when not connected

  std::optional<SteadyResult> steady;             ///< when settings.steady and connected
  std::optional<double> steady_relative_difference; ///< (tau - tau_steady) / tau_steady
  std::optional<TensorResult> tensor;              ///< when settings.tensor

  TransientResult transient;         ///< dt, beta, h, steps, snapshots, ... (default when not connected)
  double wall_seconds = 0.0;
};

/// Runs the measurement. Throws std::invalid_argument on bad particles or settings, or when
/// settings.refuse_closed and closed fluid particles are found.
AnalysisResult analyse(const ParticleSet& particles, const AnalysisSettings& settings);

/// The same for a medium read from a file: refuse_closed is set from info.flood_filled.
AnalysisResult analyse(const Medium& medium, AnalysisSettings settings);

/// The slab eq. 12 is fitted on: C = 0 faces where `faces` says, in the coordinates X = x/L of the
/// profiles, and the free diffusivity `free` at h = h_factor dx. Throws std::invalid_argument when
/// the held planes do not enclose the fluid (no inlet or outlet particle, or one inside the column).
SlabFrame slabFrame(const ParticleSet& particles, SlabFaces faces, FreeDiffusivity free, double h_factor);

/// The steady-only estimate as analyse() reports it (transient_estimate = false) from a steady
/// result obtained elsewhere (sphdiff's distributed solve): connected, tau = the steady tau,
/// basis, D_p, D_eff,total (from r.porosity_open) and F; when the steady result is not
/// connected, tau = F = +infinity and no steady result, as analyse() gives a disconnected medium.
void reportSteadyOnly(AnalysisResult& r, const SteadyResult& steady, double D_e);

/// Checks every setting (and the particles) the way analyse() does, without running anything.
void validateAnalysis(const ParticleSet& particles, const AnalysisSettings& settings);

/// START, START + STEP, ... up to STOP (included when it falls on the grid, to 1e-9 of a step);
/// each value rounded to 12 significant digits so that 0.2 is 0.2. Throws std::invalid_argument
/// unless 0 < START <= STOP and STEP > 0, all finite.
std::vector<double> tvRange(double start, double stop, double step);

}  // namespace poresph
