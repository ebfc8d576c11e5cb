#pragma once
// The SPH diffusion operator of a uniform lattice set (lattice_detect.hpp), matrix-free, on dense
// vectors over the padded box of sites. With V and D uniform, diag(V) is a multiple of the
// identity, so the symmetric form of dC/dt = A C + b is simply  K = -A:
//   (K x)_i = diag_i x_i - sum_{j dynamic} w_c(ij) x_j   on dynamic sites i, 0 elsewhere,
// diag_i = sum of w over every particle around i (dynamic or held), b_i = sum over held j of w C_j.
// The implicit and steady systems are  (a I + s K) x = rhs;  apply() computes
//   y = gamma base + delta (a I + s K) x   (base = y, or b for a residual)
// with one 27-point (3-D) or 9-point (2-D) sweep, vectorised, rows split statically over the
// threads (each site's arithmetic is fixed, so the thread count cannot change a result).
// Dense vectors hold 0 on every site that is not dynamic; every operation here keeps it so.
//
//   LatticeOperator op(grid, dynamic, held, threads);
//   Eigen::VectorXd x = Eigen::VectorXd::Zero(op.sites()), y = x;
//   op.apply(x, y, 0.0, 1.0, 0.0, 1.0);   // y = K x
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lattice_detect.hpp"

namespace poresph::detail {

class LatticeOperator {
 public:
  /// dynamic / held: per particle (held[i] is C of particle i when it is not dynamic).
  LatticeOperator(const LatticeGrid& grid, const std::vector<bool>& dynamic, const std::vector<double>& held,
                  int threads);

  /// y = gamma base + delta (a I + s K) x on dynamic sites, base = y when null (y must not alias
  /// x); gamma = 0 ignores base. With base = b, gamma = 1, delta = -1: the residual in one sweep.
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y, double a, double s, double gamma, double delta,
             const Eigen::VectorXd* base = nullptr) const;

  std::size_t sites() const { return std::size_t(dims_[0] * dims_[1] * dims_[2]); }
  const std::array<long, 3>& dims() const { return dims_; }
  /// diag_i on dynamic sites, -1 elsewhere (the mask).
  const Eigen::VectorXd& diag() const { return diag_; }
  /// Held-neighbour source b (0 off dynamic sites): the steady right-hand side, the implicit f.
  const Eigen::VectorXd& source() const { return b_; }
  std::size_t dynamicCount() const { return dynamic_count_; }
  /// Ordered interacting pairs (i dynamic, j any particle), as the general operator counts them.
  std::size_t interactions() const { return interactions_; }
  int threads() const { return threads_; }
  /// Dense-index offsets of the interacting neighbours and their weights w (nonzero classes only).
  const std::vector<std::pair<long, double>>& neighbours() const { return nbr_; }
  /// Dense index range [begin, end) holding every dynamic site.
  std::size_t begin() const { return begin_; }
  std::size_t end() const { return end_; }

 private:
  std::array<long, 3> dims_;
  std::array<double, 3> w_;
  std::vector<std::pair<long, double>> nbr_;
  Eigen::VectorXd diag_, b_;
  std::vector<std::int32_t> xb_, xe_;  // per row (y, z): x range of dynamic sites (empty if xe = 0)
  std::size_t dynamic_count_ = 0, interactions_ = 0, begin_ = 0, end_ = 0;
  int threads_ = 1;
};

/// Fixed-chunk dot product over [begin, end): chunk sums in any thread, added in chunk order,
/// so the result does not depend on the thread count.
double chunkedDot(const double* a, const double* b, std::size_t begin, std::size_t end, int threads);

}  // namespace poresph::detail
