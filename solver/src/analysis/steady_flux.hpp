#pragma once
// The steady solve on an operator and what the steady result takes from it, shared by
// solveSteady (a particle set's discretisation) and solveSteadyFromLatticeFile (an operator built
// from the file's sites): one definition of the solve, the outlet flux and the flux direction.
#include <array>

#include "discretisation/operator.hpp"
#include "poresph/steady.hpp"

namespace poresph::detail {

struct FluxSolve {
  double flow = 0.0;                         // mass per time into the outlet particles, per unit C_0
  std::array<double, 3> pair_flux{0, 0, 0};  // Operator::pairFlux of the solution
  int iterations = 0;
  double residual = 0.0;
  double setup_seconds = 0.0, solve_seconds = 0.0, flux_seconds = 0.0;
};

/// K x = f (the inlet held at 1, every other held particle at 0) on `op` by s.solver or the
/// built-in CG, and the outlet flow of the solution. Throws std::runtime_error when CG does not
/// converge.
FluxSolve solveFlux(const Operator& op, const SteadySettings& s);

/// r's flux, iterations, timings, flux direction and connected from f (area: the column's
/// cross-section, axis and dim: the frame's).
void takeFlux(const FluxSolve& f, double area, int axis, int dim, SteadyResult& r);

}  // namespace poresph::detail
