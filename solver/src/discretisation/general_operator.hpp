#pragma once
// The SPH diffusion operator of METHOD.md section 3 on an arbitrary particle set, as a sparse
// linear system over the dynamic particles:  dC/dt = A C + b.
//   A_ij = V_j K_ij F(r_ij)  (j dynamic),  A_ii = -sum_j V_j K_ij F(r_ij)  (all neighbours j),
//   b_i  = sum_{j held} V_j K_ij F(r_ij) C_j,  K_ij = 4 D_i D_j / (D_i + D_j),  F = -(1/r) dW/dr,
// where held particles (boundaries, or anything not dynamic) keep the value `held[j]`.
// diag(V) A is symmetric because V_i V_j K_ij F_ij is; the steady solve relies on that.
// Unknowns are numbered in cell-list order for memory locality.
// GeneralOperator is the Operator (operator.hpp) of any particle set built on it: K = -diag(V) A
// assembled, CG preconditioned by the aggregation multigrid (linear/multigrid.hpp).
#include <cstddef>
#include <vector>

#include "discretisation/neighbours.hpp"
#include "discretisation/operator.hpp"
#include "linear/shifted_product.hpp"  // RowMatrix
#include "poresph/particle_set.hpp"

namespace poresph::detail {

struct SphSystem {
  RowMatrix A;
  Eigen::VectorXd b;
  std::vector<std::size_t> particle;   ///< unknown -> particle index
  std::vector<long> unknown;           ///< particle -> unknown, -1 if held
  std::size_t interactions = 0;        ///< ordered interacting pairs (i dynamic, any j)
};

/// D_e [m^2/s] scales the relative diffusivities; h is the smoothing length.
SphSystem buildSphSystem(const ParticleSet& particles, const std::vector<bool>& dynamic,
                         const std::vector<double>& held, double D_e, double h, int threads);
/// The same with the set's cell list (cutoff 2h) already built.
SphSystem buildSphSystem(const ParticleSet& particles, const CellList& cells, const std::vector<bool>& dynamic,
                         const std::vector<double>& held, double D_e, double h, int threads);

/// The Operator of an arbitrary set (held particles at the steady values: 1 on inlets, 0 on the
/// rest). particles must outlive it.
class GeneralOperator final : public Operator {
 public:
  /// wrap: the periodic axes (neighbours.hpp's Wrap; none by default).
  GeneralOperator(const ParticleSet& particles, const std::vector<bool>& dynamic, double D_e, double h, int threads,
                  const Wrap& wrap = {});

  /// dC/dt = A C + b on the unknowns, A in the particles' own form (Heun's explicit step uses it);
  /// empty (0 x 0) for a set with sub-voxel apertures, on which Heun is refused.
  const RowMatrix& A() const { return sys_.A; }
  /// K = -diag(V) A assembled, and its diagonal (what the multigrid aggregates and smooths with).
  const RowMatrix& K() const { return K_; }
  const Eigen::VectorXd& diag() const { return kdiag_; }
  /// The set, and the particle of each unknown.
  const ParticleSet& particles() const { return *particles_; }
  const std::vector<std::size_t>& unknownParticles() const { return sys_.particle; }

  std::size_t size() const override { return std::size_t(K_.rows()); }
  int threads() const override { return threads_; }
  void apply(const Member& m, const Eigen::VectorXd& x, Eigen::VectorXd& y, double a, double s, double gamma,
             double delta, const Eigen::VectorXd* base = nullptr) const override;
  using Operator::apply;
  const Eigen::VectorXd* mass() const override { return &v_; }
  Eigen::VectorXd inletSource() const override { return f_; }
  Eigen::VectorXd heldSource(const std::vector<double>& held) const override;
  double outletFlow(const Eigen::VectorXd& x) const override;
  std::array<double, 3> pairFlux(const Eigen::VectorXd& x) const override;
  Eigen::VectorXd cellSource(int axis) const override;
  std::array<double, 3> cellFlux(const Eigen::VectorXd& chi, int axis) const override;
  Eigen::VectorXd scatter(const std::vector<double>& c) const override;
  void gather(const Eigen::VectorXd& x, std::vector<double>& c) const override;
  std::size_t interactions() const override { return sys_.interactions; }
  std::unique_ptr<Preconditioner> preconditioner() const override;
  int defaultMaxIterations() const override { return int(2 * size()); }  // Eigen's CG default

 private:
  const ParticleSet* particles_;
  const std::vector<bool>* dynamic_;
  double D_e_, h_;
  int threads_;
  /// Per unknown i: sum over its neighbours j of term(j, d_ij, w_ij), w the pair weight V_j K F.
  template <class Term>
  Eigen::VectorXd neighbourSums(Term&& term) const;
  /// sum over unknowns i (row r) and their neighbours j of weight(r, j, d_ij, V_i w_ij) d_ij.
  template <class Weight>
  std::array<double, 3> pairMoments(Weight&& weight) const;

  CellList cells_;
  SphSystem sys_;
  RowMatrix K_;            // -diag(V) A
  Eigen::VectorXd v_, f_, kdiag_;  // V, diag(V) b and diag(K) per unknown
};

}  // namespace poresph::detail
