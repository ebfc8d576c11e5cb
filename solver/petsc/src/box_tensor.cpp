// solveTensorByBox (petsc_box_tensor.hpp): per rank, read the box with a wrapped halo and number
// its fluid sites (lattice_share.hpp), build shift I + K and the three cell sources, then per axis
// one solve on the one KSP and the reduced cell flux; the algebra is solveTensor's (cell_tensor.hpp).
#include "poresph/petsc_box_tensor.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ksp_solve.hpp"
#include "lattice_share.hpp"
#include "petsc_error.hpp"
#include "poresph/cell_tensor.hpp"

namespace poresph::petsc {

using detail::check;

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

std::string boxTensorRefusal(const LatticeLayout&, const TensorSettings& s) {
  if (s.h_factor > 1.0 + 1e-12)
    return "the distributed tensor takes h <= dx (h_factor " + std::to_string(s.h_factor) + ")";
  if (s.general_path) return "the distributed tensor runs on the lattice operator, not general_path";
  return "";
}

BoxTensorResult solveTensorByBox(const std::string& path, const TensorSettings& s) {
  const auto start = Clock::now();
  validateTensorSettings(s);
  BoxTensorResult out;
  out.layout = detail::acceptedLayout(path, [&](const LatticeLayout& layout) { return boxTensorRefusal(layout, s); });
  const LatticeLayout& l = out.layout;
  const ParticleSet& p = l.frame;

  // The cell: every axis wrapped, no held layers; the halo read across the faces.
  const std::array<bool, 3> every{true, true, p.dim == 3};
  const double h = s.h_factor * p.dx;
  detail::LatticeShare sh(l, {every, {false, false, false}, -1}, h, s.D_e);
  sh.read(every, out.stats);
  out.ranks = sh.inputs;
  if (sh.fluid_total == 0) throw std::invalid_argument("tensor: " + path + " has no fluid sites");

  TensorResult& t = out.tensor;
  t.dim = p.dim;
  t.lattice_path = true;
  for (int a = 0; a < p.dim; ++a) t.seamed = t.seamed || !p.periodic[std::size_t(a)];
  const double volume = std::pow(p.dx, p.dim), box = p.columnVolume();
  t.porosity = double(sh.fluid_total) * volume / box;
  t.free_diffusivity = freeLatticeDiffusivity(p.dim, p.dx, s.D_e, h);

  // Rows and the cell sources f_a = dx sum_j w_ij d_ij,a over the fluid neighbours (operator.hpp).
  const auto t_assembly = Clock::now();
  sh.numberRows();
  std::vector<double> source(3 * std::size_t(sh.owned), 0.0);
  sh.assemble(cellProblemShift(t.free_diffusivity, p.dx), [&](PetscInt row, const detail::LatticeOffset& o, detail::Reach) {
    for (std::size_t a = 0; a < 3; ++a) source[3 * std::size_t(row) + a] += p.dx * o.w * o.d[a];
  });
  out.stats.assembly_seconds = since(t_assembly);

  detail::KspSolve ksp(sh.A, out.stats);
  const PetscInt max_it = detail::latticeMaxIterations(s.max_iterations);
  for (int a = 0; a < p.dim; ++a) {
    PetscScalar* bv = nullptr;
    check(VecGetArray(sh.b, &bv), "VecGetArray");
    for (PetscInt q = 0; q < sh.owned; ++q) bv[q] = source[3 * std::size_t(q) + std::size_t(a)];
    check(VecRestoreArray(sh.b, &bv), "VecRestoreArray");
    check(VecSet(sh.x, 0.0), "VecSet");
    const SystemSolve solved = ksp.solve(sh.b, sh.x, s.tolerance, max_it, out.stats);
    requireCellSolveConverged(solved, a);
    t.iterations[std::size_t(a)] = solved.iterations;
    t.residual[std::size_t(a)] = solved.residual;
    // cellFlux: (1/2) sum_i V sum_j w_ij d_ij,b (d_ij,a + chi_j - chi_i), over every rank's rows.
    const std::array<double, 3> flux = sh.pairMoments(
        [&](const detail::PairEnd& e) { return 0.5 * (e.offset.d[std::size_t(a)] * p.dx + e.xj - e.xs); });
    for (int b = 0; b < p.dim; ++b)
      t.d_p[std::size_t(b)][std::size_t(a)] = volume * flux[std::size_t(b)] / (box * t.porosity * t.free_diffusivity);
  }
  completeTensor(t, p.axis);
  t.wall_seconds = since(start);
  return out;
}

}  // namespace poresph::petsc
