#pragma once
// An aggregation multigrid preconditioner for the lattice systems  (a I + s K) x = r  of
// lattice_operator.hpp (K the SPD operator on the dynamic sites, a >= 0, s > 0).
//  - Aggregates: the dynamic sites of each 2 x 2 x 2 block of the level's grid, split into the
//    pieces connected through the level's own couplings (so a wall or an unconnected dead end
//    inside a block never shares a coarse unknown with the pore beyond it).
//  - Coarse operators: Galerkin P^T K P and P^T P (the mass, diagonal) with P piecewise
//    constant, built straight from the fine couplings, so the fine matrix is never assembled;
//    stored as Eigen sparse matrices. The shift (a, s) only combines them, so changing the step
//    size costs no rebuild.
//  - Smoother: Chebyshev polynomial of D^{-1} A (Jacobi-scaled) on [lmax / ratio, lmax], lmax
//    from 12 power iterations times 1.1 on the fine level, the Gershgorin bound 2 below; the same
//    polynomial before and after the coarse correction, so the cycle is symmetric and serves as
//    a CG preconditioner.
//  - Cycle: W (two coarse cycles per visit; with 2 x 2 x 2 aggregates a coarse level has 1/6 to
//    1/8 of the unknowns, so this costs little) and the coarse correction scaled by 1.5, because
//    piecewise-constant Galerkin operators are too stiff for smooth errors (about 2x per level).
//    Measured on porous columns: a V-cycle needs 31 CG iterations at 100^3 sites and grows with
//    size; this W-cycle 15.
//  - Coarsest level (at most `coarsest` unknowns): Eigen's SimplicialLDLT.
// Rows and coarse unknowns are split statically over threads, every sum has a fixed order:
// the thread count cannot change a result.
//
//   LatticeMultigrid mg(op);           // op: LatticeOperator
//   mg.setShift(0.0, 1.0);             // precondition K (steady); (a, dt) for a M + dt K
//   mg.apply(r, z);                    // z = B r, one cycle
#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "discretisation/lattice_operator.hpp"

namespace poresph::detail {

struct MultigridSettings {
  int degree = 2;              ///< Chebyshev degree of each pre- and post-smoothing
  double ratio = 2.5;          ///< smoothing interval [lmax / ratio, lmax]
  std::size_t coarsest = 2000; ///< solve directly at or below this many unknowns
  double overcorrect = 1.5;    ///< coarse correction scale (< 2 keeps the cycle positive definite)
  int cycles = 2;              ///< coarse-level cycles per visit (1 = V, 2 = W)
};

class LatticeMultigrid {
 public:
  explicit LatticeMultigrid(const LatticeOperator& op, MultigridSettings settings = {});
  ~LatticeMultigrid();
  LatticeMultigrid(const LatticeMultigrid&) = delete;
  LatticeMultigrid& operator=(const LatticeMultigrid&) = delete;

  /// Precondition a I + s K from now on (refactors the coarsest level when (a, s) changes).
  void setShift(double a, double s);
  /// z = B r: one cycle (z's old content is ignored). r must vanish off the dynamic sites; so will z.
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& z);
  /// The same, run by every member of a team (common/team.hpp) after setShift; returns after a sync.
  void apply(const Member& m, const Eigen::VectorXd& r, Eigen::VectorXd& z);

  /// Levels including the fine one, and the unknowns of each.
  std::size_t levels() const;
  std::size_t unknowns(std::size_t level) const;

 private:
  struct Level;
  void cycle(const Member& m, std::size_t l, const Eigen::VectorXd& b, Eigen::VectorXd& x);
  void smoothFine(const Member& m, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool zero_start);
  void smoothCoarse(const Member& m, Level& L, bool zero_start);

  const LatticeOperator& op_;
  MultigridSettings settings_;
  std::vector<std::unique_ptr<Level>> coarse_;  // levels 1, 2, ...
  double lmax_fine_ = 2.0;                      // power-iteration estimate for D^{-1} K on the fine level
  double a_ = -1.0, s_ = -1.0;
  Eigen::VectorXd r0_, d0_;                     // fine-level scratch
  int threads_ = 1;
};

}  // namespace poresph::detail
