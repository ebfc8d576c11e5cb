// AggregationMultigrid: aggregation (block pieces connected by the level's couplings), Galerkin
// coarse operators from the fine couplings, Chebyshev smoothing, the W-cycle.
#include "linear/multigrid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/SparseCholesky>
#include <gsl/gsl_rng.h>
#include <omp.h>

#include "common/parallel.hpp"
#include "common/team.hpp"
#include "discretisation/general_operator.hpp"
#include "discretisation/lattice_operator.hpp"
#include "linear/aggregation.hpp"
#include "linear/shifted_product.hpp"
#include "linear/sliced_matrix.hpp"

namespace poresph::detail {

namespace {

/// Block grid one level coarser (2 x 2 x 2 blocks; an axis of extent 1 stays 1).
std::array<long, 3> coarser(const std::array<long, 3>& g) { return {(g[0] + 1) / 2, (g[1] + 1) / 2, (g[2] + 1) / 2}; }

}  // namespace

namespace {

template <class Real>
using VectorOf = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

/// One coarse level, stored and computed in Real.
template <class Real>
struct Level {
  static constexpr bool kDouble = std::is_same_v<Real, double>;
  // Galerkin P^T K P: CSR in double; in float sliced ELLPACK (sliced_matrix.hpp), whose product
  // runs 8 rows a vector instead of one chain of dependent adds a row.
  std::conditional_t<kDouble, RowMatrix, SlicedMatrix> K;
  RowMatrix K_direct;                   // float levels: the coarsest one's K in double, for its direct solve
  VectorOf<Real> mass, kdiag, invD;     // P^T M P (diagonal), diag(K), 1 / diag(a mass + s K)
  std::vector<std::int64_t> start;      // per unknown, its range in child
  std::vector<int> child;               // children on the finer level, grouped by unknown
  std::vector<std::int64_t> key;        // block on this level's grid
  std::array<long, 3> grid{1, 1, 1};
  double lmax = 2.0;                    // upper end of the smoothing interval (Gershgorin)
  std::size_t grain = 1;                // stored entries per row: a product's work per row, for the split
  VectorOf<Real> x, b, r, d, e;
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> direct;  // coarsest level only
  std::size_t size() const { return std::size_t(mass.size()); }
  const RowMatrix& doubleK() const {
    if constexpr (kDouble)
      return K;
    else
      return K_direct;
  }

  /// y = gamma base + delta (a mass + s K) x, base = y when null; every team member its piece, then a sync.
  void apply(const Member& m, const VectorOf<Real>& x, VectorOf<Real>& y, double a, double s, double gamma,
             double delta, const VectorOf<Real>* base = nullptr) const {
    if constexpr (kDouble) {
      shiftedProduct(m, K, mass, x, y, a, s, gamma, delta, base, grain);
    } else {
      const auto [c0, c1] = m.range(0, K.slices(), SlicedMatrix::kLanes * grain);
      slicedProduct(K, mass.data(), x.data(), y.data(), base ? base->data() : y.data(), float(a), float(s),
                    float(gamma), float(delta), c0, c1);
      m.sync();
    }
  }
};

/// Chebyshev smoothing of A x = b on [lo, hi): x <- x + p(D^{-1} A) D^{-1} (b - A x), with p of
/// sm.degree the Chebyshev polynomial for [lmax / sm.ratio, lmax]; r and d are scratch, in x's precision;
/// b may be double where x is float (the fine level's right-hand side is CG's residual). With
/// `out`, the last update writes x + d there in double instead of into x (a float fine level's result).
/// A(in, out, gamma, delta, base) computes out = gamma base + delta A in (base = out when null).
/// Every team member runs it on its pieces (A syncs; so does each update).
template <class Vec, class BVec, class Apply, class InvD>
void chebyshev(const Member& m, Apply&& A, InvD&& invd, const BVec& b, Vec& x, Vec& r, Vec& d, bool zero_start,
               double lmax, const Smoothing& sm, std::size_t lo, std::size_t hi, double* out = nullptr) {
  using T = typename Vec::Scalar;
  const double lmin = lmax / sm.ratio, theta = 0.5 * (lmax + lmin), delta = 0.5 * (lmax - lmin);
  const double sigma = theta / delta;
  double rho = 1.0 / sigma;
  // From x = 0 the first residual is b itself: no sweep, no copy.
  if (!zero_start) A(x, r, 1.0, -1.0, &b);
  {
    // d = D^{-1} r / theta, x += d, with the branches outside the loops so that they vectorise.
    const T th = T(theta);
    const auto [i0, i1] = m.range(lo, hi);
    auto step = [&, i0 = i0, i1 = i1](auto zero, auto last) {
      for (std::size_t i = i0; i < i1; ++i) {
        T di, xi;
        if constexpr (decltype(zero)::value) {
          di = invd(i) * T(b[long(i)]) / th;
          xi = di;
        } else {
          di = invd(i) * r[long(i)] / th;
          xi = x[long(i)] + di;
        }
        d[long(i)] = di;
        if constexpr (decltype(last)::value)
          out[i] = double(xi);
        else
          x[long(i)] = xi;
      }
    };
    using Yes = std::true_type;
    using No = std::false_type;
    const bool last = sm.degree == 1 && out;
    if (zero_start)
      last ? step(Yes(), Yes()) : step(Yes(), No());
    else
      last ? step(No(), Yes()) : step(No(), No());
    m.sync();
  }
  for (int k = 1; k < sm.degree; ++k) {
    A(d, r, 1.0, -1.0, k == 1 && zero_start ? &b : nullptr);  // r -= A d
    const double rho_new = 1.0 / (2.0 * sigma - rho);
    const T c1 = T(rho_new * rho), c2 = T(2.0 * rho_new / delta);
    const auto [i0, i1] = m.range(lo, hi);
    if (k == sm.degree - 1 && out) {
      for (std::size_t i = i0; i < i1; ++i) out[i] = double(x[long(i)] + (c1 * d[long(i)] + c2 * invd(i) * r[long(i)]));
    } else {
      for (std::size_t i = i0; i < i1; ++i) {
        d[long(i)] = c1 * d[long(i)] + c2 * invd(i) * r[long(i)];
        x[long(i)] += d[long(i)];
      }
    }
    m.sync();
    rho = rho_new;
  }
}

/// lambda_max of D^{-1} A by 12 power iterations from a fixed pseudo-random start, times 1.1 and
/// at most 2 (the Gershgorin bound of a weakly diagonally dominant M-matrix), run by every
/// member of a team. x, y: scratch, in the cycle's precision (the sums in double).
template <class Vec, class Apply, class Diag, class Active>
double estimateLmax(const Member& m, Apply&& A, Diag&& diag, Active&& active, Vec& x, Vec& y, std::size_t lo,
                    std::size_t hi) {
  using T = typename Vec::Scalar;
  constexpr bool kDouble = std::is_same_v<T, double>;
  if (m.leader()) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 12345);
    x.setZero();
    for (std::size_t i = lo; i < hi; ++i)
      if (active(i)) x[long(i)] = T(gsl_rng_uniform(rng) - 0.5);
    gsl_rng_free(rng);
  }
  m.sync();
  double lambda = 0.0;
  const auto [i0, i1] = m.range(lo, hi);
  auto xDx = [&] { return m.sum(lo, hi, [&](std::size_t i) { return active(i) ? diag(i) * double(x[long(i)]) * double(x[long(i)]) : 0.0; }); };
  // In float each iterate is D-normalised (x^T D x = 1 after the first), and y <- D^{-1} y comes
  // with its D-norm in one pass; the double cycle keeps its three sums and its bits.
  double norm = kDouble ? 0.0 : xDx();
  for (int it = 0; it < 12; ++it) {
    A(m, x, y);  // y = K x (0 off the active entries)
    double yDy;
    if constexpr (kDouble) {
      const double xKx = m.dot(x.data(), y.data(), lo, hi);
      norm = xDx();
      lambda = xKx / norm;
      for (std::size_t i = i0; i < i1; ++i)
        if (active(i)) y[long(i)] /= diag(i);
      m.sync();
      yDy = m.sum(lo, hi, [&](std::size_t i) { return active(i) ? diag(i) * y[long(i)] * y[long(i)] : 0.0; });
    } else {
      const double xKx = m.sum(lo, hi, [&](std::size_t i) { return double(x[long(i)]) * double(y[long(i)]); });
      lambda = xKx / norm;
      // Each entry is written by the one member that sums it.
      yDy = m.sum(lo, hi, [&](std::size_t i) {
        if (!active(i)) return 0.0;
        const double yi = double(y[long(i)]) / diag(i);
        y[long(i)] = T(yi);
        return diag(i) * yi * yi;
      });
      norm = 1.0;
    }
    if (!(yDy > 0.0)) break;
    const double scale = 1.0 / std::sqrt(yDy);
    for (std::size_t i = i0; i < i1; ++i) x[long(i)] = T(scale * double(y[long(i)]));
    m.sync();
  }
  return std::min(2.0, 1.1 * lambda);
}

}  // namespace

class AggregationMultigrid::Hierarchy {
 public:
  virtual ~Hierarchy() = default;
  virtual void setShift(double a, double s) = 0;
  virtual bool shifted() const = 0;
  virtual void apply(const Member& m, const Eigen::VectorXd& r, Eigen::VectorXd& z) = 0;
  virtual std::size_t levels() const = 0;
  virtual std::size_t unknowns(std::size_t level) const = 0;
  virtual bool single() const = 0;
  virtual int threads() const = 0;
};

namespace {

/// The hierarchy and its cycle in precision Real (the fine level's sweeps included; CG's vectors
/// stay double).
template <class Real>
class HierarchyOf final : public AggregationMultigrid::Hierarchy {
 public:
  HierarchyOf(const LatticeOperator& op, const MultigridSettings& settings);
  HierarchyOf(const GeneralOperator& op, const MultigridSettings& settings);  // Real = double

  void setShift(double a, double s) override;
  bool shifted() const override { return a_ >= 0.0; }
  void apply(const Member& m, const Eigen::VectorXd& r, Eigen::VectorXd& z) override;
  std::size_t levels() const override { return coarse_.size() + 1; }
  std::size_t unknowns(std::size_t level) const override {
    return level == 0 ? op_.size() : coarse_[level - 1]->size();
  }
  bool single() const override { return !kDouble; }
  int threads() const override { return threads_; }

 private:
  static constexpr bool kDouble = std::is_same_v<Real, double>;
  using Vec = VectorOf<Real>;

  /// Level 1 from the fine level's aggregation `ag` on the block grid `grid` and its Galerkin
  /// operator K.
  void addFirstLevel(Aggregation&& ag, RowMatrix&& K, const std::array<long, 3>& grid);
  /// Level 1 of a lattice operator, from the couplings inside its 2 x 2 x 2 blocks.
  void buildFirstLevel(const LatticeOperator& op);
  /// The levels below level 1, the fine level's lmax and the levels' vectors.
  void coarsen();
  /// y = gamma base + delta (a M + s K) x on the fine level, in Real (base double or Real).
  template <class Base>
  void fineApply(const Member& m, const Vec& x, Vec& y, double gamma, double delta, const Base* base) const;
  /// lmax_estimate_ from estimateLmax on the fine level's K, in the cycle's precision; run by every member.
  void estimateFine(const Member& m);
  /// Fine-level smoothing of x against CG's residual b; with `out`, the result goes there in double.
  void smoothFine(const Member& m, const Eigen::VectorXd& b, Vec& x, bool zero_start, double* out);
  void smoothCoarse(const Member& m, Level<Real>& L, bool zero_start);
  /// Coarse level l >= 1: its x = one cycle on its b.
  void cycle(const Member& m, std::size_t l);
  /// The coarse correction of level l's iterate x from its residual res: restrict to level l + 1,
  /// cycle there (twice for a W-cycle), prolong.
  void correct(const Member& m, std::size_t l, const Vec& res, Vec& x);

  const Operator& op_;
  const LatticeOperator* lattice_ = nullptr;    // the lattice operator, for its float sweep
  MultigridSettings settings_;
  const Eigen::VectorXd& fine_diag_;            // diag(K), per unknown
  const Eigen::VectorXd* fine_mass_;            // diag(M), nullptr for M = I
  std::vector<std::unique_ptr<Level<Real>>> coarse_;  // levels 1, 2, ...
  bool estimated_ = false;                      // lmax_estimate_ made (coarsen(), or smoothFine on a shifted system)
  double lmax_estimate_ = 2.0;                  // estimateLmax on the fine level
  double a_ = -1.0, s_ = -1.0;
  double overcorrect_ = 1.0;                    // the coarse correction's scale for this shift (setShift)
  Eigen::VectorXf diag_f_;                      // float: fine_diag_ in float
  Vec x0_, r0_, d0_;                            // fine iterate (float only: in double the cycle works on z), scratch
  RowMatrix finer_;                             // while building: the last level's K in double
  int threads_ = 1;
};

template <class Real>
HierarchyOf<Real>::HierarchyOf(const LatticeOperator& op, const MultigridSettings& settings)
    : op_(op), lattice_(&op), settings_(settings), fine_diag_(op.diag()), fine_mass_(nullptr), threads_(op.threads()) {
  buildFirstLevel(op);  // its temporaries (sites, keys, the aggregation) are gone before the coarser levels
  coarsen();
}

template <class Real>
void HierarchyOf<Real>::buildFirstLevel(const LatticeOperator& op) {
  if (op.size() == 0) return;
  LatticeBlocks blocks = aggregateLatticeBlocks(op, threads_);
  RowMatrix K = latticeGalerkin(blocks, op, threads_);
  addFirstLevel(std::move(blocks.ag), std::move(K), blocks.grid);
}

template <class Real>
HierarchyOf<Real>::HierarchyOf(const GeneralOperator& op, const MultigridSettings& settings)
    : op_(op), settings_(settings), fine_diag_(op.diag()), fine_mass_(op.mass()), threads_(op.threads()) {
  static_assert(kDouble, "the general operator's cycle runs in double");
  // Unknowns in their lattice cell's 2 x 2 x 2 block (cells of dx from the column's corner).
  const ParticleSet& p = op.particles();
  const std::vector<std::size_t>& particle = op.unknownParticles();
  std::array<long, 3> grid1{1, 1, 1};
  for (int a = 0; a < p.dim; ++a)
    grid1[std::size_t(a)] = long(std::ceil((p.hi[std::size_t(a)] - p.lo[std::size_t(a)]) / p.dx)) / 2 + 1;
  std::vector<std::int64_t> fkey(particle.size());
  forRange(0, particle.size(), threads_, [&](std::size_t u0, std::size_t u1) {
    for (std::size_t u = u0; u < u1; ++u) {
      std::int64_t key = 0;
      for (int a = p.dim - 1; a >= 0; --a) {
        const double cell = std::floor((p.position[particle[u]][std::size_t(a)] - p.lo[std::size_t(a)]) / p.dx);
        key = key * grid1[std::size_t(a)] + std::clamp(long(cell) / 2, 0L, grid1[std::size_t(a)] - 1);
      }
      fkey[u] = key;
    }
  });
  const RowMatrix& K = op.K();
  const int* outer = K.outerIndexPtr();
  const int* inner = K.innerIndexPtr();
  const double* val = K.valuePtr();
  auto couple = [&](int u, auto&& fn) {
    for (int q = outer[u]; q < outer[u + 1]; ++q) fn(inner[q], val[q]);
  };
  if (particle.empty()) {
    coarsen();
    return;
  }
  Aggregation ag = aggregate(fkey, std::size_t(grid1[0] * grid1[1] * grid1[2]), couple, threads_);
  RowMatrix K1 = galerkin(ag, through(ag, couple), threads_);
  addFirstLevel(std::move(ag), std::move(K1), grid1);
  coarsen();
}

template <class Real>
void HierarchyOf<Real>::addFirstLevel(Aggregation&& ag, RowMatrix&& K, const std::array<long, 3>& grid1) {
  finer_.swap(K);  // Eigen 3.4 copies a sparse matrix on move-assignment
  auto L = std::make_unique<Level<Real>>();
  L->grid = grid1;
  L->key = std::move(ag.key);
  L->start = std::move(ag.start);
  L->child = std::move(ag.members);
  L->mass.resize(long(L->key.size()));
  for (std::size_t I = 0; I < L->key.size(); ++I) {
    double m = 0.0;
    for (std::int64_t q = L->start[I]; q < L->start[I + 1]; ++q) m += fine_mass_ ? (*fine_mass_)[long(L->child[std::size_t(q)])] : 1.0;
    L->mass[long(I)] = Real(m);
  }
  coarse_.push_back(std::move(L));
}

template <class Real>
void HierarchyOf<Real>::coarsen() {
  const Eigen::VectorXd& dg = fine_diag_;
  r0_.setZero(long(op_.size()));
  d0_.setZero(long(op_.size()));
  if constexpr (!kDouble) {
    diag_f_ = dg.cast<float>();
    x0_.setZero(long(op_.size()));
  }
  if (coarse_.empty()) return;
  // Each level's Galerkin operator is built in double from the finer level's double one (finer_);
  // a float hierarchy stores it in float once the next level is built from it, and keeps the
  // coarsest one's double copy for the direct solve.
  auto store = [&](Level<Real>& L, bool coarsest) {
    L.kdiag = finer_.diagonal().template cast<Real>();
    if constexpr (kDouble) {
      L.K.swap(finer_);
      L.grain = std::max<std::size_t>(1, std::size_t(L.K.nonZeros()) / std::max<std::size_t>(1, L.size()));
    } else {
      L.K = SlicedMatrix(finer_, threads_);
      L.grain = std::max<std::size_t>(1, L.K.stored() / std::max<std::size_t>(1, L.size()));
      if (coarsest) L.K_direct.swap(finer_);
    }
    RowMatrix().swap(finer_);
  };
  while (coarse_.back()->size() > settings_.coarsest && coarse_.size() < 40) {
    Level<Real>& F = *coarse_.back();
    const std::array<long, 3> g = coarser(F.grid);
    std::vector<std::int64_t> key(F.size());
    for (std::size_t u = 0; u < F.size(); ++u) {
      const std::int64_t k = F.key[u];
      const long x = long(k % F.grid[0]), y = long((k / F.grid[0]) % F.grid[1]), z = long(k / (F.grid[0] * F.grid[1]));
      key[u] = x / 2 + g[0] * (y / 2 + g[1] * (z / 2));
    }
    const int* outer = finer_.outerIndexPtr();
    const int* inner = finer_.innerIndexPtr();
    const double* val = finer_.valuePtr();
    auto couple = [&](int u, auto&& fn) {
      for (int p = outer[u]; p < outer[u + 1]; ++p) fn(inner[p], val[p]);
    };
    Aggregation ag = aggregate(key, std::size_t(g[0] * g[1] * g[2]), couple, threads_);
    if (double(ag.key.size()) > 0.9 * double(F.size())) break;  // no real coarsening left
    auto L = std::make_unique<Level<Real>>();
    RowMatrix K = galerkin(ag, through(ag, couple), threads_);
    store(F, false);
    finer_.swap(K);
    L->grid = g;
    L->key = std::move(ag.key);
    L->start = std::move(ag.start);
    L->child = std::move(ag.members);
    L->mass.setZero(long(L->key.size()));
    for (std::size_t I = 0; I < L->key.size(); ++I)
      for (std::int64_t q = L->start[I]; q < L->start[I + 1]; ++q) L->mass[long(I)] += F.mass[long(L->child[std::size_t(q)])];
    coarse_.push_back(std::move(L));
  }
  store(*coarse_.back(), true);
  // The fine level's smoothing interval for K itself: on the double cycle 12 power iterations
  // (estimateLmax); on the float cycle (steady columns) the Gershgorin bound 2, as on the coarse
  // levels. Power iterations found 1.40 (1.54 with the factor 1.1) on porous columns and 1.64
  // (1.80) on the paper's plates, and smoothing on [0.8, 2] instead took the same CG iterations
  // on the 100^3 and 256^3 bench columns (15, 21) and the paper's column (18), one more on a
  // 128^3 medium, at 6 % of the 100^3 run's time saved. The double cycle keeps its estimate: the
  // periodic cell problem took one CG iteration more per axis without it. Shifted systems (the
  // implicit steps) take the estimate in either precision (smoothFine): without it BDF2 on the
  // paper's column took 187 CG iterations instead of 171.
  if constexpr (kDouble) Team(threads_).run([&](const Member& m) { estimateFine(m); });
  // Coarse levels: the Gershgorin bound 2 itself (Galerkin products of this M-matrix stay weakly
  // diagonally dominant M-matrices); power iterations found 1.8 to 1.99 there, so estimating
  // would cost as much as the fine level's estimate and gain nothing.
  for (auto& L : coarse_) {
    const long n = long(L->size());
    L->x.setZero(n);
    L->b.setZero(n);
    L->r.setZero(n);
    L->d.setZero(n);
    L->e.setZero(n);
    L->invD.setZero(n);
  }
  r0_.setZero();
  d0_.setZero();
}

template <class Real>
void HierarchyOf<Real>::setShift(double a, double s) {
  if (a == a_ && s == s_) return;
  a_ = a;
  s_ = s;
  // A shift the mass term matters in (an implicit step), not one that only regularises a
  // singular K (the cell problem's, 1e-12 of the diagonal).
  const double mass = fine_mass_ ? fine_mass_->mean() : 1.0;
  overcorrect_ = a * mass > 1e-6 * s * fine_diag_.mean() ? settings_.shifted_overcorrect : settings_.overcorrect;
  for (auto& L : coarse_) {
    for (long i = 0; i < L->invD.size(); ++i) {
      const double D = a * double(L->mass[i]) + s * double(L->kdiag[i]);
      L->invD[i] = D > 0.0 ? Real(1.0 / D) : Real(0);
    }
  }
  if (coarse_.empty()) return;
  Level<Real>& C = *coarse_.back();
  Eigen::SparseMatrix<double> A = s * C.doubleK();
  for (long i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += a * double(C.mass[i]);
  C.direct = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(A);
  if (C.direct->info() != Eigen::Success)
    throw std::runtime_error("multigrid: the coarsest system (" + std::to_string(C.size()) + " unknowns) is not positive definite");
}

template <class Real>
template <class Base>
void HierarchyOf<Real>::fineApply(const Member& m, const Vec& x, Vec& y, double gamma, double delta,
                                  const Base* base) const {
  if constexpr (kDouble)
    op_.apply(m, x, y, a_, s_, gamma, delta, base);
  else if (base)
    lattice_->applyFloat(m, diag_f_.data(), x.data(), y.data(), a_, s_, gamma, delta, base->data());
  else
    lattice_->applyFloat(m, diag_f_.data(), x.data(), y.data(), a_, s_, gamma, delta, static_cast<const float*>(nullptr));
}

template <class Real>
void HierarchyOf<Real>::estimateFine(const Member& m) {
  const double lmax = estimateLmax(
      m,
      [&](const Member& mm, const Vec& in, Vec& y) {
        if constexpr (kDouble)
          op_.apply(mm, in, y, 0.0, 1.0, 0.0, 1.0);
        else
          lattice_->applyFloat(mm, diag_f_.data(), in.data(), y.data(), 0.0, 1.0, 0.0, 1.0);
      },
      [&](std::size_t i) { return fine_diag_[long(i)]; }, [&](std::size_t i) { return fine_diag_[long(i)] > 0.0; },
      r0_, d0_, 0, op_.size());
  if (m.leader()) {
    lmax_estimate_ = lmax;
    estimated_ = true;
  }
  m.sync();
}

template <class Real>
void HierarchyOf<Real>::smoothFine(const Member& m, const Eigen::VectorXd& b, Vec& x, bool zero_start, double* out) {
  const double a = a_, s = s_;
  if (a > 0.0 && !estimated_) estimateFine(m);  // the float cycle's first shifted system (coarsen())
  const double lmax = a > 0.0 ? std::max(1.0, lmax_estimate_) : kDouble ? lmax_estimate_ : 2.0;
  auto apply = [&](const Vec& in, Vec& y, double g, double d, const Eigen::VectorXd* base) {
    fineApply(m, in, y, g, d, base);
  };
  auto smooth = [&](auto&& invd) {
    chebyshev(m, apply, invd, b, x, r0_, d0_, zero_start, lmax, settings_.fine, 0, op_.size(), out);
  };
  // 1 / diag(a M + s K), 0 where it vanishes (M = I: the lattice's loop without a load).
  if constexpr (kDouble) {
    const double* dg = fine_diag_.data();
    if (const double* mass = fine_mass_ ? fine_mass_->data() : nullptr)
      smooth([&](std::size_t i) {
        const double D = a * mass[i] + s * dg[i];
        return D > 0.0 ? 1.0 / D : 0.0;
      });
    else
      smooth([&](std::size_t i) {
        const double D = a + s * dg[i];
        return D > 0.0 ? 1.0 / D : 0.0;
      });
  } else {
    const float* dg = diag_f_.data();
    const float af = float(a), sf = float(s);
    smooth([&](std::size_t i) {
      const float D = af + sf * dg[i];
      return D > 0.0f ? 1.0f / D : 0.0f;
    });
  }
}

template <class Real>
void HierarchyOf<Real>::smoothCoarse(const Member& m, Level<Real>& L, bool zero_start) {
  chebyshev(m,
            [&](const Vec& in, Vec& y, double g, double d, const Vec* base) { L.apply(m, in, y, a_, s_, g, d, base); },
            [&](std::size_t i) { return L.invD[long(i)]; }, L.b, L.x, L.r, L.d, zero_start, L.lmax,
            &L == coarse_.front().get() ? settings_.level1 : settings_.coarse, 0, L.size());
}

template <class Real>
void HierarchyOf<Real>::apply(const Member& m, const Eigen::VectorXd& r, Eigen::VectorXd& z) {
  if (m.leader()) {
    if (z.size() != r.size() || coarse_.empty()) z.setZero(r.size());
  }
  m.sync();
  if (coarse_.empty()) return;
  // The fine level: smooth from 0, the residual, the coarse correction, smooth again. In double the
  // iterate is z itself; in float it is x0_, and the last smoothing writes z.
  Vec* x;
  if constexpr (kDouble)
    x = &z;
  else
    x = &x0_;
  smoothFine(m, r, *x, true, nullptr);
  fineApply(m, *x, r0_, 1.0, -1.0, &r);
  correct(m, 0, r0_, *x);
  smoothFine(m, r, *x, false, kDouble ? nullptr : z.data());
}

template <class Real>
void HierarchyOf<Real>::cycle(const Member& m, std::size_t l) {
  // Every team member runs the same cycle on its pieces; each phase ends with a sync.
  Level<Real>& L = *coarse_[l - 1];
  if (m.size() > 1 && threadsFor(L.size() * L.grain, m.size()) == 1) {
    // Too small to split: the leader runs this level and those below it alone, and the others
    // wait once instead of at every phase.
    if (m.leader()) cycle(Member::solo(), l);
    m.sync();
    return;
  }
  if (l == coarse_.size()) {
    if (m.leader()) {
      if constexpr (kDouble)
        L.x = L.direct->solve(L.b);
      else
        L.x = L.direct->solve(L.b.template cast<double>()).template cast<float>();
    }
    m.sync();
    return;
  }
  smoothCoarse(m, L, true);
  L.apply(m, L.x, L.r, a_, s_, 1.0, -1.0, &L.b);
  correct(m, l, L.r, L.x);
  smoothCoarse(m, L, false);
}

template <class Real>
void HierarchyOf<Real>::correct(const Member& m, std::size_t l, const Vec& res, Vec& x) {
  Level<Real>& C = *coarse_[l];
  const auto [i0, i1] = m.range(0, C.size());
  // Restricted by summing over each coarse unknown's children.
  for (std::size_t I = i0; I < i1; ++I) {
    Real sum = 0;
    for (std::int64_t q = C.start[I]; q < C.start[I + 1]; ++q) sum += res[long(C.child[std::size_t(q)])];
    C.b[long(I)] = sum;
  }
  m.sync();
  cycle(m, l + 1);
  if (settings_.cycles > 1 && l + 1 < coarse_.size()) {
    // Second coarse cycle on the coarse residual: x_c += B (b_c - A_c x_c), still symmetric.
    for (std::size_t I = i0; I < i1; ++I) C.e[long(I)] = C.x[long(I)];
    C.apply(m, C.x, C.b, a_, s_, 1.0, -1.0);  // syncs: C.e is complete too
    cycle(m, l + 1);
    for (std::size_t I = i0; I < i1; ++I) C.x[long(I)] += C.e[long(I)];
    m.sync();
  }
  const Real w = Real(overcorrect_);
  for (std::size_t I = i0; I < i1; ++I)
    for (std::int64_t q = C.start[I]; q < C.start[I + 1]; ++q) x[long(C.child[std::size_t(q)])] += w * C.x[long(I)];
  m.sync();
}

}  // namespace

AggregationMultigrid::AggregationMultigrid(const LatticeOperator& op, MultigridSettings settings) {
  const bool single = settings.precision == MultigridPrecision::Single ||
                      (settings.precision == MultigridPrecision::Automatic && op.anchored());
  if (single)
    h_ = std::make_unique<HierarchyOf<float>>(op, settings);
  else
    h_ = std::make_unique<HierarchyOf<double>>(op, settings);
}

AggregationMultigrid::AggregationMultigrid(const GeneralOperator& op, MultigridSettings settings) {
  if (settings.precision == MultigridPrecision::Single)
    throw std::invalid_argument("multigrid: the general operator's cycle runs in double only");
  h_ = std::make_unique<HierarchyOf<double>>(op, settings);
}

AggregationMultigrid::~AggregationMultigrid() = default;

std::size_t AggregationMultigrid::levels() const { return h_->levels(); }
std::size_t AggregationMultigrid::unknowns(std::size_t level) const { return h_->unknowns(level); }
bool AggregationMultigrid::single() const { return h_->single(); }
void AggregationMultigrid::setShift(double a, double s) { h_->setShift(a, s); }

void AggregationMultigrid::apply(const Eigen::VectorXd& r, Eigen::VectorXd& z) {
  if (!h_->shifted()) throw std::logic_error("AggregationMultigrid::apply before setShift");
  Team(h_->threads()).run([&](const Member& m) { h_->apply(m, r, z); });
}

void AggregationMultigrid::apply(const Member& m, const Eigen::VectorXd& r, Eigen::VectorXd& z) { h_->apply(m, r, z); }

namespace {
class MultigridPreconditioner final : public Preconditioner {
 public:
  template <class Op>
  MultigridPreconditioner(const Op& op, MultigridSettings settings) : mg_(op, settings) {}
  void setShift(double a, double s) override { mg_.setShift(a, s); }
  void apply(const Member& m, const Eigen::VectorXd& r, Eigen::VectorXd& z) override { mg_.apply(m, r, z); }

 private:
  AggregationMultigrid mg_;
};
}  // namespace

std::unique_ptr<Preconditioner> multigridPreconditioner(const LatticeOperator& op, MultigridSettings settings) {
  return std::make_unique<MultigridPreconditioner>(op, settings);
}

std::unique_ptr<Preconditioner> multigridPreconditioner(const GeneralOperator& op) {
  return std::make_unique<MultigridPreconditioner>(op, MultigridSettings{});
}

}  // namespace poresph::detail
