// bench modes of the linear-solver paths: steady, implicit, ops path=implicit (see bench.cpp for usage).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "poresph/tensor.hpp"
#include "poresph/connectivity.hpp"
#include "poresph/discretisation.hpp"
#include "poresph/fit.hpp"
#include "poresph/steady.hpp"
#include "poresph/transient.hpp"
#include "time/stepper.hpp"

namespace bench {

int timeImplicit(poresph::detail::Stepper& stepper, double dt, long steps, std::size_t open, double t_conn,
                 double t_build, int n) {
  stepper.step(dt);  // the backward-Euler start, not timed
  const long it0 = stepper.linearIterations();
  const auto t0 = Clock::now();
  const double cpu0 = cpuSeconds();
  stepper.advance(steps, dt, dt);
  const double t_steps = seconds(t0), t_cpu = cpuSeconds() - cpu0;
  const double iters = double(stepper.linearIterations() - it0);
  std::printf("ops path=implicit (BDF2, dt = %g s) sites=%dx%dx%d open=%zu interactions/eval=%zu\n", dt, n, n,
              int(std::round(n * 88.0 / 60.0)), open, stepper.interactions());
  std::printf("  connectivity %.3f s, operator build %.3f s\n", t_conn, t_build);
  std::printf("  %ld steps in %.3f s (CPU %.3f s): %.1f CG iterations per step, %.3f s per step, "
              "%.2f ns per particle-step (CPU), %.2f ns per particle-iteration (CPU)\n",
              steps, t_steps, t_cpu, iters / double(steps), t_steps / double(steps),
              1e9 * t_cpu / double(steps) / double(open), 1e9 * t_cpu / iters / double(open));
  std::printf("  peak RSS %.1f MB, %.0f bytes per open particle (particle set included)\n", peakRssBytes() / 1e6,
              peakRssBytes() / double(open));
  return 0;
}

int runSteady(const Args& a) {
  const int n = int(get(a, "sites", 100));
  const auto set = porousColumn(n, n, n, 0.45, 7);
  poresph::SteadySettings s;
  s.threads = int(get(a, "threads", 2));
  s.general_path = get(a, "general", 0) != 0;
  s.tolerance = get(a, "tol", s.tolerance);
  const double rss0 = peakRssBytes();
  const double cpu0 = cpuSeconds();
  const auto r = poresph::solveSteady(set, s);
  const double cpu = cpuSeconds() - cpu0;
  std::size_t open = 0;
  for (std::size_t i = 0; i < set.size(); ++i) open += set.kind[i] == poresph::Kind::Fluid ? 1 : 0;
  std::printf("steady %d^3 sites threads=%d (%s path, tol %g): tau_ss = %.9f, n_open = %.4f, %d CG iterations "
              "(medium), wall %.3f s, CPU %.3f s, peak RSS %.1f MB (%.1f MB with the particle set only)\n",
              n, s.threads, r.lattice_path ? "lattice" : "general", s.tolerance, r.tau, r.porosity_open, r.iterations,
              r.wall_seconds, cpu, peakRssBytes() / 1e6, rss0 / 1e6);
  std::printf("  connectivity %.3f s, set-up %.3f s, solve %.3f s, flux %.3f s; %.0f bytes per fluid particle\n",
              r.connectivity_seconds, r.setup_seconds, r.solve_seconds, r.flux_seconds, peakRssBytes() / double(open));
  return 0;
}

int runTensor(const Args& a) {
  // The paper's column by default; sites=N: an N^3 one. The sphere pattern is not periodic, so
  // the wrap has a seam: the speed is what is measured here.
  const int n = int(get(a, "sites", 0));
  const auto set = n > 0 ? porousColumn(n, n, n, 0.45, 7) : porousColumn(60, 60, 88, 0.45, 7);
  poresph::TensorSettings s;
  s.threads = int(get(a, "threads", 2));
  s.general_path = get(a, "general", 0) != 0;
  s.tolerance = get(a, "tol", s.tolerance);
  const double rss0 = peakRssBytes();
  const double cpu0 = cpuSeconds();
  const poresph::TensorResult t = poresph::solveTensor(set, s);
  const double cpu = cpuSeconds() - cpu0;
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < set.size(); ++i) fluid += set.kind[i] == poresph::Kind::Fluid ? 1 : 0;
  std::printf("tensor on %s threads=%d (%s path, tol %g): principal tau %.6f %.6f %.6f, CG iterations %d %d %d, "
              "wall %.3f s, CPU %.3f s, peak RSS %.1f MB (%.1f MB with the particle set only), %.0f bytes per fluid "
              "particle\n",
              n > 0 ? (std::to_string(n) + "^3 sites").c_str() : "the paper's column", s.threads,
              t.lattice_path ? "lattice" : "general", s.tolerance, t.principal_tau[0], t.principal_tau[1],
              t.principal_tau[2], t.iterations[0], t.iterations[1], t.iterations[2], t.wall_seconds, cpu,
              peakRssBytes() / 1e6, rss0 / 1e6, peakRssBytes() / double(fluid));
  return 0;
}

int runImplicit(const Args& a) {
  // The paper's column by default; sites=N: the N^3 porous column of the steady mode.
  const int n = int(get(a, "sites", 0));
  const auto set = n > 0 ? porousColumn(n, n, n, 0.45, 7) : porousColumn(60, 60, 88, 0.45, 7);
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < set.size(); ++i) fluid += set.kind[i] == poresph::Kind::Fluid ? 1 : 0;
  std::printf("implicit on %s: %zu fluid particles, %zu in all; peak RSS with the particle set %.1f MB\n",
              n > 0 ? (std::to_string(n) + "^3 sites").c_str() : "the paper's column", fluid, set.size(),
              peakRssBytes() / 1e6);
  poresph::TransientSettings s;
  s.threads = int(get(a, "threads", 1));
  s.output_tv = {get(a, "tv", 0.2)};
  double tau_heun = 0.0;
  if (get(a, "heun", 1) != 0) {
    const double cpu0 = cpuSeconds();
    const auto r = poresph::runTransient(set, s);
    tau_heun = poresph::fitTau(r.profiles[0]).tau;
    std::printf("heun (lattice): %ld steps, wall %.2f s, CPU %.2f s, tau(T_v = %g) = %.6f\n", r.steps, r.wall_seconds,
                cpuSeconds() - cpu0, s.output_tv[0], tau_heun);
  }
  const std::string integ = a.count("integrator") ? a.at("integrator") : "bdf2";
  s.integrator = integ == "cn" ? poresph::Integrator::CrankNicolson : poresph::Integrator::BDF2;
  s.cg_tolerance = get(a, "tol", 1e-6);
  s.general_path = get(a, "general", 0) != 0;
  // Either dt factors (x Heun's step) or steps per unit T_v (spt=...).
  const bool per_tv = a.count("spt") != 0;
  std::string list = per_tv ? a.at("spt") : a.count("factors") ? a.at("factors") : "10,50,200";
  for (std::size_t pos = 0; pos < list.size();) {
    const std::size_t end = std::min(list.find(',', pos), list.size());
    (per_tv ? s.steps_per_tv : s.dt_factor) = std::stod(list.substr(pos, end - pos));
    pos = end + 1;
    const double cpu0 = cpuSeconds();
    const auto r = poresph::runTransient(set, s);
    const double cpu = cpuSeconds() - cpu0, tau = poresph::fitTau(r.profiles[0]).tau;
    std::printf("%s %s %g: %ld steps, %ld CG iterations (%.1f per solve), wall %.2f s, CPU %.2f s, tau %.6f",
                integ.c_str(), per_tv ? "steps per T_v" : "factor", per_tv ? s.steps_per_tv : s.dt_factor, r.steps,
                r.cg_iterations, double(r.cg_iterations) / double(r.linear_solves),
                r.wall_seconds, cpu, tau);
    if (tau_heun > 0.0) std::printf(", rel. diff from Heun %+.2e", (tau - tau_heun) / tau_heun);
    std::printf("\n");
  }
  std::printf("  peak RSS %.1f MB, %.0f bytes per fluid particle\n", peakRssBytes() / 1e6,
              peakRssBytes() / double(fluid));
  return 0;
}

int runOpsImplicit(const Args& a) {
  const OpsColumn col = opsColumn(a);
  const bool general = get(a, "general", 0) != 0;
  poresph::DiscretisationSettings ds;
  ds.threads = int(get(a, "threads", 2));
  ds.general_path = general;
  const auto t0 = Clock::now();
  const poresph::Discretisation disc(col.set, ds);
  auto stepper = poresph::detail::makeImplicitStepper(disc, col.c, poresph::Integrator::BDF2, get(a, "tol", 1e-6));
  std::printf("implicit operator: %s\n", general ? "general (assembled, multigrid CG)" : "lattice if the set is one (matrix-free, multigrid CG)");
  const double t_build = seconds(t0);
  const double dt = 0.125 * col.set.dx * col.set.dx / 1e-9 * get(a, "factor", 50);
  return timeImplicit(*stepper, dt, long(get(a, "steps", 200)), col.open, col.t_conn, t_build, col.n);
}

}  // namespace bench
