#pragma once
// The SPH diffusion operator of a uniform lattice set (lattice_detect.hpp), matrix-free. Its
// vectors hold the unknowns only (the dynamic sites, numbered in the box's site order), not the
// padded box: a porous medium's solid and closed sites cost no vector memory. With V and D
// uniform, diag(V) is a multiple of the identity, so the symmetric form of dC/dt = A C + b is K = -A:
//   (K x)_i = diag_i x_i - sum_{j dynamic} w_c(ij) x_j   on the unknowns i,
// diag_i = sum of w over every particle around i (dynamic or held), b_i = sum over held j of w C_j.
// The implicit and steady systems are  (a I + s K) x = rhs;  apply() computes
//   y = gamma base + delta (a I + s K) x   (base = y, or b for a residual)
// with one 27-point (3-D) or 9-point (2-D) sweep: each thread expands the rows of x it reads into
// a ring of dense rows (zeros on the sites that are not unknowns), sums each row's neighbours in
// a vectorised loop, and writes its unknowns back. Rows are split statically over the threads,
// and each unknown's arithmetic is fixed, so the thread count cannot change a result.
//
// The held particles keep the steady problem's values: C = 1 on inlet particles, 0 on the rest.
// Across a wrapped or mirrored face (LatticeGrid::image) the sweep reads the padding's zeros; those couplings
// are kept in a short list per row and added after the row's sweep, so a box without wrapped axes
// runs the sweep alone.
//
// Built from a particle set (its sites from the grid, its unknowns from `dynamic`) or from the
// sites alone (what each box site holds; solveSteadyFromLatticeFile, which has no particle set):
// the same operator either way.
//
//   LatticeOperator op(particles, grid, dynamic, threads);
//   Eigen::VectorXd x = Eigen::VectorXd::Zero(op.size()), y = x;
//   op.apply(x, y, 0.0, 1.0, 0.0, 1.0);   // y = K x
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "discretisation/lattice_detect.hpp"
#include "discretisation/operator.hpp"
#include "poresph/particle_set.hpp"

namespace poresph::detail {

class LatticeOperator final : public Operator {
 public:
  /// What a box site holds: nothing (0), or a particle (kParticle), an inlet one (kInlet), either
  /// with kUnknown when it is an unknown (else it is held: at 1 on an inlet site, at 0 elsewhere).
  static constexpr std::uint8_t kParticle = 1, kInlet = 2, kUnknown = 4;

  /// dynamic: per particle, the unknowns. particles, grid and dynamic must outlive the operator.
  LatticeOperator(const ParticleSet& particles, const LatticeGrid& grid, const std::vector<bool>& dynamic,
                  int threads);
  /// From the sites alone: `state` per box site of `grid` (above), `outlet` the box sites of the
  /// outlet particles in ascending order, dx the lattice spacing. grid must outlive the operator
  /// (its particle-to-site list may be empty). Without a particle set, heldSource, scatter and
  /// gather (which speak of particles) throw std::logic_error.
  LatticeOperator(const LatticeGrid& grid, std::vector<std::uint8_t> state, std::vector<std::int64_t> outlet,
                  double dx, int threads);

  /// y = gamma base + delta (a I + s K) x, base = y when null (y must not alias x); gamma = 0
  /// ignores base. With base = b, gamma = 1, delta = -1: the residual in one sweep.
  void apply(const Member& m, const Eigen::VectorXd& x, Eigen::VectorXd& y, double a, double s, double gamma,
             double delta, const Eigen::VectorXd* base = nullptr) const override;
  using Operator::apply;
  /// The same sweep in float, on a float copy `diag` of diag() (the multigrid's fine smoother):
  /// y = gamma base + delta (a I + s K) x, base = y when null.
  void applyFloat(const Member& m, const float* diag, const float* x, float* y, double a, double s, double gamma,
                  double delta, const float* base = nullptr) const;
  /// The same with a double base (a residual against a double right-hand side).
  void applyFloat(const Member& m, const float* diag, const float* x, float* y, double a, double s, double gamma,
                  double delta, const double* base) const;
  const Eigen::VectorXd* mass() const override { return nullptr; }  // M = I: the system is divided by V
  Eigen::VectorXd inletSource() const override;
  Eigen::VectorXd heldSource(const std::vector<double>& held) const override;
  double outletFlow(const Eigen::VectorXd& x) const override;
  std::array<double, 3> pairFlux(const Eigen::VectorXd& x) const override;
  Eigen::VectorXd cellSource(int axis) const override;
  std::array<double, 3> cellFlux(const Eigen::VectorXd& chi, int axis) const override;
  Eigen::VectorXd scatter(const std::vector<double>& c) const override;
  void gather(const Eigen::VectorXd& x, std::vector<double>& c) const override;
  std::unique_ptr<Preconditioner> preconditioner() const override;
  int defaultMaxIterations() const override { return 1000; }
  std::size_t size() const override { return std::size_t(diag_.size()); }

  /// Sites of the padded box.
  std::size_t sites() const { return std::size_t(dims_[0] * dims_[1] * dims_[2]); }
  const std::array<long, 3>& dims() const { return dims_; }
  /// diag_i, per unknown.
  const Eigen::VectorXd& diag() const { return diag_; }
  /// Per box site, its unknown; -1 on a site that is not one.
  const std::vector<std::int32_t>& unknownAt() const { return unknown_; }
  /// Per unknown, its box site.
  std::vector<std::int64_t> unknownSites() const;
  /// Whether some dynamic site couples to a held particle. Not so in the periodic cell problem
  /// (every particle an unknown), whose K is singular; a column's K, with its closed pores left
  /// out, is nonsingular.
  bool anchored() const { return anchored_; }
  /// Ordered interacting pairs (i dynamic, j any particle), as the general operator counts them.
  std::size_t interactions() const override { return interactions_; }
  int threads() const override { return threads_; }
  /// Box-site offsets of the interacting neighbours and their weights w (nonzero classes only).
  const std::vector<std::pair<long, double>>& neighbours() const { return nbr_; }
  /// The lattice offset of each entry of neighbours().
  const std::vector<std::array<int, 3>>& neighbourOffsets() const { return nbr_d_; }
  /// Whether any coupling crosses a wrapped or mirrored face (forEachImageCoupling finds some).
  bool imageCouplings() const { return !images_.empty(); }
  /// Calls fn(J, w) for each coupling of the unknown on box site s to an unknown J across a
  /// wrapped or mirrored face (J = s's own unknown for its mirror image): those neighbours() does
  /// not reach.
  template <class Fn>
  void forEachImageCoupling(long s, Fn&& fn) const {
    const std::size_t row = std::size_t(s / dims_[0]);
    for (std::size_t p = image_start_[row]; p < image_start_[row + 1]; ++p)
      if (images_[p].site == s) fn(images_[p].image, images_[p].w);
  }
  /// Calls fn(J, d, w) for each off-diagonal entry -w of the row of K of the unknown on box site
  /// s: the unknown J its lattice neighbour at offset d stands for (that site's, or its image's
  /// across a wrapped or mirrored face). With diag() the whole row: what an assembled copy of the
  /// operator (petsc/) is built from.
  template <class Fn>
  void forEachCoupling(long s, Fn&& fn) const {
    const bool face = grid_->imagesAny() && grid_->onImageFace(s);
    for (std::size_t k = 0; k < nbr_.size(); ++k) {
      const long raw = s + nbr_[k].first;
      if (const std::int32_t J = unknown_[std::size_t(face ? grid_->image(raw) : raw)]; J >= 0)
        fn(J, nbr_d_[k], nbr_[k].second);
    }
  }
  const LatticeGrid& grid() const { return *grid_; }

 private:
  /// sum over the unknowns u (on site s) and their neighbour sites j (offset k) of
  /// weight(u, j, k) w_k d_k V: the lattice form of the general operator's pair moments.
  template <class Weight>
  std::array<double, 3> pairMoments(Weight&& weight) const;
  /// pairFlux where no face wraps, from a window of three planes of neighbour values (below).
  std::array<double, 3> pairFluxByPlanes(const Eigen::VectorXd& x) const;
  /// Per neighbour k, w_k d_k dx: what multiplies each pair term of pairMoments.
  std::vector<std::array<double, 3>> pairWeights() const;
  /// The planes' moment sums added in plane order, times the site volume.
  std::array<double, 3> planeTotal(const std::vector<std::array<double, 3>>& part) const;
  /// Box site s holds a held particle at 1 (an inlet one not an unknown).
  bool heldAtOne(long s) const { return state_[std::size_t(s)] == kInlet; }
  /// Box site s holds a held particle (at 0 unless heldAtOne).
  bool held(long s) const {
    const std::uint8_t t = state_[std::size_t(s)];
    return t != 0 && !(t & kUnknown);
  }
  /// The particle set's per-particle view: throws std::logic_error when built from the sites alone.
  void requireParticles(const char* what) const;
  /// b_s = sum over the held neighbours j of site s of w held(j); held(j) is NaN where no particle
  /// sits. Only the unknowns with a held neighbour (held_near_) can have b_s != 0.
  template <class Held>
  Eigen::VectorXd sourceFrom(Held&& held) const;
  /// Calls fn(r, u0, u1) for each row r = y + ny z of the box holding unknowns, [u0, u1) its
  /// unknowns, on `threads` threads.
  template <class Fn>
  void forEachRow(int threads, Fn&& fn) const;
  /// apply() on raw arrays: T the state, diagonal and arithmetic, B the base's type (never null).
  template <class T, class B>
  void sweep(const Member& m, const T* diag, const T* x, T* y, double a, double s, double gamma, double delta,
             const B* base) const;

  const ParticleSet* particles_ = nullptr;   // null when built from the sites alone
  const LatticeGrid* grid_;
  const std::vector<bool>* dynamic_ = nullptr;
  double dx_;
  std::array<long, 3> dims_;
  std::array<double, 3> w_;
  std::vector<std::pair<long, double>> nbr_;
  std::vector<std::array<int, 3>> nbr_d_;  // the lattice offset of each entry of nbr_
  Eigen::VectorXd diag_;                   // per unknown
  std::vector<std::uint8_t> state_;        // per box site: what it holds (kParticle, kInlet, kUnknown)
  std::vector<std::int32_t> unknown_;      // per box site: its unknown, or -1
  std::vector<std::int64_t> outlet_;       // the outlet particles' box sites, ascending
  std::vector<std::int64_t> row_start_;    // per row (y, z): its first unknown; size rows + 1
  std::vector<std::int32_t> xpos_;         // per unknown: its x on the row
  std::vector<std::int64_t> held_near_;    // the sites of the unknowns with a held neighbour (sources), in order
  struct ImageCoupling {
    long site;             // the box site of an unknown on a wrapped or mirrored face
    std::int32_t u, image;  // its unknown, and the unknown it couples to across the face
    double w;
  };
  std::vector<ImageCoupling> images_;     // by row
  std::vector<std::size_t> image_start_;  // per row, into images_; size rows + 1
  std::size_t interactions_ = 0;
  bool anchored_ = false;
  int threads_ = 1;
};

}  // namespace poresph::detail
