// analyse(): connectivity, transient run, fits, the tau rule, the steady estimate (see analysis.hpp).
#include "poresph/analysis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/validate.hpp"
#include "poresph/discretisation.hpp"
#include "poresph/kernel.hpp"

namespace poresph {
namespace {

using detail::num;

[[noreturn]] void fail(const std::string& m) { throw std::invalid_argument(m); }

// The steady solve, on the transient's discretisation when that leaves closed pores out too (the
// steady problem always does), else on its own.
SteadyResult steadyOn(const Discretisation& disc, const ParticleSet& p, const AnalysisSettings& s) {
  SteadySettings ss;
  static_cast<DiscretisationSettings&>(ss) = s.transient;
  ss.tolerance = s.steady_tolerance;
  ss.solver = s.solver;
  ss.exclude_closed = true;
  return s.transient.exclude_closed ? solveSteady(disc, ss) : solveSteady(p, ss);
}

void markNotConnected(AnalysisResult& r) {
  const double inf = std::numeric_limits<double>::infinity();
  r.connected = false;
  r.tau = inf;
  r.formation_factor = inf;
  r.basis = r.rule.basis = "not connected: no open path from inlet to outlet, tau is infinite";
}

}  // namespace

void reportSteadyOnly(AnalysisResult& r, const SteadyResult& steady, double D_e) {
  if (!steady.connected) {
    r.steady.reset();
    markNotConnected(r);
    return;
  }
  r.connected = true;
  r.steady = steady;
  r.tau = steady.tau;
  r.basis = r.rule.basis = "steady only: the steady-state tau (no transient run)";
  r.d_p = D_e / r.tau;
  r.d_eff_total = r.porosity_open * r.d_p;
  r.formation_factor = D_e / r.d_eff_total;
}

std::vector<double> tvRange(double start, double stop, double step) {
  if (!std::isfinite(start) || !std::isfinite(stop) || !std::isfinite(step) || !(start > 0.0) || stop < start ||
      !(step > 0.0))
    fail("T_v range " + num(start) + ":" + num(stop) + ":" + num(step) + " needs 0 < START <= STOP and STEP > 0");
  const double count = std::floor((stop - start) / step + 1e-9);
  if (count > 1e6) fail("T_v range " + num(start) + ":" + num(stop) + ":" + num(step) + " has over 10^6 times");
  std::vector<double> tv;
  for (long k = 0; k <= long(count); ++k) {
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", start + double(k) * step);
    tv.push_back(std::stod(text));
  }
  return tv;
}

SlabFrame slabFrame(const ParticleSet& p, SlabFaces faces, FreeDiffusivity free, double h_factor) {
  const double diffusivity = free == FreeDiffusivity::Operator ? latticeSecondMoment(p.dim, h_factor) : 1.0;
  if (faces == SlabFaces::ColumnFaces) return {0.0, 1.0, diffusivity};
  const int a = p.axis;
  double in = -HUGE_VAL, out = HUGE_VAL, fluid_lo = HUGE_VAL, fluid_hi = -HUGE_VAL;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.position[i][a];
    if (p.kind[i] == Kind::Inlet) in = std::max(in, x);
    else if (p.kind[i] == Kind::Outlet) out = std::min(out, x);
    else fluid_lo = std::min(fluid_lo, x), fluid_hi = std::max(fluid_hi, x);
  }
  if (!std::isfinite(in) || !std::isfinite(out))
    fail(std::string("particle set has no ") + (std::isfinite(in) ? "outlet" : "inlet") + " boundary particle");
  if (in > p.lo[a] + 1e-9 * p.length() || out < p.hi[a] - 1e-9 * p.length() || in >= fluid_lo || out <= fluid_hi)
    fail("boundary particles must lie beyond the column faces and the fluid (inlet plane at " + num(in) +
         " m, outlet plane at " + num(out) + " m, column " + num(p.lo[a]) + " to " + num(p.hi[a]) + " m)");
  const double L = p.length();
  return {(in - p.lo[a]) / L, (out - in) / L, diffusivity};
}

void validateAnalysis(const ParticleSet& p, const AnalysisSettings& s) {
  validateTransientSettings(p, s.transient);  // the particles, then the transient's settings
  bool inlet = false, outlet = false;
  for (Kind k : p.kind) inlet = inlet || k == Kind::Inlet, outlet = outlet || k == Kind::Outlet;
  if (!inlet || !outlet) fail(std::string("particle set has no ") + (inlet ? "outlet" : "inlet") + " boundary particle");

  // Every setting is checked before the connectivity search (a bad beta must not be hidden
  // behind a "not connected" result).
  const TransientSettings& t = s.transient;
  if (s.tau_at != 0.0) {
    bool found = false;
    for (double o : t.output_tv) found = found || std::abs(o - s.tau_at) <= 1e-12 * o;
    if (!found) fail("tau_at T_v " + num(s.tau_at) + " is not one of the output times");
  }
  validateFitSettings(s.fit);
  slabFrame(p, s.slab_faces, s.free_diffusivity, t.h_factor);
  validateTauRuleSettings(s.rule);
  if (!s.transient_estimate && !s.steady) fail("no estimate asked for: neither the transient nor the steady one");
  if (s.steady) {
    detail::requirePositive(s.steady_tolerance, "steady_tolerance");
    if (s.steady_tolerance >= 1.0) fail("steady_tolerance = " + num(s.steady_tolerance) + " must be below 1");
  }
}

AnalysisResult analyse(const ParticleSet& p, const AnalysisSettings& s) {
  const auto start = std::chrono::steady_clock::now();
  validateAnalysis(p, s);
  AnalysisResult r;
  const Discretisation disc(p, s.transient);
  const Connectivity& conn = disc.connectivity();
  r.n_particles = p.size();
  double v_fluid = 0.0, v_open = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::Fluid) {
      ++r.n_boundary;
      continue;
    }
    ++r.n_fluid;
    v_fluid += p.volume[i];
    if (conn.open[i]) ++r.n_fluid_open, v_open += p.volume[i];
  }
  r.n_fluid_closed = r.n_fluid - r.n_fluid_open;
  r.porosity_fluid = v_fluid / p.columnVolume();
  r.porosity_open = v_open / p.columnVolume();
  if (s.refuse_closed && r.n_fluid_closed > 0)
    fail("medium claims flood_filled, but " + std::to_string(r.n_fluid_closed) +
         " fluid particles are not connected to either end (closed pores left in the particle set)");

  if (s.tensor) {
    TensorSettings ts;
    static_cast<DiscretisationSettings&>(ts) = s.transient;
    ts.tolerance = s.steady_tolerance;
    ts.solver = s.solver;
    r.tensor = solveTensor(p, ts);
  }

  r.connected = conn.spans;
  if (!r.connected) {
    markNotConnected(r);
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }

  r.slab = slabFrame(p, s.slab_faces, s.free_diffusivity, s.transient.h_factor);
  if (!s.transient_estimate) {
    reportSteadyOnly(r, steadyOn(disc, p, s), s.transient.D_e);
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }
  r.transient = runTransient(disc, s.transient);
  std::vector<TauSample> samples;
  for (const Profile& prof : r.transient.profiles) {
    TimePoint tp;
    tp.profile = prof;
    tp.fit = fitTau(prof, s.fit, r.slab);
    tp.d_p = s.transient.D_e / tp.fit.tau;
    tp.d_eff_total = r.porosity_open * tp.d_p;
    samples.push_back({prof.tv, tp.fit.tau, tp.fit.r2});
    r.series.push_back(std::move(tp));
  }
  r.rule = applyTauRule(samples, s.rule);
  r.chosen = r.rule.index;
  r.basis = r.rule.basis;
  if (s.tau_at != 0.0) {
    for (std::size_t k = 0; k < samples.size(); ++k)
      if (std::abs(samples[k].tv - s.tau_at) <= 1e-12 * s.tau_at) r.chosen = k;
    r.basis = "fixed: the output time T_v = " + num(s.tau_at) + " (tau_at)";
  }
  r.tau = samples[r.chosen].tau;
  r.r2 = samples[r.chosen].r2;
  r.tv_chosen = samples[r.chosen].tv;
  r.d_p = s.transient.D_e / r.tau;
  r.d_eff_total = r.porosity_open * r.d_p;
  r.formation_factor = s.transient.D_e / r.d_eff_total;

  if (s.steady) {
    r.steady = steadyOn(disc, p, s);
    if (r.steady->connected && std::isfinite(r.steady->tau) && r.steady->tau > 0.0)
      r.steady_relative_difference = (r.tau - r.steady->tau) / r.steady->tau;
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

AnalysisResult analyse(const Medium& medium, AnalysisSettings settings) {
  settings.refuse_closed = medium.info.flood_filled;
  return analyse(medium.particles, settings);
}

}  // namespace poresph
