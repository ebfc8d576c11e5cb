#pragma once
// The discretised SPH diffusion operator of METHOD.md section 3 in its symmetric form, the one
// interface every solver works through (the implicit integrators, the steady solve, CG):
//   M dC/dt = -K C + f,
// M = diag(V) the mass, K = -M A symmetric positive semi-definite, f the held neighbours' source.
// Two implementations: the lattice one (lattice_operator.hpp: matrix-free on the dx lattice, M = I
// after dividing by the common V) and the general one (general_operator.hpp: any particle set, K
// assembled). State vectors hold one entry per unknown, in the implementation's order; scatter and
// gather translate to and from per-particle values.
#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "common/team.hpp"

namespace poresph::detail {

/// z = B r for the systems (a M + s K) x = r; setShift (outside a team) before apply when (a, s)
/// changes. apply is called by every member of a team (team.hpp) and returns after a sync.
class Preconditioner {
 public:
  virtual ~Preconditioner() = default;
  virtual void setShift(double a, double s) = 0;
  virtual void apply(const Member& m, const Eigen::VectorXd& r, Eigen::VectorXd& z) = 0;
};

class Operator {
 public:
  virtual ~Operator() = default;

  /// Length of the state vectors: one entry per unknown.
  virtual std::size_t size() const = 0;
  /// Threads the products and reductions over these vectors use.
  virtual int threads() const = 0;

  /// y = gamma base + delta (a M + s K) x on the unknowns, base = y when null (y must not alias x);
  /// gamma = 0 ignores base. With base = b, gamma = 1, delta = -1: the residual in one sweep.
  /// Called by every member of a team, each computing its piece; returns after a sync.
  virtual void apply(const Member& m, const Eigen::VectorXd& x, Eigen::VectorXd& y, double a, double s,
                     double gamma, double delta, const Eigen::VectorXd* base = nullptr) const = 0;
  /// The same in a team of its own.
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y, double a, double s, double gamma, double delta,
             const Eigen::VectorXd* base = nullptr) const {
    Team(threads()).run([&](const Member& m) { apply(m, x, y, a, s, gamma, delta, base); });
  }
  /// M's diagonal, or nullptr where M = I.
  virtual const Eigen::VectorXd* mass() const = 0;
  /// x = M x.
  void massTimes(Eigen::VectorXd& x) const {
    if (const Eigen::VectorXd* v = mass()) x.array() *= v->array();
  }
  /// f when the inlet particles are held at C = 1 and every other held particle at 0: the steady
  /// problem's right-hand side.
  virtual Eigen::VectorXd inletSource() const = 0;
  /// b of dC/dt = A C + b (so f = M b) when the particles that are not unknowns are held at
  /// `held` (per particle); the transient holds its boundaries at 0.
  virtual Eigen::VectorXd heldSource(const std::vector<double>& held) const = 0;
  /// Mass per time into the outlet particles from the state x, inlet held at 1 [V C / s].
  virtual double outletFlow(const Eigen::VectorXd& x) const = 0;

  /// (1/2) sum over interacting pairs (i, j), at least one an unknown, of V_i w_ij d_ij (C_j - C_i),
  /// C = x on the unknowns and the steady problem's held values elsewhere (1 on inlets, else 0):
  /// minus the column's volume times its mean flux vector [V C m / s].
  virtual std::array<double, 3> pairFlux(const Eigen::VectorXd& x) const = 0;
  /// The homogenisation cell problem (every axis wrapped, every particle an unknown): with
  /// C = x_axis + chi, the steady state is  K chi = f  with this f (f_i = V_i sum_j w_ij d_ij,axis,
  /// d_ij the minimum-image displacement x_j - x_i).
  virtual Eigen::VectorXd cellSource(int axis) const = 0;
  /// (1/2) sum_i V_i sum_j w_ij d_ij,b (d_ij,axis + chi_j - chi_i) for b = 0, 1, 2: the cell's
  /// volume times the mean flux -J_b of C = x_axis + chi [m^5/s, divided by the cell volume D_b,axis].
  virtual std::array<double, 3> cellFlux(const Eigen::VectorXd& chi, int axis) const = 0;

  /// The state of per-particle values c (read on the unknowns' particles only), and back: gather
  /// writes the unknowns' entries of c and leaves the others alone.
  virtual Eigen::VectorXd scatter(const std::vector<double>& c) const = 0;
  virtual void gather(const Eigen::VectorXd& x, std::vector<double>& c) const = 0;

  /// Ordered interacting pairs (i an unknown, j any particle).
  virtual std::size_t interactions() const = 0;
  /// The preconditioner CG uses on this operator, and CG's iteration cap when the caller gives none.
  virtual std::unique_ptr<Preconditioner> preconditioner() const = 0;
  virtual int defaultMaxIterations() const = 0;
};

}  // namespace poresph::detail
