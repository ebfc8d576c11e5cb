#pragma once
// Time steps of dC/dt = f(C) over the dynamic particles behind one interface. Heun's
// predictor-corrector (METHOD.md eqs. 8-9),
//   C~ = C + dt f(C),   C(t + dt) = (C + C~ + dt f(C~)) / 2,
// has two implementations: the general sparse operator (any particle set) and the lattice stencil
// (particles on the dx lattice with uniform volume and diffusivity). The implicit schemes (BDF2,
// Crank-Nicolson) run on the matrix-free lattice operator for such sets, else on the general one.
#include <cstddef>
#include <memory>
#include <vector>

#include "poresph/particle_set.hpp"
#include "poresph/transient.hpp"

namespace poresph::detail {

class Stepper {
 public:
  virtual ~Stepper() = default;
  /// Advances the state by n steps: n - 1 of dt, then one of dt_last (to land on an output time).
  /// One thread team runs the whole batch.
  virtual void advance(long n, double dt, double dt_last) = 0;
  void step(double dt) { advance(1, dt, dt); }
  /// Writes the current C of every dynamic particle into c (indexed by particle); other entries untouched.
  virtual void gather(std::vector<double>& c) const = 0;
  /// Ordered interacting pairs (i dynamic, j any) the operator sums over.
  virtual std::size_t interactions() const = 0;
  /// Implicit steppers: linear solves and CG iterations so far (0 for Heun).
  virtual long linearSolves() const { return 0; }
  virtual long linearIterations() const { return 0; }
  /// True when the operator runs on the dense lattice (the Heun stencil, or the implicit schemes'
  /// matrix-free operator); false for the general sparse operator.
  virtual bool onLattice() const = 0;
};

/// Both steppers start from c[i] on dynamic particles and hold every other particle at c[j].
struct StepperInput {
  const ParticleSet* particles = nullptr;
  const std::vector<bool>* dynamic = nullptr;
  const std::vector<double>* c = nullptr;
  double D_e = 0.0, h = 0.0;
  int threads = 1;
  bool single_precision = false;  ///< lattice stencil only: float state and weights
};

std::unique_ptr<Stepper> makeSparseStepper(const StepperInput& in);

/// BDF2 or Crank-Nicolson (implicit_stepper.cpp); `tolerance` is CG's relative residual per step.
/// Uniform lattice sets (lattice_detect.hpp) get the matrix-free operator with multigrid CG unless
/// allow_lattice is false; any other set the general sparse operator with Jacobi CG.
std::unique_ptr<Stepper> makeImplicitStepper(const StepperInput& in, Integrator scheme, double tolerance,
                                             bool allow_lattice = true);

/// nullptr when the set is not a uniform lattice or the stencil does not apply (h > dx).
std::unique_ptr<Stepper> makeLatticeStepper(const StepperInput& in);

}  // namespace poresph::detail
