// solveSteady: C = 1 on inlet particles, 0 on outlet particles, the operator's steady state
// 0 = A C + b solved as the symmetric positive definite system  (-diag(V) A) C = diag(V) b
// with Eigen's conjugate gradients and a diagonal (Jacobi) preconditioner: it parallelises with
// the OpenMP product (Lower|Upper) and costs nothing to build, where an incomplete Cholesky
// factorisation is serial. Closed pores are left out (they would make the system singular).
#include "poresph/steady.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/IterativeLinearSolvers>

#include "neighbours.hpp"
#include "poresph/connectivity.hpp"
#include "poresph/kernel.hpp"
#include "sph_operator.hpp"
#include "validate.hpp"

namespace poresph {

namespace {

struct FluxSolve {
  double flow = 0.0;  // mass per time into the outlet particles, per unit C_0
  int iterations = 0;
  double residual = 0.0;
};

/// Flow into the outlet particles: sum_o V_o sum_j V_j K_oj F(r_oj) (C_j - C_o).
double outletFlow(const ParticleSet& p, const std::vector<double>& c, double D_e, double h) {
  const CubicSpline kernel(p.dim, h);
  const detail::CellList cells(p.position, p.dim, kernel.support());
  double flow = 0.0;
  for (std::size_t o = 0; o < p.size(); ++o) {
    if (p.kind[o] != Kind::Outlet) continue;
    const double Do = D_e * p.diffusivity[o];
    cells.forEachNeighbour(o, [&](std::size_t j, const Vec3&, double dist) {
      const double Dj = D_e * p.diffusivity[j];
      flow += p.volume[o] * p.volume[j] * 4.0 * Do * Dj / (Do + Dj) * kernel.F(dist) * (c[j] - c[o]);
    });
  }
  return flow;
}

FluxSolve solveFlux(const ParticleSet& p, const std::vector<bool>& dynamic, const SteadySettings& s, double h,
                    int threads) {
  std::vector<double> c(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) c[i] = p.kind[i] == Kind::Inlet ? 1.0 : 0.0;
  detail::SphSystem sys = detail::buildSphSystem(p, dynamic, c, s.D_e, h, threads);
  const long n = sys.A.rows();
  Eigen::VectorXd v(n);
  for (long r = 0; r < n; ++r) v[r] = p.volume[sys.particle[std::size_t(r)]];
  detail::RowMatrix M = -(v.asDiagonal() * sys.A);
  const Eigen::VectorXd rhs = v.cwiseProduct(sys.b);

  Eigen::setNbThreads(detail::threadsFor(std::size_t(n), threads));  // small systems: one thread
  Eigen::ConjugateGradient<detail::RowMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> cg;
  cg.setTolerance(s.tolerance);
  if (s.max_iterations > 0) cg.setMaxIterations(s.max_iterations);
  cg.compute(M);
  const Eigen::VectorXd x = cg.solve(rhs);
  FluxSolve out;
  out.iterations = int(cg.iterations());
  out.residual = cg.error();
  if (cg.info() != Eigen::Success)
    throw std::runtime_error("steady CG did not converge: residual " + std::to_string(cg.error()) + " after " +
                             std::to_string(cg.iterations()) + " iterations");
  for (long r = 0; r < n; ++r) c[sys.particle[std::size_t(r)]] = x[r];
  out.flow = outletFlow(p, c, s.D_e, h);
  return out;
}

/// The same box and dx with no solid: fluid on every lattice site, free diffusivity, and as many
/// boundary layers as the kernel reaches (at least METHOD.md's three) beyond each end.
ParticleSet openColumn(const ParticleSet& p, double h_factor) {
  ParticleSet o;
  o.dim = p.dim;
  o.axis = p.axis;
  o.dx = p.dx;
  o.lo = p.lo;
  o.hi = p.hi;
  std::array<long, 3> n{1, 1, 1};
  for (int a = 0; a < p.dim; ++a) n[a] = std::max(1L, std::lround((p.hi[a] - p.lo[a]) / p.dx));
  const long layers = std::max(3L, long(std::ceil(2.0 * h_factor)));
  const double v = std::pow(p.dx, p.dim);
  std::array<long, 3> lo{0, 0, 0}, hi = n;
  lo[p.axis] = -layers;
  hi[p.axis] = n[p.axis] + layers;
  for (long k = lo[2]; k < hi[2]; ++k)
    for (long j = lo[1]; j < hi[1]; ++j)
      for (long i = lo[0]; i < hi[0]; ++i) {
        const std::array<long, 3> idx{i, j, k};
        Vec3 x{0, 0, 0};
        for (int a = 0; a < p.dim; ++a) x[a] = p.lo[a] + (double(idx[a]) + 0.5) * p.dx;
        const long along = idx[p.axis];
        const Kind kind = along < 0 ? Kind::Inlet : along >= n[p.axis] ? Kind::Outlet : Kind::Fluid;
        o.add(x, v, 1.0, kind);
      }
  return o;
}

}  // namespace

SteadyResult solveSteady(const ParticleSet& p, const SteadySettings& s) {
  const auto start = std::chrono::steady_clock::now();
  detail::validateParticles(p);
  detail::requirePositive(s.D_e, "D_e");
  detail::requirePositive(s.h_factor, "h_factor");
  detail::requirePositive(s.tolerance, "steady tolerance");
  if (s.max_iterations < 0) throw std::invalid_argument("steady max_iterations must be >= 0");
  const double h = s.h_factor * p.dx;
  const int threads = detail::resolveThreads(s.threads);
  const double area = p.columnVolume() / p.length();

  const Connectivity conn = findConnectivity(p, h);
  SteadyResult r;
  double open_volume = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (conn.open[i]) open_volume += p.volume[i];
  r.porosity_open = open_volume / p.columnVolume();

  const ParticleSet open = openColumn(p, s.h_factor);
  if (s.h_factor <= 1.0 + 1e-12) {
    // At h <= dx only neighbouring planes interact and every particle's neighbourhood is symmetric
    // along the axis, so the solid-free column's steady state is exactly linear between the held
    // planes at -dx/2 (C = 1) and L + dx/2 (C = 0): no solve needed.
    const long N = std::max(1L, std::lround(p.length() / p.dx));
    std::vector<double> c(open.size());
    for (std::size_t i = 0; i < open.size(); ++i) {
      const long k = long(std::floor((open.position[i][p.axis] - p.lo[p.axis]) / p.dx));
      c[i] = std::clamp(double(N - k) / double(N + 1), 0.0, 1.0);
    }
    r.flux_open = outletFlow(open, c, s.D_e, h) / area;
  } else {
    std::vector<bool> all_fluid(open.size());
    for (std::size_t i = 0; i < open.size(); ++i) all_fluid[i] = open.kind[i] == Kind::Fluid;
    r.flux_open = solveFlux(open, all_fluid, s, h, threads).flow / area;
  }

  r.connected = conn.spans;
  if (conn.spans) {
    const FluxSolve f = solveFlux(p, conn.open, s, h, threads);
    r.flux = f.flow / area;
    r.iterations = f.iterations;
    r.residual = f.residual;
    r.connected = r.flux > 0.0;
  }
  r.tau = r.connected ? r.porosity_open * r.flux_open / r.flux : std::numeric_limits<double>::infinity();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace poresph
