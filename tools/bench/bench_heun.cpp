// bench modes of the explicit (Heun) paths: ops, paper, stream (see bench.cpp for usage).
// `stream` states the machine's ceilings: memory bandwidth (a STREAM-style triad) and one core's
// peak rates of 512-bit FMAs, L1 loads and stores, the operations the lattice stencil is made of.
#include <omp.h>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

#include "bench_common.hpp"
#include "poresph/connectivity.hpp"
#include "poresph/discretisation.hpp"
#include "poresph/transient.hpp"
#include "time/stepper.hpp"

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
  poresph::DiscretisationSettings ds;
  ds.threads = threads;
  ds.general_path = general;
  auto t0 = Clock::now();
  const poresph::Discretisation disc(set, ds);  // the lattice detection and connectivity again
  auto stepper = general ? poresph::detail::makeSparseStepper(disc, col.c)
                         : poresph::detail::makeLatticeStepper(disc, col.c, single);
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

#if defined(__x86_64__) && defined(__GNUC__)
// One core's peak rates in operations per ns (AVX-512, 8 doubles each): 12 independent FMA chains
// (more than latency x pipes), 8 independent sums of loads from a 16 KB (L1-resident) array, and
// stores to it. CPU time of the calling thread, best of 5.
namespace {

double threadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

template <class F>
double bestRate(double ops, F&& f) {
  double best = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = threadSeconds();
    f();
    best = std::min(best, threadSeconds() - t0);
  }
  return ops / best / 1e9;
}

__attribute__((target("avx512f"))) double fmaChains(long n) {
  __m512d a0 = _mm512_set1_pd(1.0), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0, a7 = a0, a8 = a0,
          a9 = a0, a10 = a0, a11 = a0;
  const __m512d m = _mm512_set1_pd(0.999999), b = _mm512_set1_pd(1e-7);
  for (long k = 0; k < n; ++k) {
    a0 = _mm512_fmadd_pd(a0, m, b), a1 = _mm512_fmadd_pd(a1, m, b), a2 = _mm512_fmadd_pd(a2, m, b);
    a3 = _mm512_fmadd_pd(a3, m, b), a4 = _mm512_fmadd_pd(a4, m, b), a5 = _mm512_fmadd_pd(a5, m, b);
    a6 = _mm512_fmadd_pd(a6, m, b), a7 = _mm512_fmadd_pd(a7, m, b), a8 = _mm512_fmadd_pd(a8, m, b);
    a9 = _mm512_fmadd_pd(a9, m, b), a10 = _mm512_fmadd_pd(a10, m, b), a11 = _mm512_fmadd_pd(a11, m, b);
  }
  const __m512d s = _mm512_add_pd(_mm512_add_pd(_mm512_add_pd(a0, a1), _mm512_add_pd(a2, a3)),
                                  _mm512_add_pd(_mm512_add_pd(a4, a5), _mm512_add_pd(a6, a7)));
  return _mm512_reduce_add_pd(_mm512_add_pd(s, _mm512_add_pd(_mm512_add_pd(a8, a9), _mm512_add_pd(a10, a11))));
}

__attribute__((target("avx512f"))) double loadSums(const double* p, long len, long n) {
  __m512d s[8];
  for (auto& v : s) v = _mm512_setzero_pd();
  for (long k = 0; k < n; ++k)
    for (long i = 0; i < len; i += 64)
      for (int j = 0; j < 8; ++j) s[j] = _mm512_add_pd(s[j], _mm512_load_pd(p + i + 8 * j));
  __m512d t = s[0];
  for (int j = 1; j < 8; ++j) t = _mm512_add_pd(t, s[j]);
  return _mm512_reduce_add_pd(t);
}

__attribute__((target("avx512f"))) void storeRuns(double* p, long len, long n) {
  const __m512d v = _mm512_set1_pd(1.0);
  for (long k = 0; k < n; ++k) {
    for (long i = 0; i < len; i += 8) _mm512_store_pd(p + i, v);
    asm volatile("" : : "r"(p) : "memory");  // keep every pass
  }
}

void corePeaks() {
  if (!__builtin_cpu_supports("avx512f")) {
    std::printf("core peaks: no AVX-512 on this CPU, not measured\n");
    return;
  }
  const long n = 20000000, len = 2048, passes = 100000;  // 16 KB array
  double* buf = static_cast<double*>(std::aligned_alloc(64, len * sizeof(double)));
  std::fill_n(buf, len, 1.0);
  double sink = 0.0;
  const double fma = bestRate(12.0 * double(n), [&] { sink += fmaChains(n); });
  const double load = bestRate(double(len / 8) * double(passes), [&] { sink += loadSums(buf, len, passes); });
  const double store = bestRate(double(len / 8) * double(passes), [&] { storeRuns(buf, len, passes); });
  std::printf("core peaks (1 thread, AVX-512, CPU time): %.2f FMA/ns (%.0f Gflop/s), %.2f loads/ns, %.2f stores/ns "
              "(512-bit each)%s\n",
              fma, 16.0 * fma, load, store, sink == 0.5 ? " " : "");
  std::free(buf);
}

}  // namespace
#else
namespace {
void corePeaks() { std::printf("core peaks: measured on x86-64 only\n"); }
}  // namespace
#endif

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
  corePeaks();
  return z[n / 2] == 7.0 ? 0 : 1;
}

int runPaper(const Args& a) {
  const auto set = porousColumn(60, 60, 88, get(a, "porosity", 0.45), 7);
  poresph::TransientSettings s;
  s.threads = int(get(a, "threads", 2));
  s.general_path = a.count("path") && a.at("path") == "general";
  s.single_precision = get(a, "float", 0) != 0;
  s.output_tv = {get(a, "tv", 0.2)};
  const std::string lateral = a.count("lateral") ? a.at("lateral") : "walls";
  if (lateral != "walls" && lateral != "periodic") throw std::invalid_argument("lateral must be walls or periodic");
  s.wrap = {lateral == "periodic", lateral == "periodic", false};
  const long runs = long(get(a, "runs", 1));
  if (runs < 1) throw std::invalid_argument("runs must be >= 1");
  // Each run from scratch; the details below are the last run's, the spread is over all of them
  // (on a shared host one run is no figure: see docs/PERFORMANCE.md).
  std::vector<double> walls;
  poresph::TransientResult r;
  double cpu = 0.0;
  for (long k = 0; k < runs; ++k) {
    const double cpu0 = cpuSeconds();
    r = poresph::runTransient(set, s);
    cpu = cpuSeconds() - cpu0;
    walls.push_back(r.wall_seconds);
    if (runs > 1) std::printf("run %ld: wall %.3f s\n", k + 1, r.wall_seconds);
  }
  std::printf("paper column 60x60x88: path=%s%s lateral=%s threads=%d open=%zu closed=%zu steps=%ld dt=%g s\n",
              r.lattice_path ? "lattice" : "general", s.single_precision && r.lattice_path ? " (float)" : "",
              lateral.c_str(), s.threads,
              r.n_fluid_open, r.n_fluid_closed, r.steps, r.dt);
  std::printf("  runTransient wall %.3f s (%.3f s per 1000 steps, %.3g interactions/s incl. setup)\n", r.wall_seconds,
              1000.0 * r.wall_seconds / double(r.steps), 2.0 * double(r.steps) * double(r.n_interactions) / r.wall_seconds);
  std::printf("  CPU time %.3f s (%.2f cores busy on average)\n", cpu, cpu / r.wall_seconds);
  std::printf("  peak RSS %.1f MB, %.0f bytes per open particle\n", peakRssBytes() / 1e6,
              peakRssBytes() / double(r.n_fluid_open));
  double mid = 0.0;
  for (std::size_t k = 0; k < r.profiles[0].C.size(); ++k) mid = std::max(mid, r.profiles[0].C[k]);
  std::printf("  max slice mean C at T_v = %g: %.6f\n", s.output_tv[0], mid);
  if (runs > 1) {
    std::sort(walls.begin(), walls.end());
    std::printf("  wall over %ld runs: min %.3f s, median %.3f s, max %.3f s\n", runs, walls.front(),
                walls[walls.size() / 2], walls.back());
  }
  return 0;
}

}  // namespace bench
