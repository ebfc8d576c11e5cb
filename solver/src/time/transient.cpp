// runTransient: validation, closed-pore exclusion, the time loop that lands on every output time,
// slice-averaged profiles and snapshots. The operator itself lives behind detail::Stepper.
#include "poresph/transient.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <stdexcept>

#include "common/validate.hpp"
#include "time/stepper.hpp"

namespace poresph {

double defaultBeta(int dim) { return dim == 2 ? 0.1 : 0.125; }

namespace {

constexpr double kMaxSteps = 1e9;  // days of computing on any medium: a typed step this small is a mistake

/// validateTransientSettings without the particle checks (a Discretisation has made them).
void validateSettings(const ParticleSet& p, const TransientSettings& s) {
  const double beta = s.beta == 0.0 ? defaultBeta(p.dim) : s.beta;
  detail::requireMeaningful(s);
  if (!std::isfinite(beta) || beta <= 0.0 || (beta >= 0.15 && !s.force_beta)) {
    std::ostringstream m;
    m << "beta = " << beta << " must be in (0, 0.15) for a stable explicit step (force it to run >= 0.15)";
    throw std::invalid_argument(m.str());
  }
  if (s.single_precision && p.dim == 3 && (s.wrap[2] || s.mirror[2]))
    throw std::invalid_argument("single-precision Heun is not available with z wrapped or mirrored");
  if (s.integrator == Integrator::Heun && (s.dt != 0.0 || s.dt_factor != 0.0))
    throw std::invalid_argument(std::string(s.dt != 0.0 ? "dt" : "dt_factor") +
                                " is for the implicit integrators; Heun's step is set by beta");
  if (s.integrator != Integrator::Heun) {
    if (s.dt != 0.0) detail::requirePositive(s.dt, "dt");
    if (s.dt_factor != 0.0) detail::requirePositive(s.dt_factor, "dt_factor");
    if (s.dt == 0.0 && s.dt_factor == 0.0) detail::requirePositive(s.steps_per_tv, "steps_per_tv");
    detail::requirePositive(s.cg_tolerance, "cg_tolerance");
    if (s.cg_tolerance >= 1.0)
      throw std::invalid_argument("cg_tolerance = " + detail::num(s.cg_tolerance) +
                                  " must be below 1: a relative residual of 1 stops CG before its first iteration");
  }
  if (s.output_tv.empty()) throw std::invalid_argument("output_tv is empty: give at least one output time");
  for (std::size_t k = 0; k < s.output_tv.size(); ++k) {
    const double tv = s.output_tv[k];
    if (!std::isfinite(tv) || tv <= 0.0 || (k > 0 && tv <= s.output_tv[k - 1])) {
      std::ostringstream m;
      m << "output_tv[" << k << "] = " << tv << " must be finite, > 0 and above the previous output time";
      throw std::invalid_argument(m.str());
    }
  }
  for (double tv : s.snapshot_tv) {
    bool found = false;
    for (double o : s.output_tv) found = found || std::abs(o - tv) <= 1e-12 * o;
    if (!found) {
      std::ostringstream m;
      m << "snapshot_tv " << tv << " is not one of output_tv";
      throw std::invalid_argument(m.str());
    }
  }
  if (!s.initial.empty()) {
    if (s.initial.size() != p.size())
      throw std::invalid_argument("initial has " + std::to_string(s.initial.size()) + " values for " +
                                  std::to_string(p.size()) + " particles");
    for (double c : s.initial)
      if (!std::isfinite(c)) throw std::invalid_argument("initial holds a non-finite concentration");
  }
  // The number of steps, at most (the largest diffusivity of any particle sets the explicit
  // step), so that an absurd step is refused before the work instead of overflowing a count.
  double d_max = 0.0;
  for (double d : p.diffusivity) d_max = std::max(d_max, s.D_e * d);
  const double h = s.h_factor * p.dx, t_scale = p.length() * p.length() / s.D_e;
  const double dt = s.integrator == Integrator::Heun ? beta * h * h / d_max
                    : s.dt > 0.0                     ? s.dt
                    : s.dt_factor > 0.0              ? s.dt_factor * beta * h * h / d_max
                                                     : t_scale / s.steps_per_tv;
  double steps = 0.0, t = 0.0;
  for (double tv : s.output_tv) {
    steps += std::max(1.0, std::ceil((tv * t_scale - t) / dt));
    t = tv * t_scale;
  }
  if (!(steps <= kMaxSteps)) {
    std::ostringstream m;
    m << "a time step of " << dt << " s needs " << steps << " steps to reach T_v = " << s.output_tv.back()
      << " (more than " << kMaxSteps << "): "
      << (s.integrator == Integrator::Heun ? "check D_e, h_factor and beta" : "raise dt, dt_factor or lower steps_per_tv");
    throw std::invalid_argument(m.str());
  }
}

/// Throws std::runtime_error when a profile shows the explicit step diverging: a non-finite mean
/// or one far outside the range of the initial and held values (diffusion cannot leave it).
void requireBounded(const Profile& pr, double lo, double hi, const TransientSettings& s, double beta) {
  const double margin = 0.5 * std::max(hi - lo, 1.0);
  for (double c : pr.C)
    if (!std::isfinite(c) || c < lo - margin || c > hi + margin) {
      std::ostringstream m;
      m << "the solution diverged by T_v = " << pr.tv << " (a slice mean of " << c << ", outside [" << lo << ", "
        << hi << "])";
      if (s.integrator == Integrator::Heun) m << ": beta = " << beta << " is beyond the explicit step's stable range";
      throw std::runtime_error(m.str());
    }
}

/// Slice index along the gradient axis: floor(x / dx), clamped to the column's N slices.
std::vector<int> sliceOf(const ParticleSet& p, int& slices) {
  slices = std::max(1, int(std::lround(p.length() / p.dx)));
  std::vector<int> s(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int k = int(std::floor((p.position[i][p.axis] - p.lo[p.axis]) / p.dx));
    s[i] = std::clamp(k, 0, slices - 1);
  }
  return s;
}

Profile makeProfile(double tv, const ParticleSet& p, const std::vector<bool>& averaged, const std::vector<int>& slice,
                    int slices, const std::vector<double>& c) {
  // Volume-weighted: the pore-averaged concentration, also where cut cells carry part of dx^dim.
  std::vector<double> sum(std::size_t(slices), 0.0), volume(std::size_t(slices), 0.0);
  std::vector<int> count(std::size_t(slices), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (averaged[i]) {
      sum[std::size_t(slice[i])] += p.volume[i] * c[i];
      volume[std::size_t(slice[i])] += p.volume[i];
      ++count[std::size_t(slice[i])];
    }
  Profile pr;
  pr.tv = tv;
  for (int k = 0; k < slices; ++k)
    if (count[std::size_t(k)] > 0) {
      pr.X.push_back((k + 0.5) * p.dx / p.length());
      pr.C.push_back(sum[std::size_t(k)] / volume[std::size_t(k)]);
      pr.count.push_back(count[std::size_t(k)]);
    }
  return pr;
}

}  // namespace

void validateTransientSettings(const ParticleSet& p, const TransientSettings& s) {
  detail::validateParticles(p);
  validateSettings(p, s);
}

TransientResult runTransient(const ParticleSet& p, const TransientSettings& s) {
  validateTransientSettings(p, s);  // before the discretisation's work
  return runTransient(Discretisation(p, s), s);
}

TransientResult runTransient(const Discretisation& d, const TransientSettings& s) {
  const auto start = std::chrono::steady_clock::now();
  const ParticleSet& p = d.particles();
  validateSettings(p, s);
  // Checked here, not in validateSettings: a steady-only analysis of such a medium is fine.
  if (s.integrator == Integrator::Heun && !p.aperture.empty())
    throw std::invalid_argument("integrator heun: a medium with sub-voxel pair apertures has cut cells much smaller than "
                                "dx^dim, which the explicit step cannot take; use bdf2 or cn (or the steady solve only)");
  detail::requireSameDiscretisation(d.settings(), s);
  const double beta = s.beta == 0.0 ? defaultBeta(p.dim) : s.beta;

  TransientResult r;
  r.beta = beta;
  r.h = d.h();

  // Dynamic particles: the discretisation's unknowns (open fluid, or every fluid particle).
  const std::vector<bool>& dynamic = d.unknowns();
  double d_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::Fluid) ++r.n_boundary;
    else if (dynamic[i]) ++r.n_fluid_open;
    else ++r.n_fluid_closed;
    if (dynamic[i] || p.kind[i] != Kind::Fluid) d_max = std::max(d_max, s.D_e * p.diffusivity[i]);
  }
  r.open = dynamic;
  r.dt_explicit = beta * r.h * r.h / d_max;
  r.integrator = s.integrator;
  const bool implicit = s.integrator != Integrator::Heun;
  r.dt = !implicit          ? r.dt_explicit
         : s.dt > 0.0        ? s.dt
         : s.dt_factor > 0.0 ? s.dt_factor * r.dt_explicit
                             : p.length() * p.length() / (s.D_e * s.steps_per_tv);

  // Closed pores keep their initial C in snapshots (they never exchange mass); boundaries are held at 0.
  std::vector<double> c(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::Fluid) c[i] = s.initial.empty() ? 1.0 : s.initial[i];
  double c_lo = 0.0, c_hi = 0.0;  // the range of the initial and held values
  for (double v : c) c_lo = std::min(c_lo, v), c_hi = std::max(c_hi, v);
  int slices = 0;
  const std::vector<int> slice = sliceOf(p, slices);
  std::vector<bool> averaged = dynamic;
  if (s.profile_closed)
    for (std::size_t i = 0; i < p.size(); ++i) averaged[i] = p.kind[i] == Kind::Fluid;

  std::unique_ptr<detail::Stepper> stepper;
  if (r.n_fluid_open > 0) {
    stepper = implicit ? detail::makeImplicitStepper(d, c, s.integrator, s.cg_tolerance)
                       : detail::makeHeunStepper(d, c, s.single_precision);
    r.lattice_path = d.onLattice();
    r.n_interactions = stepper->interactions();
  }

  const double L = p.length();
  const double t_scale = L * L / s.D_e;  // t = T_v L^2 / D_e
  long total_steps = 0;
  {
    double t = 0.0;
    for (double tv : s.output_tv) {
      const double t_out = tv * t_scale;
      total_steps += std::max(1L, long(std::ceil((t_out - t) / r.dt * (1.0 - 1e-12))));
      t = t_out;
    }
  }
  TransientProgress prog;
  prog.total_steps = total_steps;
  auto report = [&](double t) {
    prog.step = r.steps;
    prog.tv = t / t_scale;
    prog.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (s.progress) s.progress(prog);
  };
  report(0.0);
  auto last_report = std::chrono::steady_clock::now();

  double t = 0.0;
  long batch = 8;
  for (double tv : s.output_tv) {
    const double t_out = tv * t_scale;
    // n steps of dt, the last one shortened so that the output time is hit exactly (implicit: n
    // equal steps, so that the multistep formula sees one step ratio per interval); run in
    // batches (one thread team each) sized to take about 0.1 s, with progress between them.
    const long n = std::max(1L, long(std::ceil((t_out - t) / r.dt * (1.0 - 1e-12))));
    const double dt = implicit ? (t_out - t) / double(n) : r.dt;
    const double dt_last = implicit ? dt : (t_out - t) - double(n - 1) * r.dt;
    for (long done = 0; stepper && done < n;) {
      if (s.cancel && s.cancel->load(std::memory_order_relaxed))
        throw Cancelled("transient run cancelled after " + std::to_string(r.steps) + " steps");
      const long m = std::min(batch, n - done);
      const auto b0 = std::chrono::steady_clock::now();
      stepper->advance(m, dt, done + m == n ? dt_last : dt);
      done += m;
      r.steps += m;
      const auto now = std::chrono::steady_clock::now();
      if (now - b0 < std::chrono::milliseconds(50)) batch = std::min(batch * 2, 4096L);
      if (s.progress && now - last_report > std::chrono::milliseconds(500)) {
        last_report = now;
        report(t + double(done) * dt);
      }
    }
    t = t_out;
    if (stepper) stepper->gather(c);
    r.profiles.push_back(makeProfile(tv, p, averaged, slice, slices, c));
    requireBounded(r.profiles.back(), c_lo, c_hi, s, beta);
    for (double st : s.snapshot_tv)
      if (std::abs(st - tv) <= 1e-12 * tv) r.snapshots.push_back(c);
  }
  if (stepper) {
    r.linear_solves = stepper->linearSolves();
    r.cg_iterations = stepper->linearIterations();
  }
  report(t);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace poresph
