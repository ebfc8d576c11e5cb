// bench_petsc: the PETSc engine's steady solve on the steady mode's porous N^3 column
// (docs/PERFORMANCE.md, "PETSc engine"), run under mpirun; every rank builds the column.
//
//   mpirun -np 2 bench_petsc sites=128 [sites_z=256] threads=1 tol=1e-10 builtin=0|1
//       (sites^2 x sites_z, default sites^3) solveSteady with poresph::petsc::PetscSolver (CG + BoomerAMG unless PETSC_OPTIONS says other),
//       timed; builtin=1 first runs the built-in solver in the same process (on one rank) for the
//       wall and CPU time ratios and the tau difference. Prints iterations, the phases' wall times, CPU time, peak
//       resident memory per rank (max over ranks) and per open particle per rank.
//   mpirun -np 2 bench_petsc tensor=medium.vdb read=box|whole|builtin [tol=1e-10] [threads=1]
//       The tensor of a lattice medium file: box = solveTensorByBox (each rank reads its box and a
//       wrapped halo), whole = every rank reads the file and runs solveTensor on PetscSolver,
//       builtin = solveTensor's own CG (one rank). Prints d_p, principal tau, iterations, wall
//       time and each rank's peak resident memory (of the process; the forked reader's is not in it).
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "poresph/medium_file.hpp"
#include "poresph/petsc_box_tensor.hpp"
#include "poresph/petsc_session.hpp"
#include "poresph/petsc_solver.hpp"
#include "poresph/steady.hpp"
#include "poresph/tensor.hpp"

using namespace bench;

namespace {

double maxOverRanks(double v) {
  double m = v;
  MPI_Allreduce(&v, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return m;
}

// The tensor of a medium file, read per rank, whole, or by the built-in solver.
int runTensor(const Args& a, const poresph::petsc::Session& session) {
  const std::string path = a.at("tensor");
  const auto read = a.find("read");
  const std::string how = read == a.end() ? "box" : read->second;
  if (how != "box" && how != "whole" && how != "builtin")
    throw std::invalid_argument("read must be box, whole or builtin, not " + how);
  if (how == "builtin" && session.size() != 1) throw std::invalid_argument("read=builtin runs on one rank: -np 1");
  poresph::TensorSettings s;
  s.threads = int(get(a, "threads", 1));
  s.tolerance = get(a, "tol", s.tolerance);
  poresph::petsc::PetscSolver solver;
  MPI_Barrier(MPI_COMM_WORLD);
  const auto t0 = Clock::now();
  poresph::TensorResult t;
  int iterations = 0;
  if (how == "box") {
    const poresph::petsc::BoxTensorResult r = poresph::petsc::solveTensorByBox(path, s);
    t = r.tensor;
    iterations = r.stats.total_iterations;
  } else {
    const poresph::Medium m = poresph::readMedium(path);
    if (how == "whole") s.solver = &solver;
    t = poresph::solveTensor(m.particles, s);
    iterations = t.iterations[0] + t.iterations[1] + t.iterations[2];
  }
  const double wall = maxOverRanks(seconds(t0));
  const double rss = peakRssBytes();
  std::vector<double> all(std::size_t(session.size()), 0.0);
  MPI_Gather(&rss, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (session.rank() != 0) return 0;
  std::printf("tensor %s read=%s ranks=%d tol %g: %d iterations, wall %.3f s, peak RSS per rank", path.c_str(),
              how.c_str(), session.size(), s.tolerance, iterations, wall);
  for (double v : all) std::printf(" %.1f", v / 1e6);
  std::printf(" MB\n  d_p");
  for (int b = 0; b < t.dim; ++b)
    for (int c = 0; c < t.dim; ++c) std::printf(" %.12g", t.d_p[std::size_t(b)][std::size_t(c)]);
  std::printf("\n  principal tau");
  for (int k = 0; k < t.dim; ++k) std::printf(" %.12g", t.principal_tau[std::size_t(k)]);
  std::printf(", porosity %.6f\n", t.porosity);
  return 0;
}

int run(const Args& a, const poresph::petsc::Session& session) {
  if (a.count("tensor") > 0) return runTensor(a, session);
  const int n = int(get(a, "sites", 128)), nz = int(get(a, "sites_z", n));
  const bool lead = session.rank() == 0;
  const auto set = porousColumn(n, n, nz, 0.45, 7);
  std::size_t open = 0;
  for (std::size_t i = 0; i < set.size(); ++i) open += set.kind[i] == poresph::Kind::Fluid ? 1 : 0;
  poresph::SteadySettings s;
  s.threads = int(get(a, "threads", 1));
  s.tolerance = get(a, "tol", s.tolerance);
  poresph::SteadyResult builtin;
  double builtin_cpu = 0.0;
  if (get(a, "builtin", 0) != 0) {
    if (session.size() != 1) throw std::invalid_argument("builtin=1 compares on one rank: run with -np 1");
    const double c0 = cpuSeconds();
    builtin = poresph::solveSteady(set, s);
    builtin_cpu = cpuSeconds() - c0;
    std::printf("builtin %d^2 x %d threads=%d: tau_ss = %.9f, %d CG iterations, wall %.3f s, CPU %.3f s (connectivity "
                "%.3f, set-up %.3f, solve %.3f, flux %.3f), peak RSS %.1f MB\n",
                n, nz, s.threads, builtin.tau, builtin.iterations, builtin.wall_seconds, builtin_cpu,
                builtin.connectivity_seconds, builtin.setup_seconds, builtin.solve_seconds, builtin.flux_seconds,
                peakRssBytes() / 1e6);
  }
  const double rss_set = maxOverRanks(peakRssBytes());
  poresph::petsc::PetscSolver solver;
  s.solver = &solver;
  MPI_Barrier(MPI_COMM_WORLD);
  const auto t0 = Clock::now();
  const double c0 = cpuSeconds();
  const poresph::SteadyResult r = poresph::solveSteady(set, s);
  const double cpu = cpuSeconds() - c0, wall = maxOverRanks(seconds(t0)), cpu_max = maxOverRanks(cpu);
  double cpu_sum = cpu;
  MPI_Allreduce(&cpu, &cpu_sum, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  const double rss = maxOverRanks(peakRssBytes());
  const poresph::petsc::PetscSolveStats& st = solver.stats();
  if (lead) {
    std::printf("petsc %d^2 x %d ranks=%d (%d x %d x %d) threads=%d %s/%s tol %g: tau_ss = %.9f, n_open = %.4f, %d "
                "iterations (%s), residual %.2e\n",
                n, nz, st.ranks, st.split[0], st.split[1], st.split[2], s.threads, st.ksp_type.c_str(), st.pc_type.c_str(),
                s.tolerance, r.tau, r.porosity_open, r.iterations, st.converged_reason.c_str(), r.residual);
    std::printf("  wall %.3f s: connectivity %.3f, assembly %.3f, PETSc set-up %.3f, solve %.3f, flux %.3f; CPU %.3f s "
                "on the busiest rank, %.3f s over all ranks\n",
                wall, r.connectivity_seconds, st.assembly_seconds, st.setup_seconds, st.solve_seconds, r.flux_seconds,
                cpu_max, cpu_sum);
    std::printf("  unknowns %lld; engine options: %s\n", st.unknowns, st.engine_options.c_str());
    std::printf("  peak RSS per rank %.1f MB (%.1f MB before the PETSc solve); %.0f bytes per open particle per rank, "
                "%.0f of them PETSc's\n",
                rss / 1e6, rss_set / 1e6, rss / (double(open) / st.ranks), (rss - rss_set) / (double(open) / st.ranks));
    if (builtin.iterations > 0)
      std::printf("  petsc / builtin wall %.2f, CPU %.2f; tau relative difference %.2e\n", wall / builtin.wall_seconds,
                  cpu / builtin_cpu, r.tau / builtin.tau - 1.0);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    poresph::petsc::Session session;
    try {
      return run(parseArgs(argc, argv, 1), session);
    } catch (const std::exception& e) {
      if (session.rank() == 0) std::fprintf(stderr, "bench_petsc: %s\n", e.what());
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_petsc: %s\n", e.what());
    return 1;
  }
}
