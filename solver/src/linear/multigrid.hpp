#pragma once
// An aggregation multigrid preconditioner for the systems  (a M + s K) x = r  of either operator
// (operator.hpp; K the SPD operator on the unknowns, M its mass, a >= 0, s > 0): the lattice one
// (lattice_operator.hpp, M = I, matrix-free) and the general one (general_operator.hpp, K
// assembled; its unknowns are put in blocks by their positions, so sub-voxel media are lattice
// sites with their own V and pair apertures and aggregate exactly like the lattice).
//  - Aggregates: the unknowns of each 2 x 2 x 2 block of the level's grid, split into the
//    pieces connected through the level's own couplings (so a wall or an unconnected dead end
//    inside a block never shares a coarse unknown with the pore beyond it).
//  - Coarse operators: Galerkin P^T K P and P^T M P (the mass, diagonal) with P piecewise
//    constant, built straight from the fine couplings (the lattice operator is never assembled);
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
//   AggregationMultigrid mg(op);       // op: LatticeOperator or GeneralOperator
//   mg.setShift(0.0, 1.0);             // precondition K (steady); (a, dt) for a M + dt K
//   mg.apply(r, z);                    // z = B r, one cycle
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "discretisation/operator.hpp"

namespace poresph::detail {

class GeneralOperator;
class LatticeOperator;

struct MultigridSettings {
  int degree = 2;              ///< Chebyshev degree of each pre- and post-smoothing
  double ratio = 2.5;          ///< smoothing interval [lmax / ratio, lmax]
  std::size_t coarsest = 2000; ///< solve directly at or below this many unknowns
  double overcorrect = 1.5;    ///< coarse correction scale (< 2 keeps the cycle positive definite)
  int cycles = 2;              ///< coarse-level cycles per visit (1 = V, 2 = W)
};

class AggregationMultigrid {
 public:
  explicit AggregationMultigrid(const LatticeOperator& op, MultigridSettings settings = {});
  explicit AggregationMultigrid(const GeneralOperator& op, MultigridSettings settings = {});
  ~AggregationMultigrid();
  AggregationMultigrid(const AggregationMultigrid&) = delete;
  AggregationMultigrid& operator=(const AggregationMultigrid&) = delete;

  /// Precondition a M + s K from now on (refactors the coarsest level when (a, s) changes).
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
  /// The levels below the fine one: `block` gives each fine unknown's block on the level-1 grid
  /// `grid`, `entry` its index in the operator's vectors, couple(u, fn) calls fn(v, K_uv) for the
  /// entries of unknown u's row of K (the diagonal included; v an unknown's number).
  template <class Couple>
  void build(const std::vector<std::int64_t>& block, const std::array<long, 3>& grid,
             const std::vector<std::int64_t>& entry, Couple&& couple);
  void cycle(const Member& m, std::size_t l, const Eigen::VectorXd& b, Eigen::VectorXd& x);
  void smoothFine(const Member& m, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool zero_start);
  void smoothCoarse(const Member& m, Level& L, bool zero_start);

  const Operator& op_;
  MultigridSettings settings_;
  const Eigen::VectorXd& fine_diag_;            // diag(K) on the unknowns, < 0 on other entries
  const Eigen::VectorXd* fine_mass_;            // diag(M), nullptr for M = I
  std::size_t fine_unknowns_ = 0;
  std::vector<std::unique_ptr<Level>> coarse_;  // levels 1, 2, ...
  double lmax_fine_ = 2.0;                      // power-iteration estimate for D^{-1} K on the fine level
  double a_ = -1.0, s_ = -1.0;
  Eigen::VectorXd r0_, d0_;                     // fine-level scratch
  int threads_ = 1;
};

}  // namespace poresph::detail

namespace poresph::detail {
/// The multigrid as the Preconditioner of an operator (what Operator::preconditioner() returns).
std::unique_ptr<Preconditioner> multigridPreconditioner(const LatticeOperator& op);
std::unique_ptr<Preconditioner> multigridPreconditioner(const GeneralOperator& op);
}  // namespace poresph::detail
