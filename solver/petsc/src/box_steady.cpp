// solveSteadyByBox (petsc_box_steady.hpp): per rank, read the box and number its fluid sites
// (lattice_share.hpp), build the rows with the inlet and outlet layers held, solve, reduce the fluxes.
#include "poresph/petsc_box_steady.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ksp_solve.hpp"
#include "lattice_share.hpp"
#include "petsc_error.hpp"
#include "poresph/steady_lattice_file.hpp"
#include "poresph/steady_tau.hpp"

namespace poresph::petsc {

using detail::check;

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

// The same media and settings as the built-in solve from the file's sites: both rely on the file's
// flood fill instead of one of their own.
std::string boxSteadyRefusal(const LatticeLayout& l, const SteadySettings& s) { return latticeFileSteadyRefusal(l, s); }

BoxSteadyResult solveSteadyByBox(const std::string& path, const SteadySettings& s) {
  const auto start = Clock::now();
  validateSteadySettings(s);
  BoxSteadyResult out;
  out.layout = detail::acceptedLayout(path, [&](const LatticeLayout& layout) { return boxSteadyRefusal(layout, s); });
  const LatticeLayout& l = out.layout;
  const ParticleSet& p = l.frame;

  // The halo is clipped: couplings across a wrapped face come from the DMDA's periodic ghosts.
  detail::LatticeShare sh(l, {s.wrap, s.mirror, p.axis}, s.h_factor * p.dx, s.D_e);
  sh.read({false, false, false}, out.stats);
  out.ranks = sh.inputs;
  const double read_seconds = since(start);

  SteadyResult& r = out.steady;
  r.lattice_path = true;
  r.connectivity_seconds = read_seconds;
  const double volume = std::pow(p.dx, p.dim);
  r.porosity_open = double(l.fluid_site_count) * volume / p.columnVolume();
  r.flux_open = openColumnFluxLinear(p, s.D_e, s.h_factor * p.dx, s.wrap, s.mirror);
  if (sh.fluid_total == 0) {  // no fluid: nothing to solve, nothing connected
    r.tau = steadyTau(r.porosity_open, r.flux_open, 0.0);
    r.wall_seconds = since(start);
    return out;
  }

  const auto t_assembly = Clock::now();
  sh.numberRows();
  std::vector<double> source(std::size_t(sh.owned), 0.0);  // the inlet layer held at 1
  sh.assemble(0.0, [&](PetscInt row, const detail::LatticeOffset& o, detail::Reach kind) {
    if (kind == detail::Reach::Inlet) source[std::size_t(row)] += o.w;
  });
  {
    PetscScalar* bv = nullptr;
    check(VecGetArray(sh.b, &bv), "VecGetArray");
    for (PetscInt q = 0; q < sh.owned; ++q) bv[q] = source[std::size_t(q)];
    check(VecRestoreArray(sh.b, &bv), "VecRestoreArray");
  }
  out.stats.assembly_seconds = since(t_assembly);

  SystemSolve solved;
  {
    detail::KspSolve ksp(sh.A, out.stats);
    const PetscInt max_it = detail::latticeMaxIterations(s.max_iterations);
    solved = ksp.solve(sh.b, sh.x, s.tolerance, max_it, out.stats);
  }
  r.iterations = solved.iterations;
  r.residual = solved.residual;
  r.setup_seconds = out.stats.assembly_seconds + out.stats.setup_seconds;
  r.solve_seconds = out.stats.solve_seconds;
  if (!solved.converged)
    throw std::runtime_error("steady CG did not converge: residual " + std::to_string(solved.residual) + " after " +
                             std::to_string(solved.iterations) + " iterations" +
                             (solved.failure.empty() ? "" : " (" + solved.failure + ")"));

  // Outlet flow (what the outlet layer takes from the owned sites beside it) and the pair flux
  // moments of the built-in's pairFlux, over owned sites, then summed over the ranks.
  const auto t_flux = Clock::now();
  double outlet_flow = 0.0;
  const std::array<double, 3> moments = sh.pairMoments([&](const detail::PairEnd& e) {
    if (e.kind == detail::Reach::Inlet) return 1.0 - e.xs;
    if (e.kind == detail::Reach::Outlet) {
      outlet_flow += e.offset.w * e.xs;
      return -e.xs;
    }
    return 0.5 * (e.xj - e.xs);  // a pair of unknowns is met from both ends
  });
  double outlet_all = 0.0;
  MPI_Allreduce(&outlet_flow, &outlet_all, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  const double area = p.columnVolume() / p.length();
  r.flux = volume * outlet_all / area;
  r.flux_seconds = since(t_flux);
  r.connected = r.flux > 0.0;
  const double axial = volume * moments[std::size_t(p.axis)];
  if (axial != 0.0)
    for (int b = 0; b < p.dim; ++b) r.flux_direction[std::size_t(b)] = volume * moments[std::size_t(b)] / axial;
  r.tau = steadyTau(r.porosity_open, r.flux_open, r.flux);
  r.wall_seconds = since(start);
  return out;
}

}  // namespace poresph::petsc
