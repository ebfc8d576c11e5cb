#pragma once
/// \file cell_tensor.hpp
/// What solveTensor (tensor.hpp) does around its cell solves, shared with the distributed tensor
/// (solver/petsc's solveTensorByBox): the shift that makes the singular cell problem K chi = f
/// definite, and the tensor's algebra once d_p is known (tau = d_p^-1 of its symmetric part,
/// principal values and axes, open-sided and confined tau, the symmetry defect).
///
/// \code
///   const double shift = poresph::cellProblemShift(t.free_diffusivity, dx);   // (shift I + K) chi = f
///   poresph::requireCellSolveConverged(solved, a);                            // per axis a
///   t.d_p[b][a] = flux_b / (fluid_volume * t.free_diffusivity);               // per axis a, from cellFlux
///   poresph::completeTensor(t, gradient_axis);                                 // t.dim and t.d_p set
/// \endcode
#include "poresph/system_solver.hpp"
#include "poresph/tensor.hpp"

namespace poresph {

/// K is singular (chi + a constant solves the cell problem on each connected component): a shift
/// far below K's smallest nonzero eigenvalue fixes the constant without moving the flux beyond
/// the solve's tolerance. In K's units with M = I (the lattice operator's): 1e-12 D_free / dx^2.
double cellProblemShift(double free_diffusivity, double dx);

/// Throws std::runtime_error "tensor: CG did not converge along <axis>: ..." unless r converged.
void requireCellSolveConverged(const SystemSolve& r, int axis);

/// Fills t's tau, principal_tau, principal_axes, axis_angle_deg, symmetry_defect, open_sided_tau
/// and confined_tau from t.dim and t.d_p; principal axes signed positive along gradient_axis.
void completeTensor(TensorResult& t, int gradient_axis);

}  // namespace poresph
