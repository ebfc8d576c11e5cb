#pragma once
// Shared pieces of the bench modes: clocks, peak memory, key=value arguments and the porous test column.
#include <sys/resource.h>

#include <chrono>
#include <ctime>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "poresph/connectivity.hpp"
#include "poresph/particle_set.hpp"

namespace bench {

using Clock = std::chrono::steady_clock;

inline double seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

inline double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

inline double peakRssBytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) * 1024.0;
}

inline std::map<std::string, std::string> parseArgs(int argc, char** argv, int first) {
  std::map<std::string, std::string> a;
  for (int i = first; i < argc; ++i) {
    const std::string s = argv[i];
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("argument '" + s + "' is not key=value");
    a[s.substr(0, eq)] = s.substr(eq + 1);
  }
  return a;
}

inline double get(const std::map<std::string, std::string>& a, const std::string& key, double fallback) {
  const auto it = a.find(key);
  return it == a.end() ? fallback : std::stod(it->second);
}

/// The solid sites (1) of an nx x ny x nz lattice, x fastest: random overlapping spheres (Boolean
/// model, radii 2.5 - 6.25 sites) until the solid fraction reaches 1 - porosity.
std::vector<char> porousMask(int nx, int ny, int nz, double porosity, unsigned long seed);

/// Column of nx x ny x nz sites of dx with random overlapping spheres (Boolean model, radii
/// 2.5 - 6.25 sites, the paper's 1.0 - 2.5 mm at 0.2 mm) until the solid fraction reaches 1 - n,
/// plus three boundary layers at each end of z. Solid sites are dropped.
poresph::ParticleSet porousColumn(int nx, int ny, int nz, double porosity, unsigned long seed);

using Args = std::map<std::string, std::string>;

/// The ops modes' column: `particles` open particles (default 1e5) at n = 0.45, 60 : 88 aspect,
/// its connectivity, and C = 1 on the open particles.
struct OpsColumn {
  poresph::ParticleSet set;
  poresph::Connectivity conn;
  std::vector<double> c;
  std::size_t open = 0;
  int n = 0;
  double t_conn = 0.0;
};
OpsColumn opsColumn(const Args& a);  // bench_heun.cpp

// One function per mode; bench.cpp dispatches.
int runOps(const Args& a);       // bench_heun.cpp
int runPaper(const Args& a);     // bench_heun.cpp
int runStream(const Args& a);    // bench_heun.cpp
int runSteady(const Args& a);    // bench_linear.cpp
int runImplicit(const Args& a);  // bench_linear.cpp
int runTensor(const Args& a);    // bench_linear.cpp
int runImage(const Args& a);     // bench_image.cpp
/// ops path=implicit: BDF2 steps on the ops column (bench_linear.cpp).
int runOpsImplicit(const Args& a);

}  // namespace bench
