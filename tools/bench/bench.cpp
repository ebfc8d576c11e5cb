// bench: speed of the SPH diffusion operator and of full transient runs (docs/PERFORMANCE.md).
//
//   bench ops particles=1e5 path=lattice|general|implicit threads=2 steps=200 float=0|1 factor=50
//       builds a 3-D porous lattice column (random overlapping spheres, n ~ 0.45) with about
//       `particles` open fluid particles, times `steps` Heun steps (2 operator evaluations each)
//       and prints particle-neighbour interactions per second and seconds per 1,000 steps;
//       path=implicit times `steps` BDF2 steps of `factor` x Heun's dt instead (after the
//       backward-Euler start) and prints CG iterations per step.
//   bench steady sites=100 threads=2
//       solveSteady on a porous sites^3 column (n ~ 0.45), timed.
//   bench stream threads=2 mb=256
//       memory bandwidth ceiling: a STREAM-style triad a = b + s c over three arrays of `mb` MB each.
//   bench paper threads=2 path=lattice tv=0.2 float=0|1
//       the paper's 3-D column: 60 x 60 x 88 sites of 0.2 mm, n ~ 0.45, h = dx, beta = 0.125,
//       a full runTransient to T_v = 0.2 (12,250 Heun steps).
//   bench implicit threads=1 integrator=bdf2|cn factors=10,50,200 | spt=50,100,200 tol=1e-6 heun=1 tv=0.2
//       the paper's column with the implicit integrator at each dt = factor x Heun's step (or each
//       number of steps per unit T_v): steps,
//       CG iterations, wall and CPU time, fitted tau and its difference from Heun's (heun=1 runs
//       the Heun reference on the lattice path first).
// Every run also prints its peak resident memory per open particle.
#include <gsl/gsl_rng.h>
#include <sys/resource.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "poresph/connectivity.hpp"
#include "poresph/fit.hpp"
#include "poresph/steady.hpp"
#include "poresph/transient.hpp"
#include "stepper.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double peakRssBytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) * 1024.0;
}

/// Column of nx x ny x nz sites of dx with random overlapping spheres (Boolean model, radii
/// 2.5 - 6.25 sites, the paper's 1.0 - 2.5 mm at 0.2 mm) until the solid fraction reaches 1 - n,
/// plus three boundary layers at each end of z. Solid sites are dropped.
poresph::ParticleSet porousColumn(int nx, int ny, int nz, double porosity, unsigned long seed) {
  const double dx = 2e-4;
  std::vector<char> solid(std::size_t(nx) * ny * nz, 0);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  std::size_t n_solid = 0;
  while (double(n_solid) < (1.0 - porosity) * double(solid.size())) {
    const double cx = gsl_rng_uniform(rng) * nx, cy = gsl_rng_uniform(rng) * ny, cz = gsl_rng_uniform(rng) * nz;
    const double r = 2.5 + 3.75 * gsl_rng_uniform(rng);
    for (int k = std::max(0, int(cz - r)); k < std::min(nz, int(cz + r) + 1); ++k)
      for (int j = std::max(0, int(cy - r)); j < std::min(ny, int(cy + r) + 1); ++j)
        for (int i = std::max(0, int(cx - r)); i < std::min(nx, int(cx + r) + 1); ++i) {
          const double d2 = std::pow(i + 0.5 - cx, 2) + std::pow(j + 0.5 - cy, 2) + std::pow(k + 0.5 - cz, 2);
          char& s = solid[std::size_t(i) + std::size_t(nx) * (j + std::size_t(ny) * k)];
          if (d2 < r * r && !s) {
            s = 1;
            ++n_solid;
          }
        }
  }
  gsl_rng_free(rng);
  poresph::ParticleSet p;
  p.dim = 3;
  p.axis = 2;
  p.dx = dx;
  p.hi = {nx * dx, ny * dx, nz * dx};
  const double v = dx * dx * dx;
  for (int k = -3; k < nz + 3; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const bool fluid = k >= 0 && k < nz;
        if (fluid && solid[std::size_t(i) + std::size_t(nx) * (j + std::size_t(ny) * k)]) continue;
        const poresph::Kind kind = k < 0 ? poresph::Kind::Inlet : k >= nz ? poresph::Kind::Outlet : poresph::Kind::Fluid;
        p.add({(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx}, v, 1.0, kind);
      }
  return p;
}

std::map<std::string, std::string> parseArgs(int argc, char** argv, int first) {
  std::map<std::string, std::string> a;
  for (int i = first; i < argc; ++i) {
    const std::string s = argv[i];
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("argument '" + s + "' is not key=value");
    a[s.substr(0, eq)] = s.substr(eq + 1);
  }
  return a;
}

double get(const std::map<std::string, std::string>& a, const std::string& key, double fallback) {
  const auto it = a.find(key);
  return it == a.end() ? fallback : std::stod(it->second);
}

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

int runOps(const std::map<std::string, std::string>& a) {
  const double target = get(a, "particles", 1e5);
  const int threads = int(get(a, "threads", 2));
  const long steps = long(get(a, "steps", 200));
  const bool general = a.count("path") && a.at("path") == "general";
  const bool implicit = a.count("path") && a.at("path") == "implicit";
  // Cross-section : length = 60 : 88 like the paper's column; sites = open particles / porosity.
  const double sites = target / 0.45;
  const int n = int(std::round(std::cbrt(sites / (88.0 / 60.0))));
  const auto set = porousColumn(n, n, int(std::round(n * 88.0 / 60.0)), 0.45, 7);

  auto t0 = Clock::now();
  const poresph::Connectivity conn = poresph::findConnectivity(set, set.dx);
  const double t_conn = seconds(t0);
  std::size_t open = 0;
  for (bool o : conn.open) open += o;
  std::vector<double> c(set.size(), 0.0);
  for (std::size_t i = 0; i < set.size(); ++i) c[i] = conn.open[i] ? 1.0 : 0.0;
  const bool single = get(a, "float", 0) != 0;
  const poresph::detail::StepperInput in{&set, &conn.open, &c, 1e-9, set.dx, threads, single};
  t0 = Clock::now();
  auto stepper = implicit  ? poresph::detail::makeImplicitStepper(in, poresph::Integrator::BDF2, get(a, "tol", 1e-6))
                 : general ? poresph::detail::makeSparseStepper(in)
                           : poresph::detail::makeLatticeStepper(in);
  const double t_build = seconds(t0);
  const double dt = 0.125 * set.dx * set.dx / 1e-9 * (implicit ? get(a, "factor", 50) : 1.0);
  if (implicit) return timeImplicit(*stepper, dt, steps, open, t_conn, t_build, n);
  stepper->step(dt);  // warm-up
  t0 = Clock::now();
  const double cpu0 = cpuSeconds();
  stepper->advance(steps, dt, dt);
  const double t_steps = seconds(t0), t_cpu = cpuSeconds() - cpu0;
  const double evals = 2.0 * double(steps);
  std::printf("ops path=%s%s threads=%d sites=%dx%dx%d open=%zu interactions/eval=%zu\n", general ? "general" : "lattice",
              single && !general ? " (float)" : "", threads, n, n, int(std::round(n * 88.0 / 60.0)), open, stepper->interactions());
  std::printf("  connectivity %.3f s, operator build %.3f s\n", t_conn, t_build);
  std::printf("  %ld Heun steps in %.3f s: %.3f s per 1000 steps, %.3g interactions/s, %.2f ns per particle-step\n",
              steps, t_steps, 1000.0 * t_steps / double(steps), evals * double(stepper->interactions()) / t_steps,
              1e9 * t_steps / double(steps) / double(open));
  std::printf("  CPU time %.3f s (%.2f cores busy on average)\n", t_cpu, t_cpu / t_steps);
  std::printf("  peak RSS %.1f MB, %.0f bytes per open particle (particle set included)\n", peakRssBytes() / 1e6,
              peakRssBytes() / double(open));
  return 0;
}

int runSteady(const std::map<std::string, std::string>& a) {
  const int n = int(get(a, "sites", 100));
  const auto set = porousColumn(n, n, n, 0.45, 7);
  poresph::SteadySettings s;
  s.threads = int(get(a, "threads", 2));
  const double cpu0 = cpuSeconds();
  const auto r = poresph::solveSteady(set, s);
  const double cpu = cpuSeconds() - cpu0;
  std::printf("steady %d^3 sites threads=%d: tau_ss = %.4f, n_open = %.4f, %d CG iterations (medium), wall %.3f s, "
              "CPU %.3f s, peak RSS %.1f MB\n",
              n, s.threads, r.tau, r.porosity_open, r.iterations, r.wall_seconds, cpu, peakRssBytes() / 1e6);
  return 0;
}

int runStream(const std::map<std::string, std::string>& a) {
  const int threads = int(get(a, "threads", 2));
  const std::size_t n = std::size_t(get(a, "mb", 256) * 1e6 / 8.0);
  std::vector<double> x(n, 1.0), y(n, 2.0), z(n, 0.0);
  double best = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = Clock::now();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (long i = 0; i < long(n); ++i) z[std::size_t(i)] = x[std::size_t(i)] + 3.0 * y[std::size_t(i)];
    best = std::min(best, seconds(t0));
  }
  std::printf("stream triad threads=%d: %.1f GB/s (best of 5, 3 x %.0f MB, write-allocate not counted)\n", threads,
              3.0 * 8.0 * double(n) / best / 1e9, 8.0 * double(n) / 1e6);
  return z[n / 2] == 7.0 ? 0 : 1;
}

int runPaper(const std::map<std::string, std::string>& a) {
  const auto set = porousColumn(60, 60, 88, get(a, "porosity", 0.45), 7);
  poresph::TransientSettings s;
  s.threads = int(get(a, "threads", 2));
  s.general_path = a.count("path") && a.at("path") == "general";
  s.single_precision = get(a, "float", 0) != 0;
  s.output_tv = {get(a, "tv", 0.2)};
  const double cpu0 = cpuSeconds();
  const auto r = poresph::runTransient(set, s);
  const double cpu = cpuSeconds() - cpu0;
  std::printf("paper column 60x60x88: path=%s%s threads=%d open=%zu closed=%zu steps=%ld dt=%g s\n",
              r.lattice_path ? "lattice" : "general", s.single_precision && r.lattice_path ? " (float)" : "", s.threads,
              r.n_fluid_open, r.n_fluid_closed, r.steps, r.dt);
  std::printf("  runTransient wall %.3f s (%.3f s per 1000 steps, %.3g interactions/s incl. setup)\n", r.wall_seconds,
              1000.0 * r.wall_seconds / double(r.steps), 2.0 * double(r.steps) * double(r.n_interactions) / r.wall_seconds);
  std::printf("  CPU time %.3f s (%.2f cores busy on average)\n", cpu, cpu / r.wall_seconds);
  std::printf("  peak RSS %.1f MB, %.0f bytes per open particle\n", peakRssBytes() / 1e6,
              peakRssBytes() / double(r.n_fluid_open));
  double mid = 0.0;
  for (std::size_t k = 0; k < r.profiles[0].C.size(); ++k) mid = std::max(mid, r.profiles[0].C[k]);
  std::printf("  max slice mean C at T_v = %g: %.6f\n", s.output_tv[0], mid);
  return 0;
}

int runImplicit(const std::map<std::string, std::string>& a) {
  const auto set = porousColumn(60, 60, 88, 0.45, 7);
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
  std::printf("  peak RSS %.1f MB\n", peakRssBytes() / 1e6);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    const auto args = parseArgs(argc, argv, 2);
    if (mode == "ops") return runOps(args);
    if (mode == "paper") return runPaper(args);
    if (mode == "stream") return runStream(args);
    if (mode == "steady") return runSteady(args);
    if (mode == "implicit") return runImplicit(args);
    std::fprintf(stderr, "usage: bench ops [particles=1e5] [path=lattice|general|implicit] [threads=2] [steps=200]\n"
                         "       bench implicit [threads=1] [integrator=bdf2|cn] [factors=10,50,200 | spt=50,100,200] [tol=1e-6] [heun=1]\n"
                         "       bench paper [threads=2] [path=lattice|general] [tv=0.2]\n"
                         "       bench stream [threads=2] [mb=256]\n"
                         "       bench steady [sites=100] [threads=2]\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench: %s\n", e.what());
    return 1;
  }
}
