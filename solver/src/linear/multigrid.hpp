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
//    stored as CSR matrices in double, in sliced ELLPACK in float (sliced_matrix.hpp). The shift
//    (a, s) only combines them, so changing the step size costs no rebuild.
//  - Smoother: Chebyshev polynomial of D^{-1} A (Jacobi-scaled) on [lmax / ratio, lmax], lmax
//    the Gershgorin bound 2, except on the fine level of a double cycle or of a shifted system (12
//    power iterations times 1.1); the same polynomial before and after the coarse correction, so
//    the cycle is symmetric and serves as a CG preconditioner. Degree 2 on the fine level, 1 on
//    level 1 (Jacobi damped by 0.8) and 3 below it (MultigridSettings): level 1 holds a fifth of
//    the fine unknowns and is visited twice a cycle, so its products cost the most after the fine
//    level's, while the levels below are small; against degree 2 on every level this takes 5
//    level-1 products a cycle instead of 9 and the same CG iterations on 60 x 60 x 88 to 128^3
//    media, one more at 256^3.
//  - Cycle: W (two coarse cycles per visit; with 2 x 2 x 2 aggregates a coarse level has 1/6 to
//    1/8 of the unknowns, so this costs little) and the coarse correction scaled by 1.7 (1.5 for
//    a shifted system), because piecewise-constant Galerkin operators are too stiff for smooth
//    errors (about 2x per level). Measured on porous columns: a V-cycle needs 31 CG iterations at
//    100^3 sites and grows with size; this W-cycle 14. With 1.5 for K alone: 15 at 100^3, 18
//    instead of 17 on the paper's column, the same at 256^3; with 1.7 for shifted systems BDF2
//    took 471 CG iterations instead of 433 (bench implicit, factor 50).
//  - Coarsest level (at most `coarsest` unknowns): Eigen's SimplicialLDLT, in double.
// Precision: on a lattice operator whose K is nonsingular (some unknown couples to a held
// particle: every column solve, every implicit step) the cycle runs in float (a float copy of the
// fine diagonal, float vectors, float coarse operators), which halves its memory traffic; CG around
// it stays in double, so the solution converges to the same tolerance and the cycle is symmetric
// to float rounding (about 1e-7 relative), which CG tolerates. A singular K (the periodic cell
// problem, constants in its null space) keeps the cycle in double: with a float cycle the 256^3
// cell's CG did not converge (neither with a floor under the coarsest shift nor with coarsest
// solves projected off the constants; the cause was not isolated), while columns take the double
// cycle's iterations with it (15 at 100^3, 21 at 256^3, 18 on the paper's column). The general operator's cycle is in double too.
// Rows and coarse unknowns are split statically over threads, every sum has a fixed order:
// the thread count cannot change a result.
//
//   AggregationMultigrid mg(op);       // op: LatticeOperator or GeneralOperator
//   mg.setShift(0.0, 1.0);             // precondition K (steady); (a, dt) for a M + dt K
//   mg.apply(r, z);                    // z = B r, one cycle
#include <cstddef>
#include <memory>

#include <Eigen/Core>

#include "discretisation/operator.hpp"

namespace poresph::detail {

class GeneralOperator;
class LatticeOperator;

enum class MultigridPrecision {
  Automatic,  ///< float on a nonsingular lattice operator, double otherwise (above)
  Double,
  Single,     ///< lattice operators only
};

/// A Chebyshev smoothing (each pre- and post-smoothing of a level): its degree and the interval
/// [lmax / ratio, lmax] it damps.
struct Smoothing {
  int degree = 2;
  double ratio = 2.5;
};

struct MultigridSettings {
  Smoothing fine{2, 2.5};      ///< the fine level's
  Smoothing level1{1, 4.0};    ///< level 1's (degree 1: Jacobi damped by 1 / theta = 0.8)
  Smoothing coarse{3, 2.5};    ///< the levels below level 1
  std::size_t coarsest = 2000; ///< solve directly at or below this many unknowns
  /// Coarse correction scales (< 2 keeps the cycle positive definite): for K alone (steady; the
  /// tensor's K, whose shift of 1e-12 only regularises it) and for a M + s K with a mass term
  /// above 1e-6 of the diagonal (implicit steps), whose coarse operators are less stiff than the
  /// fine one's for smooth errors (P^T M P is exact on them), so they take less.
  double overcorrect = 1.7;
  double shifted_overcorrect = 1.5;
  int cycles = 2;              ///< coarse-level cycles per visit (1 = V, 2 = W)
  MultigridPrecision precision = MultigridPrecision::Automatic;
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
  /// z = B r: one cycle (z's old content is ignored).
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& z);
  /// The same, run by every member of a team (common/team.hpp) after setShift; returns after a sync.
  void apply(const Member& m, const Eigen::VectorXd& r, Eigen::VectorXd& z);

  /// Levels including the fine one, and the unknowns of each.
  std::size_t levels() const;
  std::size_t unknowns(std::size_t level) const;
  /// Whether the cycle runs in float (MultigridPrecision).
  bool single() const;

  class Hierarchy;  // the levels and the cycle in one precision (multigrid.cpp)

 private:
  std::unique_ptr<Hierarchy> h_;
};

}  // namespace poresph::detail

namespace poresph::detail {
/// The multigrid as the Preconditioner of an operator (what Operator::preconditioner() returns).
std::unique_ptr<Preconditioner> multigridPreconditioner(const LatticeOperator& op, MultigridSettings settings = {});
std::unique_ptr<Preconditioner> multigridPreconditioner(const GeneralOperator& op);
}  // namespace poresph::detail
