// solveTensor: three (two in 2-D) periodic cell problems on one discretisation of the fluid
// particles, then the tensor algebra (Eigen's self-adjoint eigen-solver).
#include "poresph/tensor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "common/validate.hpp"
#include "discretisation/operator.hpp"
#include "linear/system_solve.hpp"
#include "poresph/kernel.hpp"
#include "poresph/pair_aperture.hpp"
#include "poresph/stencil.hpp"

namespace poresph {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The fluid particles alone, with their sub-voxel apertures if any: the cell.
ParticleSet fluidCell(const ParticleSet& p) {
  ParticleSet c = p.frame();
  const std::size_t slots = p.aperture.empty() ? 0 : std::size_t(apertureSlots(p.dim));
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::Fluid) {
      c.add(p.position[i], p.volume[i], p.diffusivity[i], Kind::Fluid);
      c.aperture.insert(c.aperture.end(), p.aperture.begin() + long(i * slots), p.aperture.begin() + long((i + 1) * slots));
    }
  return c;
}
}  // namespace

double freeLatticeDiffusivity(int dim, double dx, double D_e, double h) {
  const CubicSpline kernel(dim, h);
  const double lim = kernel.support() * (1.0 - kSupportTolerance), v = std::pow(dx, dim);
  double sum = 0.0;
  for (const StencilOffset& o : interactionStencil(dim, h / dx)) {
    const double r = std::sqrt(double(o.r2)) * dx;
    if (r < lim) sum += v * pairDiffusivity(D_e, D_e) * kernel.F(r) * double(o.d[0] * o.d[0]) * dx * dx;
  }
  return 0.5 * sum;
}

TensorResult solveTensor(const ParticleSet& particles, const TensorSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  detail::requireMeaningful(settings);
  detail::requirePositive(settings.tolerance, "tensor tolerance");
  if (settings.tolerance >= 1.0)
    throw std::invalid_argument("tensor tolerance = " + detail::num(settings.tolerance) + " must be below 1");
  if (settings.max_iterations < 0) throw std::invalid_argument("tensor max_iterations must be >= 0");
  detail::validateParticles(particles);
  if (!particles.aperture.empty())
    for (int a = 0; a < particles.dim; ++a)
      if (!particles.periodic[std::size_t(a)])
        throw std::invalid_argument(std::string("tensor: a medium with sub-voxel pair apertures must be periodic along every "
                                                "axis (its apertures across the cell's faces come from the geometry; not ") +
                                    "xyz"[a] + ": mkmedium --periodic all)");
  const ParticleSet cell = fluidCell(particles);
  if (cell.size() == 0) throw std::invalid_argument("tensor: the particle set has no fluid particles");
  const int dim = cell.dim;

  DiscretisationSettings ds = settings;
  ds.exclude_closed = false;  // a closed pore carries no mean flux; its chi just follows x
  ds.wrap = {true, true, dim == 3};
  const Discretisation disc(cell, ds);
  const detail::Operator& op = disc.op();

  TensorResult t;
  t.dim = dim;
  t.lattice_path = disc.onLattice();
  for (int a = 0; a < dim; ++a) t.seamed = t.seamed || !cell.periodic[std::size_t(a)];
  double fluid = 0.0;
  for (double v : cell.volume) fluid += v;
  const double box = cell.columnVolume();
  t.porosity = fluid / box;
  t.free_diffusivity = freeLatticeDiffusivity(dim, cell.dx, settings.D_e, disc.h());

  // K is singular (chi + constant is a solution on each component); a shift far below K's
  // smallest nonzero eigenvalue fixes the constant without moving the flux beyond the tolerance.
  const double shift = 1e-12 * t.free_diffusivity / (cell.dx * cell.dx);
  detail::SystemSolveOn solve(op, settings.solver);
  Eigen::Matrix3d d = Eigen::Matrix3d::Zero();
  for (int a = 0; a < dim; ++a) {
    const Eigen::VectorXd f = op.cellSource(a);
    Eigen::VectorXd chi = Eigen::VectorXd::Zero(long(op.size()));
    const SystemSolve r = solve(shift, f, chi, settings.tolerance, settings.max_iterations);
    if (!r.converged)
      throw std::runtime_error(std::string("tensor: CG did not converge along ") + "xyz"[a] + ": residual " +
                               detail::num(r.residual) + " after " + std::to_string(r.iterations) + " iterations" +
                               (r.failure.empty() ? "" : " (" + r.failure + ")"));
    t.iterations[std::size_t(a)] = r.iterations;
    t.residual[std::size_t(a)] = r.residual;
    const std::array<double, 3> flux = op.cellFlux(chi, a);
    for (int b = 0; b < dim; ++b) d(b, a) = flux[std::size_t(b)] / (box * t.porosity * t.free_diffusivity);
  }
  const Eigen::MatrixXd dp = d.topLeftCorner(dim, dim);
  for (int b = 0; b < dim; ++b)
    for (int a = 0; a < dim; ++a) t.d_p[std::size_t(b)][std::size_t(a)] = dp(b, a);
  t.symmetry_defect = (dp - dp.transpose()).norm() / dp.norm();

  const Eigen::MatrixXd sym = 0.5 * (dp + dp.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sym);
  // d_p is relative to free solution, so a percolating direction has d_p of order 1 / tau; below
  // 1e-6 (tau above 10^6) it is what the singular system's shift leaves where no path exists.
  constexpr double floor = 1e-6;
  Eigen::VectorXd inv(dim);
  for (int k = 0; k < dim; ++k) inv[k] = eig.eigenvalues()[k] > floor ? 1.0 / eig.eigenvalues()[k] : kInf;
  // Ascending tau = descending d_p: Eigen sorts eigenvalues ascending.
  for (int k = 0; k < dim; ++k) {
    const int e = dim - 1 - k;
    Eigen::VectorXd axis = eig.eigenvectors().col(e);
    if (axis[cell.axis] < 0.0) axis = -axis;
    t.principal_tau[std::size_t(k)] = inv[e];
    for (int c = 0; c < dim; ++c) t.principal_axes[std::size_t(k)][std::size_t(c)] = axis[c];
    t.axis_angle_deg[std::size_t(k)] = std::acos(std::min(1.0, std::abs(axis[cell.axis]))) * 180.0 / M_PI;
  }
  for (int b = 0; b < dim; ++b) {
    t.open_sided_tau[std::size_t(b)] = dp(b, b) > floor ? 1.0 / dp(b, b) : kInf;
    for (int a = 0; a < dim; ++a) {
      // tau = sum_k v_k v_k^T / d_k: finite only where no non-percolating direction contributes.
      double v = 0.0;
      for (int k = 0; k < dim; ++k) {
        const double c = eig.eigenvectors()(b, k) * eig.eigenvectors()(a, k);
        if (inv[k] < kInf) {
          v += inv[k] * c;
        } else if (std::abs(c) > 1e-12) {
          v = std::copysign(kInf, c);
          break;
        }
      }
      t.tau[std::size_t(b)][std::size_t(a)] = v;
    }
    t.confined_tau[std::size_t(b)] = t.tau[std::size_t(b)][std::size_t(b)];
  }
  t.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

}  // namespace poresph
