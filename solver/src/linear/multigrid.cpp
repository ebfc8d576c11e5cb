// AggregationMultigrid: aggregation (block pieces connected by the level's couplings), Galerkin
// coarse operators from the fine couplings, Chebyshev smoothing, the W-cycle.
#include "linear/multigrid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/SparseCholesky>
#include <gsl/gsl_rng.h>
#include <omp.h>

#include "common/parallel.hpp"
#include "discretisation/general_operator.hpp"
#include "discretisation/lattice_operator.hpp"
#include "common/team.hpp"
#include "linear/shifted_product.hpp"

namespace poresph::detail {

namespace {

struct Aggregation {
  std::vector<int> agg;             // fine unknown -> coarse unknown
  std::vector<std::int64_t> start;  // coarse unknown -> its range in members
  std::vector<int> members;         // fine unknowns grouped by coarse unknown, ascending within each
  std::vector<std::int64_t> key;    // coarse unknown -> its block on the coarse grid
};

/// Fine unknowns grouped by block (fkey), each block split into the pieces its couplings connect.
/// couple(u, fn) calls fn(j, value) for the entries of row u (the diagonal included).
template <class Couple>
Aggregation aggregate(const std::vector<std::int64_t>& fkey, std::size_t nblocks, Couple&& couple, int threads) {
  const std::size_t nf = fkey.size();
  std::vector<std::int64_t> bstart(nblocks + 1, 0);
  for (std::int64_t k : fkey) ++bstart[std::size_t(k) + 1];
  std::partial_sum(bstart.begin(), bstart.end(), bstart.begin());
  Aggregation ag;
  ag.members.resize(nf);
  {
    std::vector<std::int64_t> fill(bstart.begin(), bstart.end() - 1);
    for (std::size_t u = 0; u < nf; ++u) ag.members[std::size_t(fill[std::size_t(fkey[u])]++)] = int(u);
  }
  std::vector<int> label(nf), ncomp(nblocks, 0);
#pragma omp parallel num_threads(threadsFor(nf, threads))
  {
    std::vector<int> parent, first;
#pragma omp for schedule(dynamic, 4096)
    for (long B = 0; B < long(nblocks); ++B) {
      const std::int64_t b0 = bstart[std::size_t(B)], b1 = bstart[std::size_t(B) + 1];
      const int k = int(b1 - b0);
      if (k == 0) continue;
      const int* m = ag.members.data() + b0;
      parent.resize(std::size_t(k));
      std::iota(parent.begin(), parent.end(), 0);
      auto find = [&](int a) {
        while (parent[std::size_t(a)] != a) a = parent[std::size_t(a)] = parent[std::size_t(parent[std::size_t(a)])];
        return a;
      };
      for (int a = 0; a < k; ++a)
        couple(m[a], [&](int j, double v) {
          if (j == m[a] || v == 0.0 || fkey[std::size_t(j)] != B) return;
          const int b = int(std::lower_bound(m, m + k, j) - m);
          const int ra = find(a), rb = find(b);
          if (ra != rb) parent[std::size_t(std::max(ra, rb))] = std::min(ra, rb);
        });
      first.assign(std::size_t(k), -1);
      int count = 0;
      for (int a = 0; a < k; ++a) {
        const int r = find(a);
        if (first[std::size_t(r)] < 0) first[std::size_t(r)] = count++;
        label[std::size_t(b0 + a)] = first[std::size_t(r)];
      }
      ncomp[std::size_t(B)] = count;
    }
  }
  std::vector<std::int64_t> cbase(nblocks + 1, 0);
  for (std::size_t B = 0; B < nblocks; ++B) cbase[B + 1] = cbase[B] + ncomp[B];
  const std::size_t nc = std::size_t(cbase[nblocks]);
  ag.agg.resize(nf);
  ag.key.resize(nc);
  ag.start.resize(nc + 1);
  ag.start[nc] = std::int64_t(nf);
  // A block's coarse unknowns own exactly its fine unknowns: sort each block's members by piece.
#pragma omp parallel num_threads(threadsFor(nf, threads))
  {
    std::vector<int> sorted;
    std::vector<std::int64_t> at;
#pragma omp for schedule(dynamic, 4096)
    for (long B = 0; B < long(nblocks); ++B) {
      const std::int64_t b0 = bstart[std::size_t(B)], b1 = bstart[std::size_t(B) + 1], c0 = cbase[std::size_t(B)];
      const int pieces = ncomp[std::size_t(B)];
      if (pieces == 0) continue;
      at.assign(std::size_t(pieces) + 1, 0);
      for (std::int64_t q = b0; q < b1; ++q) ++at[std::size_t(label[std::size_t(q)]) + 1];
      std::partial_sum(at.begin(), at.end(), at.begin());
      for (int c = 0; c < pieces; ++c) {
        ag.key[std::size_t(c0 + c)] = B;
        ag.start[std::size_t(c0 + c)] = b0 + at[std::size_t(c)];
      }
      sorted.resize(std::size_t(b1 - b0));
      for (std::int64_t q = b0; q < b1; ++q) {
        const int c = label[std::size_t(q)], u = ag.members[std::size_t(q)];
        sorted[std::size_t(at[std::size_t(c)]++)] = u;
        ag.agg[std::size_t(u)] = int(c0 + c);
      }
      std::copy(sorted.begin(), sorted.end(), ag.members.begin() + b0);
    }
  }
  return ag;
}

/// P^T A P for the aggregation, A given by its rows (couple as in aggregate()).
template <class Couple>
RowMatrix galerkin(const Aggregation& ag, Couple&& couple, int threads) {
  const std::size_t nc = ag.key.size();
  const int nt = threadsFor(ag.members.size(), threads);
  std::vector<std::vector<int>> cols(static_cast<std::size_t>(nt));
  std::vector<std::vector<double>> vals(static_cast<std::size_t>(nt));
  std::vector<int> count(nc, 0);
#pragma omp parallel num_threads(nt)
  {
    const std::size_t id = std::size_t(omp_get_thread_num()), n = std::size_t(omp_get_num_threads());
    std::vector<int> pos(nc, -1);
    std::vector<std::pair<int, double>> row;
    for (std::size_t I = nc * id / n; I < nc * (id + 1) / n; ++I) {
      row.clear();
      for (std::int64_t q = ag.start[I]; q < ag.start[I + 1]; ++q)
        couple(ag.members[std::size_t(q)], [&](int j, double v) {
          const int J = ag.agg[std::size_t(j)];
          if (pos[std::size_t(J)] < 0) {
            pos[std::size_t(J)] = int(row.size());
            row.emplace_back(J, v);
          } else {
            row[std::size_t(pos[std::size_t(J)])].second += v;
          }
        });
      for (const auto& e : row) pos[std::size_t(e.first)] = -1;
      std::sort(row.begin(), row.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      for (const auto& [J, v] : row) {
        cols[id].push_back(J);
        vals[id].push_back(v);
      }
      count[I] = int(row.size());
    }
  }
  RowMatrix K(static_cast<long>(nc), static_cast<long>(nc));
  std::size_t nnz = 0;
  for (const auto& c : cols) nnz += c.size();
  K.resizeNonZeros(long(nnz));
  int* outer = K.outerIndexPtr();
  outer[0] = 0;
  for (std::size_t I = 0; I < nc; ++I) outer[I + 1] = outer[I] + count[I];
  std::size_t at = 0;
  for (std::size_t t = 0; t < cols.size(); ++t) {
    std::copy(cols[t].begin(), cols[t].end(), K.innerIndexPtr() + at);
    std::copy(vals[t].begin(), vals[t].end(), K.valuePtr() + at);
    at += cols[t].size();
  }
  return K;
}

/// Block grid one level coarser (2 x 2 x 2 blocks; an axis of extent 1 stays 1).
std::array<long, 3> coarser(const std::array<long, 3>& g) { return {(g[0] + 1) / 2, (g[1] + 1) / 2, (g[2] + 1) / 2}; }

}  // namespace

struct AggregationMultigrid::Level {
  RowMatrix K;                      // Galerkin P^T K P
  Eigen::VectorXd mass, kdiag, invD;  // P^T P (fine sites per unknown), diag(K), 1 / diag(a mass + s K)
  std::vector<std::int64_t> start, child;  // children on the finer level (level 1: dense fine sites)
  std::vector<std::int64_t> key;    // block on this level's grid
  std::array<long, 3> grid{1, 1, 1};
  double lmax = 2.0;               // upper end of the smoothing interval (Gershgorin)
  Eigen::VectorXd x, b, r, d, e;
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> direct;  // coarsest level only
  std::size_t size() const { return std::size_t(mass.size()); }

  /// y = gamma base + delta (a mass + s K) x, base = y when null; every team member its piece, then a sync.
  void apply(const Member& m, const Eigen::VectorXd& x, Eigen::VectorXd& y, double a, double s, double gamma,
             double delta, const Eigen::VectorXd* base = nullptr) const {
    shiftedProduct(m, K, mass, x, y, a, s, gamma, delta, base, 1);
  }
};

namespace {

/// Chebyshev smoothing of A x = b on [lo, hi): x <- x + p(D^{-1} A) D^{-1} (b - A x), with p of
/// `degree` the Chebyshev polynomial for [lmax / ratio, lmax]; r and d are scratch.
/// A(in, out, gamma, delta, base) computes out = gamma base + delta A in (base = out when null).
/// Every team member runs it on its pieces (A syncs; so does each update).
template <class Apply, class InvD>
void chebyshev(const Member& m, Apply&& A, InvD&& invd, const Eigen::VectorXd& b, Eigen::VectorXd& x,
               Eigen::VectorXd& r, Eigen::VectorXd& d, bool zero_start, double lmax, const MultigridSettings& ms,
               std::size_t lo, std::size_t hi) {
  const double lmin = lmax / ms.ratio, theta = 0.5 * (lmax + lmin), delta = 0.5 * (lmax - lmin);
  const double sigma = theta / delta;
  double rho = 1.0 / sigma;
  // From x = 0 the first residual is b itself: no sweep, no copy.
  if (!zero_start) A(x, r, 1.0, -1.0, &b);
  const Eigen::VectorXd& r0 = zero_start ? b : r;
  {
    const auto [i0, i1] = m.range(lo, hi);
    for (std::size_t i = i0; i < i1; ++i) {
      d[long(i)] = invd(i) * r0[long(i)] / theta;
      x[long(i)] = zero_start ? d[long(i)] : x[long(i)] + d[long(i)];
    }
    m.sync();
  }
  for (int k = 1; k < ms.degree; ++k) {
    A(d, r, 1.0, -1.0, k == 1 && zero_start ? &b : nullptr);  // r -= A d
    const double rho_new = 1.0 / (2.0 * sigma - rho), c1 = rho_new * rho, c2 = 2.0 * rho_new / delta;
    const auto [i0, i1] = m.range(lo, hi);
    for (std::size_t i = i0; i < i1; ++i) {
      d[long(i)] = c1 * d[long(i)] + c2 * invd(i) * r[long(i)];
      x[long(i)] += d[long(i)];
    }
    m.sync();
    rho = rho_new;
  }
}

/// lambda_max of D^{-1} A by 12 power iterations from a fixed pseudo-random start, times 1.1 and
/// at most 2 (the Gershgorin bound of a weakly diagonally dominant M-matrix). x, y: scratch.
template <class Apply, class Diag, class Active>
double estimateLmax(Apply&& A, Diag&& diag, Active&& active, Eigen::VectorXd& x, Eigen::VectorXd& y, std::size_t lo,
                    std::size_t hi, int threads) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 12345);
  x.setZero();
  for (std::size_t i = lo; i < hi; ++i)
    if (active(i)) x[long(i)] = gsl_rng_uniform(rng) - 0.5;
  gsl_rng_free(rng);
  double lambda = 0.0;
  Team(threads).run([&](const Member& m) {
    const auto [i0, i1] = m.range(lo, hi);
    for (int it = 0; it < 12; ++it) {
      A(m, x, y);  // y = K x (0 off the active entries)
      const double xKx = m.dot(x.data(), y.data(), lo, hi);
      const double xDx = m.sum(lo, hi, [&](std::size_t i) { return active(i) ? diag(i) * x[long(i)] * x[long(i)] : 0.0; });
      if (m.leader()) lambda = xKx / xDx;
      for (std::size_t i = i0; i < i1; ++i)
        if (active(i)) y[long(i)] /= diag(i);
      m.sync();
      const double yDy = m.sum(lo, hi, [&](std::size_t i) { return active(i) ? diag(i) * y[long(i)] * y[long(i)] : 0.0; });
      if (!(yDy > 0.0)) break;
      const double scale = 1.0 / std::sqrt(yDy);
      for (std::size_t i = i0; i < i1; ++i) x[long(i)] = scale * y[long(i)];
      m.sync();
    }
  });
  return std::min(2.0, 1.1 * lambda);
}

}  // namespace

AggregationMultigrid::AggregationMultigrid(const LatticeOperator& op, MultigridSettings settings)
    : op_(op), settings_(settings), fine_diag_(op.diag()), fine_mass_(nullptr), threads_(op.threads()) {
  const Eigen::VectorXd& dg = op.diag();
  const std::array<long, 3> dims = op.dims();
  const long nx = dims[0], ny = dims[1], nz = dims[2];
  // Fine level: dynamic sites, numbered in site order; their blocks on the level-1 grid.
  std::vector<std::int64_t> sites;
  sites.reserve(op.dynamicCount());
  for (std::size_t s = op.begin(); s < op.end(); ++s)
    if (dg[long(s)] >= 0.0) sites.push_back(std::int64_t(s));
  std::vector<int> unknown(op.sites(), -1);
  const std::array<long, 3> grid1{(nx - 1) / 2, (ny - 1) / 2, nz > 1 ? (nz - 1) / 2 : 1};
  std::vector<std::int64_t> fkey(sites.size());
  forRange(0, sites.size(), threads_, [&](std::size_t u0, std::size_t u1) {
    for (std::size_t u = u0; u < u1; ++u) {
      const long s = long(sites[u]), x = s % nx, y = (s / nx) % ny, z = s / (nx * ny);
      unknown[std::size_t(s)] = int(u);
      fkey[u] = (x - 1) / 2 + grid1[0] * ((y - 1) / 2 + grid1[1] * (nz > 1 ? (z - 1) / 2 : 0));
    }
  });
  const auto& nbr = op.neighbours();
  build(fkey, grid1, sites, [&](int u, auto&& fn) {
    const std::int64_t s = sites[std::size_t(u)];
    fn(u, dg[long(s)]);
    for (const auto& [off, w] : nbr) {
      const std::int64_t t = s + off;
      if (dg[long(t)] >= 0.0) fn(unknown[std::size_t(t)], -w);
    }
    op.forEachImageCoupling(long(s), [&](long j, double w) { fn(unknown[std::size_t(j)], -w); });
  });
}

AggregationMultigrid::AggregationMultigrid(const GeneralOperator& op, MultigridSettings settings)
    : op_(op), settings_(settings), fine_diag_(op.diag()), fine_mass_(op.mass()), threads_(op.threads()) {
  // Unknowns in their lattice cell's 2 x 2 x 2 block (cells of dx from the column's corner).
  const ParticleSet& p = op.particles();
  const std::vector<std::size_t>& particle = op.unknownParticles();
  std::array<long, 3> grid1{1, 1, 1};
  for (int a = 0; a < p.dim; ++a)
    grid1[std::size_t(a)] = long(std::ceil((p.hi[std::size_t(a)] - p.lo[std::size_t(a)]) / p.dx)) / 2 + 1;
  std::vector<std::int64_t> fkey(particle.size()), entry(particle.size());
  forRange(0, particle.size(), threads_, [&](std::size_t u0, std::size_t u1) {
    for (std::size_t u = u0; u < u1; ++u) {
      std::int64_t key = 0;
      for (int a = p.dim - 1; a >= 0; --a) {
        const double cell = std::floor((p.position[particle[u]][std::size_t(a)] - p.lo[std::size_t(a)]) / p.dx);
        key = key * grid1[std::size_t(a)] + std::clamp(long(cell) / 2, 0L, grid1[std::size_t(a)] - 1);
      }
      fkey[u] = key;
      entry[u] = std::int64_t(u);
    }
  });
  const RowMatrix& K = op.K();
  const int* outer = K.outerIndexPtr();
  const int* inner = K.innerIndexPtr();
  const double* val = K.valuePtr();
  build(fkey, grid1, entry, [&](int u, auto&& fn) {
    for (int q = outer[u]; q < outer[u + 1]; ++q) fn(inner[q], val[q]);
  });
}

template <class Couple>
void AggregationMultigrid::build(const std::vector<std::int64_t>& fkey, const std::array<long, 3>& grid1,
                                 const std::vector<std::int64_t>& entry, Couple&& couple0) {
  const Eigen::VectorXd& dg = fine_diag_;
  fine_unknowns_ = entry.size();
  r0_.setZero(long(op_.size()));
  d0_.setZero(long(op_.size()));
  if (entry.empty()) return;
  {
    Aggregation ag = aggregate(fkey, std::size_t(grid1[0] * grid1[1] * grid1[2]), couple0, threads_);
    auto L = std::make_unique<Level>();
    L->K = galerkin(ag, couple0, threads_);
    L->grid = grid1;
    L->key = std::move(ag.key);
    L->start = std::move(ag.start);
    L->child.resize(ag.members.size());
    forRange(0, ag.members.size(), threads_, [&](std::size_t q0, std::size_t q1) {
      for (std::size_t q = q0; q < q1; ++q) L->child[q] = entry[std::size_t(ag.members[q])];
    });
    L->mass.resize(long(L->key.size()));
    for (std::size_t I = 0; I < L->key.size(); ++I) {
      double m = 0.0;
      for (std::int64_t q = L->start[I]; q < L->start[I + 1]; ++q) m += fine_mass_ ? (*fine_mass_)[long(L->child[std::size_t(q)])] : 1.0;
      L->mass[long(I)] = m;
    }
    coarse_.push_back(std::move(L));
  }
  while (coarse_.back()->size() > settings_.coarsest && coarse_.size() < 40) {
    const Level& F = *coarse_.back();
    const std::array<long, 3> g = coarser(F.grid);
    std::vector<std::int64_t> key(F.size());
    for (std::size_t u = 0; u < F.size(); ++u) {
      const std::int64_t k = F.key[u];
      const long x = long(k % F.grid[0]), y = long((k / F.grid[0]) % F.grid[1]), z = long(k / (F.grid[0] * F.grid[1]));
      key[u] = x / 2 + g[0] * (y / 2 + g[1] * (z / 2));
    }
    const int* outer = F.K.outerIndexPtr();
    const int* inner = F.K.innerIndexPtr();
    const double* val = F.K.valuePtr();
    auto couple = [&](int u, auto&& fn) {
      for (int p = outer[u]; p < outer[u + 1]; ++p) fn(inner[p], val[p]);
    };
    Aggregation ag = aggregate(key, std::size_t(g[0] * g[1] * g[2]), couple, threads_);
    if (double(ag.key.size()) > 0.9 * double(F.size())) break;  // no real coarsening left
    auto L = std::make_unique<Level>();
    L->K = galerkin(ag, couple, threads_);
    L->grid = g;
    L->key = std::move(ag.key);
    L->start = std::move(ag.start);
    L->child.assign(ag.members.begin(), ag.members.end());
    L->mass.setZero(long(L->key.size()));
    for (std::size_t I = 0; I < L->key.size(); ++I)
      for (std::int64_t q = L->start[I]; q < L->start[I + 1]; ++q) L->mass[long(I)] += F.mass[long(L->child[std::size_t(q)])];
    coarse_.push_back(std::move(L));
  }
  // Spectral bound of D^{-1} K on the fine level (on its dense vectors).
  lmax_fine_ = estimateLmax([&](const Member& m, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
                              op_.apply(m, x, y, 0.0, 1.0, 0.0, 1.0);
                            },
                            [&](std::size_t i) { return dg[long(i)]; }, [&](std::size_t i) { return dg[long(i)] > 0.0; },
                            r0_, d0_, op_.begin(), op_.end(), threads_);
  // Coarse levels: the Gershgorin bound 2 itself (Galerkin products of this M-matrix stay weakly
  // diagonally dominant M-matrices); power iterations found 1.8 to 1.99 there, so estimating
  // would cost as much as the fine level's estimate and gain nothing.
  for (auto& L : coarse_) {
    const long n = long(L->size());
    L->kdiag = L->K.diagonal();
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

AggregationMultigrid::~AggregationMultigrid() = default;

std::size_t AggregationMultigrid::levels() const { return coarse_.size() + 1; }

std::size_t AggregationMultigrid::unknowns(std::size_t level) const {
  return level == 0 ? fine_unknowns_ : coarse_[level - 1]->size();
}

void AggregationMultigrid::setShift(double a, double s) {
  if (a == a_ && s == s_) return;
  a_ = a;
  s_ = s;
  for (auto& L : coarse_) {
    for (long i = 0; i < L->invD.size(); ++i) {
      const double D = a * L->mass[i] + s * L->kdiag[i];
      L->invD[i] = D > 0.0 ? 1.0 / D : 0.0;
    }
  }
  if (coarse_.empty()) return;
  Level& C = *coarse_.back();
  Eigen::SparseMatrix<double> A = s * C.K;
  for (long i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += a * C.mass[i];
  C.direct = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(A);
  if (C.direct->info() != Eigen::Success)
    throw std::runtime_error("multigrid: the coarsest system (" + std::to_string(C.size()) + " unknowns) is not positive definite");
}

void AggregationMultigrid::smoothFine(const Member& m, const Eigen::VectorXd& b, Eigen::VectorXd& x, bool zero_start) {
  const double* dg = fine_diag_.data();
  const double a = a_, s = s_;
  const double lmax = a > 0.0 ? std::max(1.0, lmax_fine_) : lmax_fine_;
  auto apply = [&](const Eigen::VectorXd& in, Eigen::VectorXd& out, double g, double d, const Eigen::VectorXd* base) {
    op_.apply(m, in, out, a, s, g, d, base);
  };
  auto smooth = [&](auto&& invd) {
    chebyshev(m, apply, invd, b, x, r0_, d0_, zero_start, lmax, settings_, op_.begin(), op_.end());
  };
  // 1 / diag(a M + s K) on the unknowns, 0 elsewhere (M = I: the lattice's loop without a load).
  if (const double* mass = fine_mass_ ? fine_mass_->data() : nullptr)
    smooth([&](std::size_t i) {
      const double D = dg[i] < 0.0 ? 0.0 : a * mass[i] + s * dg[i];
      return D > 0.0 ? 1.0 / D : 0.0;
    });
  else
    smooth([&](std::size_t i) {
      const double D = dg[i] < 0.0 ? 0.0 : a + s * dg[i];
      return D > 0.0 ? 1.0 / D : 0.0;
    });
}

void AggregationMultigrid::smoothCoarse(const Member& m, Level& L, bool zero_start) {
  chebyshev(m,
            [&](const Eigen::VectorXd& in, Eigen::VectorXd& out, double g, double d, const Eigen::VectorXd* base) {
              L.apply(m, in, out, a_, s_, g, d, base);
            },
            [&](std::size_t i) { return L.invD[long(i)]; }, L.b, L.x, L.r, L.d, zero_start, L.lmax, settings_, 0,
            L.size());
}

void AggregationMultigrid::apply(const Eigen::VectorXd& r, Eigen::VectorXd& z) {
  if (a_ < 0.0) throw std::logic_error("AggregationMultigrid::apply before setShift");
  Team(threads_).run([&](const Member& m) { apply(m, r, z); });
}

void AggregationMultigrid::apply(const Member& m, const Eigen::VectorXd& r, Eigen::VectorXd& z) {
  if (m.leader()) {
    if (z.size() != r.size() || coarse_.empty()) z.setZero(r.size());
    // The cycle writes z on [begin, end) only; the stencil also reads the sites around it.
    z.head(long(op_.begin())).setZero();
    z.tail(z.size() - long(op_.end())).setZero();
  }
  m.sync();
  if (coarse_.empty()) return;
  cycle(m, 0, r, z);
}

void AggregationMultigrid::cycle(const Member& m, std::size_t l, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  // l = 0: the fine level (b, x dense); else coarse level l (its own b and x). Every team member
  // runs the same cycle on its pieces; each phase ends with a sync.
  const bool fine = l == 0;
  Level* L = fine ? nullptr : coarse_[l - 1].get();
  if (!fine && m.size() > 1 && threadsFor(L->size(), m.size()) == 1) {
    // Too small to split: the leader runs this level and those below it alone, and the others
    // wait once instead of at every phase.
    if (m.leader()) cycle(Member::solo(), l, b, x);
    m.sync();
    return;
  }
  if (!fine && l == coarse_.size()) {
    if (m.leader()) L->x = L->direct->solve(L->b);
    m.sync();
    return;
  }
  Level& C = *coarse_[l];
  Eigen::VectorXd& res = fine ? r0_ : L->r;
  if (fine)
    smoothFine(m, b, x, true);
  else
    smoothCoarse(m, *L, true);
  // Residual, restricted by summing over each coarse unknown's children.
  if (fine)
    op_.apply(m, x, res, a_, s_, 1.0, -1.0, &b);
  else
    L->apply(m, x, res, a_, s_, 1.0, -1.0, &b);
  {
    const auto [i0, i1] = m.range(0, C.size());
    for (std::size_t I = i0; I < i1; ++I) {
      double sum = 0.0;
      for (std::int64_t q = C.start[I]; q < C.start[I + 1]; ++q) sum += res[long(C.child[std::size_t(q)])];
      C.b[long(I)] = sum;
    }
    m.sync();
  }
  cycle(m, l + 1, C.b, C.x);
  if (settings_.cycles > 1 && l + 1 < coarse_.size()) {
    // Second coarse cycle on the coarse residual: x_c += B (b_c - A_c x_c), still symmetric.
    const auto [i0, i1] = m.range(0, C.size());
    for (std::size_t I = i0; I < i1; ++I) C.e[long(I)] = C.x[long(I)];
    C.apply(m, C.x, C.b, a_, s_, 1.0, -1.0);  // syncs: C.e is complete too
    cycle(m, l + 1, C.b, C.x);
    for (std::size_t I = i0; I < i1; ++I) C.x[long(I)] += C.e[long(I)];
    m.sync();
  }
  {
    const auto [i0, i1] = m.range(0, C.size());
    for (std::size_t I = i0; I < i1; ++I)
      for (std::int64_t q = C.start[I]; q < C.start[I + 1]; ++q) x[long(C.child[std::size_t(q)])] += settings_.overcorrect * C.x[long(I)];
    m.sync();
  }
  if (fine)
    smoothFine(m, b, x, false);
  else
    smoothCoarse(m, *L, false);
}

namespace {
class MultigridPreconditioner final : public Preconditioner {
 public:
  template <class Op>
  explicit MultigridPreconditioner(const Op& op) : mg_(op) {}
  void setShift(double a, double s) override { mg_.setShift(a, s); }
  void apply(const Member& m, const Eigen::VectorXd& r, Eigen::VectorXd& z) override { mg_.apply(m, r, z); }

 private:
  AggregationMultigrid mg_;
};
}  // namespace

std::unique_ptr<Preconditioner> multigridPreconditioner(const LatticeOperator& op) {
  return std::make_unique<MultigridPreconditioner>(op);
}

std::unique_ptr<Preconditioner> multigridPreconditioner(const GeneralOperator& op) {
  return std::make_unique<MultigridPreconditioner>(op);
}

}  // namespace poresph::detail
