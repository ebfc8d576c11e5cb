// solveTensor: three (two in 2-D) periodic cell problems on one discretisation of the fluid
// particles, then the tensor algebra (cell_tensor.hpp).
#include "poresph/tensor.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/validate.hpp"
#include "discretisation/operator.hpp"
#include "linear/system_solve.hpp"
#include "poresph/cell_tensor.hpp"
#include "poresph/kernel.hpp"
#include "poresph/pair_aperture.hpp"
#include "poresph/stencil.hpp"

namespace poresph {

namespace {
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

void validateTensorSettings(const TensorSettings& settings) {
  detail::requireMeaningful(settings);
  detail::requirePositive(settings.tolerance, "tensor tolerance");
  if (settings.tolerance >= 1.0)
    throw std::invalid_argument("tensor tolerance = " + detail::num(settings.tolerance) + " must be below 1");
  if (settings.max_iterations < 0) throw std::invalid_argument("tensor max_iterations must be >= 0");
}

TensorResult solveTensor(const ParticleSet& particles, const TensorSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  validateTensorSettings(settings);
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

  const double shift = cellProblemShift(t.free_diffusivity, cell.dx);
  detail::SystemSolveOn solve(op, settings.solver, settings.cancel);
  for (int a = 0; a < dim; ++a) {
    Eigen::VectorXd chi = Eigen::VectorXd::Zero(long(op.size()));
    const SystemSolve r = solve(shift, op.cellSource(a), chi, settings.tolerance, settings.max_iterations);
    requireCellSolveConverged(r, a);
    t.iterations[std::size_t(a)] = r.iterations;
    t.residual[std::size_t(a)] = r.residual;
    const std::array<double, 3> flux = op.cellFlux(chi, a);
    for (int b = 0; b < dim; ++b)
      t.d_p[std::size_t(b)][std::size_t(a)] = flux[std::size_t(b)] / (box * t.porosity * t.free_diffusivity);
  }
  completeTensor(t, cell.axis);
  t.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

}  // namespace poresph
