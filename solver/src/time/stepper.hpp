#pragma once
// Time steps of dC/dt = f(C) over a discretisation's unknowns behind one interface. Heun's
// predictor-corrector (METHOD.md eqs. 8-9),
//   C~ = C + dt f(C),   C(t + dt) = (C + C~ + dt f(C~)) / 2,
// has two implementations: the lattice stencil (heun_lattice.cpp: one fused sweep per step, the
// wavefront fast path) and the general sparse operator (heun_general.cpp). The implicit schemes
// (BDF2, Crank-Nicolson, implicit_stepper.cpp) are written once, over the discretisation's
// Operator and CG. Every stepper starts from c on the unknowns and holds the other particles at
// C = 0 (boundaries) or their own c (closed pores, which touch no unknown).
#include <cstddef>
#include <memory>
#include <vector>

#include "poresph/discretisation.hpp"
#include "poresph/transient.hpp"

namespace poresph::detail {

class Stepper {
 public:
  virtual ~Stepper() = default;
  /// Advances the state by n steps: n - 1 of dt, then one of dt_last (to land on an output time).
  /// One thread team runs the whole batch.
  virtual void advance(long n, double dt, double dt_last) = 0;
  void step(double dt) { advance(1, dt, dt); }
  /// Writes the current C of every unknown into c (indexed by particle); other entries untouched.
  virtual void gather(std::vector<double>& c) const = 0;
  /// Ordered interacting pairs (i an unknown, j any particle) the operator sums over.
  virtual std::size_t interactions() const = 0;
  /// Implicit steppers: linear solves and CG iterations so far (0 for Heun).
  virtual long linearSolves() const { return 0; }
  virtual long linearIterations() const { return 0; }
};

/// Heun on the lattice stencil (d.onLattice() must hold; x and y may wrap, z only in 2-D); float
/// state when single_precision.
std::unique_ptr<Stepper> makeLatticeStepper(const Discretisation& d, const std::vector<double>& c,
                                           bool single_precision = false);

/// Heun on the general sparse operator (any discretisation; the lattice one's set too).
std::unique_ptr<Stepper> makeSparseStepper(const Discretisation& d, const std::vector<double>& c);

/// Heun on the lattice operator's sweep (heun_operator.cpp): a 3-D lattice with z wrapped.
std::unique_ptr<Stepper> makeOperatorHeunStepper(const Discretisation& d, const std::vector<double>& c);

/// Heun: the lattice stencil on a lattice discretisation, the operator's sweep where a 3-D one
/// wraps z (double only: std::invalid_argument for single_precision), else the sparse operator.
std::unique_ptr<Stepper> makeHeunStepper(const Discretisation& d, const std::vector<double>& c,
                                         bool single_precision = false);

/// BDF2 or Crank-Nicolson on the discretisation's operator; `tolerance` is CG's relative residual per step.
std::unique_ptr<Stepper> makeImplicitStepper(const Discretisation& d, const std::vector<double>& c,
                                             Integrator scheme, double tolerance);

}  // namespace poresph::detail
