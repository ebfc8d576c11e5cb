// bench modes of the explicit (Heun) paths: ops, paper, stream (see bench.cpp for usage).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench_common.hpp"
#include "poresph/connectivity.hpp"
#include "poresph/transient.hpp"
#include "stepper.hpp"

namespace bench {

OpsColumn opsColumn(const Args& a) {
  OpsColumn o;
  // Cross-section : length = 60 : 88 like the paper's column; sites = open particles / porosity.
  const double sites = get(a, "particles", 1e5) / 0.45;
  o.n = int(std::round(std::cbrt(sites / (88.0 / 60.0))));
  o.set = porousColumn(o.n, o.n, int(std::round(o.n * 88.0 / 60.0)), 0.45, 7);
  const auto t0 = Clock::now();
  o.conn = poresph::findConnectivity(o.set, o.set.dx);
  o.t_conn = seconds(t0);
  o.c.assign(o.set.size(), 0.0);
  for (std::size_t i = 0; i < o.set.size(); ++i) {
    o.c[i] = o.conn.open[i] ? 1.0 : 0.0;
    o.open += o.conn.open[i];
  }
  return o;
}

int runOps(const Args& a) {
  if (a.count("path") && a.at("path") == "implicit") return runOpsImplicit(a);
  const int threads = int(get(a, "threads", 2));
  const long steps = long(get(a, "steps", 200));
  const bool general = a.count("path") && a.at("path") == "general";
  const OpsColumn col = opsColumn(a);
  const auto& set = col.set;
  const std::size_t open = col.open;
  const int n = col.n;
  const double t_conn = col.t_conn;
  const bool single = get(a, "float", 0) != 0;
  const poresph::detail::StepperInput in{&set, &col.conn.open, &col.c, 1e-9, set.dx, threads, single};
  auto t0 = Clock::now();
  auto stepper = general ? poresph::detail::makeSparseStepper(in) : poresph::detail::makeLatticeStepper(in);
  const double t_build = seconds(t0);
  const double dt = 0.125 * set.dx * set.dx / 1e-9;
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

int runStream(const Args& a) {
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

int runPaper(const Args& a) {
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

}  // namespace bench
