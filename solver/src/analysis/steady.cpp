// solveSteady: C = 1 on inlet particles, 0 on outlet particles, the operator's steady state
// 0 = A C + b solved as the symmetric positive definite system  K C = f  of the discretisation
// (discretisation/operator.hpp) by preconditioned CG. Closed pores are left out (they would make
// the system singular). J_open comes from the same operator on the solid-free column.
#include "poresph/steady.hpp"
#include "poresph/steady_tau.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/validate.hpp"
#include "discretisation/operator.hpp"
#include "analysis/steady_flux.hpp"
#include "linear/system_solve.hpp"
#include "poresph/kernel.hpp"
#include "poresph/stencil.hpp"

namespace poresph {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The same box and dx with no solid: fluid on every lattice site, free diffusivity, and as many
/// boundary layers as the kernel reaches (at least METHOD.md's three) beyond each end.
ParticleSet openColumn(const ParticleSet& p, double h_factor) {
  ParticleSet o = p.frame();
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

namespace detail {

FluxSolve solveFlux(const Operator& op, const SteadySettings& s) {
  const auto t0 = Clock::now();
  SystemSolveOn solve(op, s.solver, s.cancel);
  solve.prepare();  // the multigrid hierarchy belongs to the set-up
  FluxSolve out;
  out.setup_seconds = since(t0);
  const auto t1 = Clock::now();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(long(op.size()));
  const SystemSolve r = solve(0.0, op.inletSource(), x, s.tolerance, s.max_iterations);
  out.solve_seconds = since(t1);
  out.iterations = r.iterations;
  out.residual = r.residual;
  if (!r.converged)
    throw std::runtime_error("steady CG did not converge: residual " + std::to_string(r.residual) + " after " +
                             std::to_string(r.iterations) + " iterations" +
                             (r.failure.empty() ? "" : " (" + r.failure + ")"));
  const auto t2 = Clock::now();
  out.flow = op.outletFlow(x);
  out.pair_flux = op.pairFlux(x);
  out.flux_seconds = since(t2);
  return out;
}

void takeFlux(const FluxSolve& f, double area, int axis, int dim, SteadyResult& r) {
  r.flux = f.flow / area;
  r.iterations = f.iterations;
  r.residual = f.residual;
  r.setup_seconds = f.setup_seconds;
  r.solve_seconds = f.solve_seconds;
  r.flux_seconds = f.flux_seconds;
  if (f.pair_flux[std::size_t(axis)] != 0.0)
    for (int b = 0; b < dim; ++b) r.flux_direction[std::size_t(b)] = f.pair_flux[std::size_t(b)] / f.pair_flux[std::size_t(axis)];
  r.connected = r.flux > 0.0;
}

}  // namespace detail

void validateSteadySettings(const SteadySettings& s) {
  detail::requireMeaningful(s);
  detail::requirePositive(s.tolerance, "steady tolerance");
  if (s.tolerance >= 1.0)
    throw std::invalid_argument("steady tolerance = " + detail::num(s.tolerance) +
                                " must be below 1: a relative residual of 1 stops CG before its first iteration");
  if (s.max_iterations < 0) throw std::invalid_argument("steady max_iterations must be >= 0");
  if (!s.exclude_closed)
    throw std::invalid_argument("steady solve: exclude_closed must be true (closed pores make the system singular)");
}

// J_open at h <= dx in closed form: the steady profile is linear,
// C = (N - k) / (N + 1) on plane k, so only the last fluid plane (C = 1 / (N + 1)) feeds the
// first outlet plane, through every lattice offset that reaches it:
//   flow = V / (N + 1) sum_offsets w(offset) prod_lateral (n_a - |d_a|)
// (n_a along a wrapped or mirrored lateral axis, where every site has all its neighbours or
// their images).
double openColumnFluxLinear(const ParticleSet& p, double D_e, double h, const std::array<bool, 3>& wrap,
                            const std::array<bool, 3>& mirror) {
  const CubicSpline kernel(p.dim, h);
  const double lim = kernel.support() * (1.0 - kSupportTolerance), D = D_e;
  const double v = std::pow(p.dx, p.dim);
  std::array<long, 3> n{1, 1, 1};
  for (int a = 0; a < p.dim; ++a) n[a] = std::max(1L, std::lround((p.hi[a] - p.lo[a]) / p.dx));
  const long N = n[p.axis];
  double flow = 0.0;
  for (const StencilOffset& o : interactionStencil(p.dim, h / p.dx)) {
    if (o.d[p.axis] != 1) continue;  // the offsets one plane downstream
    double pairs = 1.0;
    for (int a = 0; a < p.dim; ++a)
      if (a != p.axis) {
        const bool images = wrap[std::size_t(a)] || mirror[std::size_t(a)];
        pairs *= double(images ? n[a] : std::max(0L, n[a] - std::abs(o.d[a])));
      }
    const double r = std::sqrt(double(o.r2)) * p.dx;
    if (r < lim) flow += v * v * pairDiffusivity(D, D) * kernel.F(r) * pairs;
  }
  return flow / double(N + 1) / (p.columnVolume() / p.length());
}

double steadyTau(double porosity_open, double flux_open, double flux) {
  return flux > 0.0 ? porosity_open * flux_open / flux : std::numeric_limits<double>::infinity();
}

SteadyResult solveSteady(const ParticleSet& p, const SteadySettings& s) {
  validateSteadySettings(s);  // the discretisation checks the particles
  return solveSteady(Discretisation(p, s), s);
}

SteadyResult solveSteady(const Discretisation& d, const SteadySettings& s) {
  const auto start = Clock::now();
  validateSteadySettings(s);
  detail::requireSameDiscretisation(d.settings(), s);
  const ParticleSet& p = d.particles();
  const double area = p.columnVolume() / p.length();
  const Connectivity& conn = d.connectivity();

  SteadyResult r;
  r.connectivity_seconds = d.buildSeconds();
  r.lattice_path = d.onLattice();
  double open_volume = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (conn.open[i]) open_volume += p.volume[i];
  r.porosity_open = open_volume / p.columnVolume();

  if (s.h_factor <= 1.0 + 1e-12) {
    // At h <= dx only neighbouring planes interact and every particle's neighbourhood is symmetric
    // along the axis, so the solid-free column's steady state is exactly linear between the held
    // planes at -dx/2 (C = 1) and L + dx/2 (C = 0): no solve needed.
    r.flux_open = openColumnFluxLinear(p, s.D_e, d.h(), s.wrap, s.mirror);
  } else {
    const ParticleSet open = openColumn(p, s.h_factor);
    SteadySettings os = s;
    os.general_path = true;  // h > dx: the lattice implementation does not apply anyway
    os.solver = nullptr;     // a small column, and off the lattice an outside solver may not apply
    r.flux_open = detail::solveFlux(Discretisation(open, os).op(), os).flow / area;
  }

  r.connected = conn.spans;
  if (conn.spans) {
    const auto t_op = Clock::now();
    const detail::Operator& op = d.op();  // built on first use: part of the set-up
    const double op_seconds = since(t_op);
    detail::FluxSolve f = detail::solveFlux(op, s);
    f.setup_seconds += op_seconds;
    detail::takeFlux(f, area, p.axis, p.dim, r);
  }
  r.tau = r.connected ? steadyTau(r.porosity_open, r.flux_open, r.flux) : std::numeric_limits<double>::infinity();
  r.wall_seconds = r.connectivity_seconds + since(start);
  return r;
}

}  // namespace poresph
