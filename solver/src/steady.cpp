// solveSteady: C = 1 on inlet particles, 0 on outlet particles, the operator's steady state
// 0 = A C + b solved as the symmetric positive definite system  (-diag(V) A) C = diag(V) b.
// Lattice sets: matrix-free operator, multigrid-preconditioned CG (lattice_pcg.hpp), flood-fill
// connectivity. Other sets: the assembled general operator with Eigen's conjugate gradients and a
// diagonal (Jacobi) preconditioner: it parallelises with the OpenMP product (Lower|Upper) and
// costs nothing to build, where an incomplete Cholesky factorisation is serial.
// Closed pores are left out (they would make the system singular).
#include "poresph/steady.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/IterativeLinearSolvers>

#include "lattice_connectivity.hpp"
#include "lattice_detect.hpp"
#include "lattice_operator.hpp"
#include "lattice_pcg.hpp"
#include "neighbours.hpp"
#include "poresph/connectivity.hpp"
#include "poresph/kernel.hpp"
#include "sph_operator.hpp"
#include "validate.hpp"

namespace poresph {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct FluxSolve {
  double flow = 0.0;  // mass per time into the outlet particles, per unit C_0
  int iterations = 0;
  double residual = 0.0;
  double setup_seconds = 0.0, solve_seconds = 0.0, flux_seconds = 0.0;
};

[[noreturn]] void notConverged(double residual, long iterations) {
  throw std::runtime_error("steady CG did not converge: residual " + std::to_string(residual) + " after " +
                           std::to_string(iterations) + " iterations");
}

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
      flow += p.volume[o] * p.volume[j] * pairDiffusivity(Do, Dj) * kernel.F(dist) * (c[j] - c[o]);
    });
  }
  return flow;
}

FluxSolve solveFlux(const ParticleSet& p, const std::vector<bool>& dynamic, const SteadySettings& s, double h,
                    int threads) {
  const auto t0 = Clock::now();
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
  FluxSolve out;
  out.setup_seconds = since(t0);
  const auto t1 = Clock::now();
  const Eigen::VectorXd x = cg.solve(rhs);
  out.solve_seconds = since(t1);
  out.iterations = int(cg.iterations());
  out.residual = cg.error();
  if (cg.info() != Eigen::Success) notConverged(cg.error(), cg.iterations());
  const auto t2 = Clock::now();
  for (long r = 0; r < n; ++r) c[sys.particle[std::size_t(r)]] = x[r];
  out.flow = outletFlow(p, c, s.D_e, h);
  out.flux_seconds = since(t2);
  return out;
}

/// The lattice path: matrix-free operator, multigrid-preconditioned CG; the outlet flow summed on
/// the dense box (an outlet site's neighbours are dynamic, held at 0, or inlet sites held at 1).
FluxSolve solveLatticeFlux(const ParticleSet& p, const detail::LatticeGrid& g, const std::vector<bool>& dynamic,
                           const SteadySettings& s, int threads) {
  const auto t0 = Clock::now();
  std::vector<double> held(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) held[i] = p.kind[i] == Kind::Inlet ? 1.0 : 0.0;
  const detail::LatticeOperator op(g, dynamic, held, threads);
  std::vector<double>().swap(held);
  detail::LatticePcg pcg(op);
  FluxSolve out;
  out.setup_seconds = since(t0);
  const auto t1 = Clock::now();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(long(op.sites()));
  const int max_it = s.max_iterations > 0 ? s.max_iterations : 1000;
  const detail::LatticePcg::Result r = pcg.solve(0.0, 1.0, op.source(), x, s.tolerance, max_it);
  out.solve_seconds = since(t1);
  out.iterations = r.iterations;
  out.residual = r.residual;
  if (!r.converged) notConverged(r.residual, r.iterations);
  const auto t2 = Clock::now();
  std::vector<std::uint8_t> inlet(g.sites(), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::Inlet) inlet[std::size_t(g.site[i])] = 1;
  const Eigen::VectorXd& dg = op.diag();
  double flow = 0.0;
  for (std::size_t o = 0; o < p.size(); ++o) {
    if (p.kind[o] != Kind::Outlet) continue;
    for (const auto& [off, w] : op.neighbours()) {
      const long j = long(g.site[o]) + off;
      flow += w * (dg[j] >= 0.0 ? x[j] : inlet[std::size_t(j)] ? 1.0 : 0.0);
    }
  }
  out.flow = g.volume * flow;
  out.flux_seconds = since(t2);
  return out;
}

/// Outlet flow of the solid-free column at h <= dx in closed form: the steady profile is linear,
/// C = (N - k) / (N + 1) on plane k, so only the last fluid plane (C = 1 / (N + 1)) feeds the
/// first outlet plane, through every lattice offset that reaches it:
///   flow = V / (N + 1) sum_offsets w(offset) prod_lateral (n_a - |d_a|).
double openColumnFlowLinear(const ParticleSet& p, double D_e, double h) {
  const CubicSpline kernel(p.dim, h);
  const double lim = kernel.support() * (1.0 - kSupportTolerance), D = D_e;
  const double v = std::pow(p.dx, p.dim);
  std::array<long, 3> n{1, 1, 1};
  for (int a = 0; a < p.dim; ++a) n[a] = std::max(1L, std::lround((p.hi[a] - p.lo[a]) / p.dx));
  const long N = n[p.axis];
  std::array<int, 3> range{0, 0, 0};
  for (int a = 0; a < p.dim; ++a) range[a] = a == p.axis ? 0 : 1;
  double flow = 0.0;
  for (int dz = -range[2]; dz <= range[2]; ++dz)
    for (int dy = -range[1]; dy <= range[1]; ++dy)
      for (int dx = -range[0]; dx <= range[0]; ++dx) {
        const std::array<int, 3> d{dx, dy, dz};
        double pairs = 1.0, r2 = 1.0;  // one step along the axis
        for (int a = 0; a < p.dim; ++a)
          if (a != p.axis) {
            pairs *= double(std::max(0L, n[a] - std::abs(d[a])));
            r2 += double(d[a] * d[a]);
          }
        const double r = std::sqrt(r2) * p.dx;
        if (r < lim) flow += v * v * pairDiffusivity(D, D) * kernel.F(r) * pairs;
      }
  return flow / double(N + 1);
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
  detail::requireMatchingConnectivity(p, s.connectivity);
  const double h = s.h_factor * p.dx;
  const int threads = detail::resolveThreads(s.threads);
  const double area = p.columnVolume() / p.length();

  auto t = Clock::now();
  const std::optional<detail::LatticeGrid> grid =
      s.general_path ? std::nullopt : detail::detectLattice(p, h, s.D_e);
  const Connectivity conn = s.connectivity ? *s.connectivity
                            : grid         ? detail::latticeConnectivity(p, *grid)
                                           : findConnectivity(p, h);
  SteadyResult r;
  r.connectivity_seconds = since(t);
  r.lattice_path = grid.has_value();
  double open_volume = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (conn.open[i]) open_volume += p.volume[i];
  r.porosity_open = open_volume / p.columnVolume();

  if (s.h_factor <= 1.0 + 1e-12) {
    // At h <= dx only neighbouring planes interact and every particle's neighbourhood is symmetric
    // along the axis, so the solid-free column's steady state is exactly linear between the held
    // planes at -dx/2 (C = 1) and L + dx/2 (C = 0): no solve needed.
    r.flux_open = openColumnFlowLinear(p, s.D_e, h) / area;
  } else {
    const ParticleSet open = openColumn(p, s.h_factor);
    std::vector<bool> all_fluid(open.size());
    for (std::size_t i = 0; i < open.size(); ++i) all_fluid[i] = open.kind[i] == Kind::Fluid;
    r.flux_open = solveFlux(open, all_fluid, s, h, threads).flow / area;
  }

  r.connected = conn.spans;
  if (conn.spans) {
    const FluxSolve f = grid ? solveLatticeFlux(p, *grid, conn.open, s, threads) : solveFlux(p, conn.open, s, h, threads);
    r.flux = f.flow / area;
    r.iterations = f.iterations;
    r.residual = f.residual;
    r.setup_seconds = f.setup_seconds;
    r.solve_seconds = f.solve_seconds;
    r.flux_seconds = f.flux_seconds;
    r.connected = r.flux > 0.0;
  }
  r.tau = r.connected ? r.porosity_open * r.flux_open / r.flux : std::numeric_limits<double>::infinity();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace poresph
