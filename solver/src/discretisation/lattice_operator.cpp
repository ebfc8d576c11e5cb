// The matrix-free lattice operator: set-up (diagonal, held source, row ranges) and the sweep.
#include "discretisation/lattice_operator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <omp.h>

#include "common/parallel.hpp"

#include "linear/multigrid.hpp"
#include "poresph/stencil.hpp"

namespace poresph::detail {

namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();  // no particle on the site

// Row kernels compiled for AVX-512, AVX2 and the baseline and chosen at load time (as in
// time/heun_lattice.cpp); ISO C++ mode does not contract into FMAs, so every clone gives the same bits.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define PORESPH_OP_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PORESPH_OP_CLONES
#endif

template <class T>
struct Coef {
  T a, s, gamma, delta, w1, w2, w3;
};

// acc[x] = the weighted sum of row c's neighbours at x, for x in [x0, x1). 3-D: n/s = y -+ 1;
// b/t = z -+ 1; nb, nt, sb, st the four diagonal rows. Dense rows, zero where no unknown sits.
template <class T>
PORESPH_OP_CLONES void neighbourSum3(const T* __restrict c, const T* __restrict n, const T* __restrict s,
                                     const T* __restrict b, const T* __restrict t, const T* __restrict nb,
                                     const T* __restrict nt, const T* __restrict sb, const T* __restrict st,
                                     T* __restrict acc, T w1, T w2, T w3, long x0, long x1) {
#pragma omp simd
  for (long x = x0; x < x1; ++x) {
    const T face = (c[x - 1] + c[x + 1]) + (n[x] + s[x]) + (b[x] + t[x]);
    const T edge = ((n[x - 1] + n[x + 1]) + (s[x - 1] + s[x + 1])) + ((b[x - 1] + b[x + 1]) + (t[x - 1] + t[x + 1])) +
                   ((nb[x] + nt[x]) + (sb[x] + st[x]));
    const T corner = ((nb[x - 1] + nb[x + 1]) + (nt[x - 1] + nt[x + 1])) + ((sb[x - 1] + sb[x + 1]) + (st[x - 1] + st[x + 1]));
    acc[x] = w1 * face + w2 * edge + w3 * corner;
  }
}

template <class T>
PORESPH_OP_CLONES void neighbourSum2(const T* __restrict c, const T* __restrict n, const T* __restrict s,
                                     T* __restrict acc, T w1, T w2, long x0, long x1) {
#pragma omp simd
  for (long x = x0; x < x1; ++x) {
    const T face = (c[x - 1] + c[x + 1]) + (n[x] + s[x]);
    const T diagonal = (n[x - 1] + n[x + 1]) + (s[x - 1] + s[x + 1]);
    acc[x] = w1 * face + w2 * diagonal;
  }
}

// y_u = gamma base_u + delta (a x_u + s (diag_u x_u - acc[x of u])) for the row's unknowns
// [u0, u1). base is read only when gamma != 0, decided outside the loop: a load under a condition
// would keep the loop scalar on AVX2 (so does the select under -ftrapping-math: solver/CMakeLists.txt).
template <class T, class B>
PORESPH_OP_CLONES void rowUpdate(const T* __restrict acc, const std::int32_t* __restrict xpos, const T* __restrict dg,
                                 const T* __restrict x, const B* base, T* y, Coef<T> k, long u0, long u1) {
  if (k.gamma != T(0)) {
#pragma omp simd
    for (long u = u0; u < u1; ++u) {
      const T kx = dg[u] * x[u] - acc[xpos[u]];
      y[u] = k.gamma * T(base[u]) + k.delta * (k.a * x[u] + k.s * kx);
    }
  } else {
#pragma omp simd
    for (long u = u0; u < u1; ++u) {
      const T kx = dg[u] * x[u] - acc[xpos[u]];
      y[u] = k.delta * (k.a * x[u] + k.s * kx);
    }
  }
}

// A thread's dense rows for the sweep: `window` rows in a ring and one row of neighbour sums,
// kept by the thread from one sweep to the next (a sweep runs thousands of times per solve).
template <class T>
struct Ring {
  long nx = 0, window = 0;
  std::vector<T> rows;      // window rows of nx, then the sums' row
  std::vector<char> dirty;  // per slot: whether it holds a nonzero value (else it is all zeros)
  T* slot(long row) { return rows.data() + (row % window) * nx; }
  T* sums() { return rows.data() + window * nx; }
};
template <class T>
Ring<T>& threadRing(long nx, long window) {
  thread_local Ring<T> ring;
  if (ring.nx != nx || ring.window != window) {
    ring.nx = nx;
    ring.window = window;
    ring.rows.assign(std::size_t((window + 1) * nx), T(0));
    ring.dirty.assign(std::size_t(window), 0);
  }
  return ring;
}

// Per box site what the particles put there (LatticeOperator's site states).
std::vector<std::uint8_t> siteStates(const ParticleSet& p, const LatticeGrid& g, const std::vector<bool>& dynamic) {
  std::vector<std::uint8_t> state(g.sites(), 0);
  for (std::size_t i = 0; i < g.site.size(); ++i)
    state[std::size_t(g.site[i])] =
        std::uint8_t((p.kind[i] == Kind::Inlet ? LatticeOperator::kInlet : LatticeOperator::kParticle) |
                     (dynamic[i] ? LatticeOperator::kUnknown : 0));
  return state;
}

// The outlet particles' box sites, ascending: the outlet flow sums them in site order, whatever
// order the particles came in.
std::vector<std::int64_t> outletSites(const ParticleSet& p, const LatticeGrid& g) {
  std::vector<std::int64_t> outlet;
  for (std::size_t i = 0; i < g.site.size(); ++i)
    if (p.kind[i] == Kind::Outlet) outlet.push_back(g.site[i]);
  std::sort(outlet.begin(), outlet.end());
  return outlet;
}

}  // namespace

LatticeOperator::LatticeOperator(const ParticleSet& p, const LatticeGrid& g, const std::vector<bool>& dynamic,
                                 int threads)
    : LatticeOperator(g, siteStates(p, g, dynamic), outletSites(p, g), p.dx, threads) {
  particles_ = &p;
  dynamic_ = &dynamic;
}

LatticeOperator::LatticeOperator(const LatticeGrid& g, std::vector<std::uint8_t> state, std::vector<std::int64_t> outlet,
                                 double dx, int threads)
    : grid_(&g), dx_(dx), dims_(g.dims), w_(g.w), state_(std::move(state)), outlet_(std::move(outlet)),
      threads_(threads) {
  const long nx = dims_[0], ny = dims_[1], nz = dims_[2];
  for (const StencilOffset& o : interactionStencil(nz > 1 ? 3 : 2, 1.0))  // h <= dx: the 3^d cube at most
    if (const double w = w_[std::size_t(o.r2 - 1)]; w != 0.0) {
      nbr_.emplace_back(o.d[0] + nx * (o.d[1] + ny * o.d[2]), w);
      nbr_d_.push_back({o.d[0], o.d[1], o.d[2]});
    }
  // The 2-D sweep has no corner class.
  if (nz == 1) w_[2] = 0.0;
  const std::size_t n = sites();
  if (state_.size() != n) throw std::invalid_argument("lattice operator: one state per box site");
  // The unknowns in site order: each row's count, their starts, then each row's numbering.
  const long rows = ny * nz;
  row_start_.assign(std::size_t(rows) + 1, 0);
  forRange(0, std::size_t(rows), threads_, [&](std::size_t r0, std::size_t r1) {
    for (std::size_t r = r0; r < r1; ++r) {
      std::int64_t count = 0;
      for (long x = 0; x < nx; ++x) count += (state_[r * std::size_t(nx) + std::size_t(x)] & kUnknown) != 0;
      row_start_[r + 1] = count;
    }
  });
  std::partial_sum(row_start_.begin(), row_start_.end(), row_start_.begin());
  const std::size_t unknowns = std::size_t(row_start_.back());
  if (unknowns > std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw std::length_error("the lattice operator numbers at most 2^31 - 1 unknowns; this set has " +
                            std::to_string(unknowns));
  unknown_.assign(n, -1);
  xpos_.resize(unknowns);
  diag_.resize(long(unknowns));
  std::vector<std::uint8_t> near_held(unknowns, 0);
  std::size_t pairs = 0, held = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(+ : pairs, held)
  for (long r = 0; r < rows; ++r) {
    std::int64_t u = row_start_[std::size_t(r)];
    for (long x = 0; x < nx; ++x) {
      const long s = r * nx + x;
      if (!(state_[std::size_t(s)] & kUnknown)) continue;
      const bool face = g.imagesAny() && g.onImageFace(s);
      double d = 0.0;
      bool near = false;
      for (const auto& [off, w] : nbr_) {
        const std::uint8_t t = state_[std::size_t(face ? g.image(s + off) : s + off)];
        if (!t) continue;
        d += w;
        ++pairs;
        near = near || !(t & kUnknown);
      }
      held += near;
      near_held[std::size_t(u)] = near;
      unknown_[std::size_t(s)] = std::int32_t(u);
      xpos_[std::size_t(u)] = std::int32_t(x);
      diag_[long(u)] = d;
      ++u;
    }
  }
  interactions_ = pairs;
  anchored_ = held > 0;
  held_near_.reserve(held);
  for (long r = 0; r < rows; ++r)
    for (std::int64_t u = row_start_[std::size_t(r)]; u < row_start_[std::size_t(r) + 1]; ++u)
      if (near_held[std::size_t(u)]) held_near_.push_back(r * nx + xpos_[std::size_t(u)]);
  // The couplings across wrapped and mirrored faces, which the sweep (reading zeros in the
  // padding) leaves out.
  image_start_.assign(std::size_t(rows) + 1, 0);
  if (g.imagesAny()) {
    for (long r = 0; r < rows; ++r) {
      for (std::int64_t u = row_start_[std::size_t(r)]; u < row_start_[std::size_t(r) + 1]; ++u) {
        const long s = r * nx + xpos_[std::size_t(u)];
        if (!g.onImageFace(s)) continue;
        for (const auto& [off, w] : nbr_)
          if (const long j = g.image(s + off); j != s + off && unknown_[std::size_t(j)] >= 0)
            images_.push_back({s, std::int32_t(u), unknown_[std::size_t(j)], w});
      }
      image_start_[std::size_t(r) + 1] = images_.size();
    }
  }
}

void LatticeOperator::requireParticles(const char* what) const {
  if (!particles_)
    throw std::logic_error(std::string("LatticeOperator::") + what +
                           " speaks of particles: this operator was built from its sites");
}

Eigen::VectorXd LatticeOperator::inletSource() const {
  // The steady problem's held values: 1 on inlet sites, 0 on the other held ones.
  return sourceFrom([&](long j) { return !held(j) ? kNone : heldAtOne(j) ? 1.0 : 0.0; });
}

template <class Fn>
void LatticeOperator::forEachRow(int threads, Fn&& fn) const {
  const long rows = dims_[1] * dims_[2];
#pragma omp parallel for num_threads(threadsFor(size(), threads)) schedule(static)
  for (long r = 0; r < rows; ++r)
    if (row_start_[std::size_t(r)] < row_start_[std::size_t(r) + 1])
      fn(r, long(row_start_[std::size_t(r)]), long(row_start_[std::size_t(r) + 1]));
}

std::vector<std::int64_t> LatticeOperator::unknownSites() const {
  std::vector<std::int64_t> site(size());
  forEachRow(threads_, [&](long r, long u0, long u1) {
    for (long u = u0; u < u1; ++u) site[std::size_t(u)] = r * dims_[0] + xpos_[std::size_t(u)];
  });
  return site;
}

Eigen::VectorXd LatticeOperator::heldSource(const std::vector<double>& held) const {
  requireParticles("heldSource");
  Eigen::VectorXd value = Eigen::VectorXd::Constant(long(sites()), kNone);
  for (std::size_t i = 0; i < grid_->site.size(); ++i)
    if (!(*dynamic_)[i]) value[grid_->site[i]] = held[i];
  return sourceFrom([&](long j) { return value[j]; });
}

template <class Held>
Eigen::VectorXd LatticeOperator::sourceFrom(Held&& held) const {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(size()));
  const long n = long(held_near_.size());
#pragma omp parallel for num_threads(threadsFor(held_near_.size(), threads_)) schedule(static)
  for (long i = 0; i < n; ++i) {
    const long s = long(held_near_[std::size_t(i)]);
    const bool face = grid_->imagesAny() && grid_->onImageFace(s);
    double src = 0.0;
    for (const auto& [off, w] : nbr_) {
      const long j = face ? grid_->image(s + off) : s + off;
      if (unknown_[std::size_t(j)] >= 0) continue;
      const double v = held(j);
      if (!std::isnan(v)) src += w * v;
    }
    b[unknown_[std::size_t(s)]] = src;
  }
  return b;
}

void LatticeOperator::apply(const Member& m, const Eigen::VectorXd& xv, Eigen::VectorXd& yv, double a, double s,
                            double gamma, double delta, const Eigen::VectorXd* basev) const {
  sweep(m, diag_.data(), xv.data(), yv.data(), a, s, gamma, delta, basev ? basev->data() : yv.data());
}

void LatticeOperator::applyFloat(const Member& m, const float* diag, const float* x, float* y, double a, double s,
                                 double gamma, double delta, const float* base) const {
  sweep(m, diag, x, y, a, s, gamma, delta, base ? base : y);
}

void LatticeOperator::applyFloat(const Member& m, const float* diag, const float* x, float* y, double a, double s,
                                 double gamma, double delta, const double* base) const {
  sweep(m, diag, x, y, a, s, gamma, delta, base);
}

template <class T, class B>
void LatticeOperator::sweep(const Member& m, const T* dg, const T* x, T* y, double a, double s, double gamma,
                            double delta, const B* base) const {
  const long nx = dims_[0], ny = dims_[1], nz = dims_[2], rows = ny * nz;
  const Coef<T> k{T(a), T(s), T(gamma), T(delta), T(w_[0]), T(w_[1]), T(w_[2])};
  // Row r's neighbours lie in rows r - reach .. r + reach; the ring holds that window.
  const long reach = nz > 1 ? ny + 1 : 1, window = 2 * reach + 1;
  const auto [r0, r1] = m.range(0, std::size_t(rows), std::size_t(nx));
  Ring<T>& ring = threadRing<T>(nx, window);
  T* acc = ring.sums();
  long next = 0;  // the next row to expand into the ring
  for (long r = long(r0); r < long(r1); ++r) {
    const long u0 = row_start_[std::size_t(r)], u1 = row_start_[std::size_t(r) + 1];
    if (u0 == u1) continue;  // no unknowns; rows holding some are never on the box's faces
    for (next = std::max(next, r - reach); next <= r + reach; ++next) {
      const long v0 = row_start_[std::size_t(next)], v1 = row_start_[std::size_t(next) + 1];
      T* dense = ring.slot(next);
      char& dirty = ring.dirty[std::size_t(next % window)];
      if (dirty) std::fill(dense, dense + nx, T(0));
      for (long v = v0; v < v1; ++v) dense[xpos_[std::size_t(v)]] = x[v];
      dirty = v1 > v0;
    }
    const long x0 = xpos_[std::size_t(u0)], x1 = xpos_[std::size_t(u1 - 1)] + 1;
    if (nz > 1)
      neighbourSum3(ring.slot(r), ring.slot(r - 1), ring.slot(r + 1), ring.slot(r - ny), ring.slot(r + ny),
                    ring.slot(r - 1 - ny), ring.slot(r - 1 + ny), ring.slot(r + 1 - ny), ring.slot(r + 1 + ny), acc,
                    k.w1, k.w2, k.w3, x0, x1);
    else
      neighbourSum2(ring.slot(r), ring.slot(r - 1), ring.slot(r + 1), acc, k.w1, k.w2, x0, x1);
    rowUpdate(acc, xpos_.data(), dg, x, base, y, k, u0, u1);
    for (std::size_t p = image_start_[std::size_t(r)]; p < image_start_[std::size_t(r) + 1]; ++p)
      y[images_[p].u] -= T(delta * s * images_[p].w) * x[images_[p].image];
  }
  m.sync();
}

double LatticeOperator::outletFlow(const Eigen::VectorXd& x) const {
  // An outlet site's neighbours are unknowns, held at 0, or inlet sites held at 1.
  double flow = 0.0;
  const bool images = grid_->imagesAny();
  for (const std::int64_t o : outlet_)
    for (const auto& [off, w] : nbr_) {
      const long j = images ? grid_->image(long(o) + off) : long(o) + off;
      const std::int32_t J = unknown_[std::size_t(j)];
      flow += w * (J >= 0 ? x[J] : heldAtOne(j) ? 1.0 : 0.0);
    }
  return grid_->volume * flow;
}

template <class Weight>
std::array<double, 3> LatticeOperator::pairMoments(Weight&& weight) const {
  // Each plane's sum over its unknowns in order, in any thread, then the planes in order: the same
  // value whatever the thread count.
  const long nx = dims_[0], ny = dims_[1], nz = dims_[2];
  const std::vector<std::array<double, 3>> wd = pairWeights();
  std::vector<std::array<double, 3>> part(std::size_t(nz), {0, 0, 0});
#pragma omp parallel for num_threads(threadsFor(size(), threads_)) schedule(static)
  for (long z = 0; z < nz; ++z) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (long r = z * ny; r < (z + 1) * ny; ++r)
      for (std::int64_t u = row_start_[std::size_t(r)]; u < row_start_[std::size_t(r) + 1]; ++u) {
        const long s = r * nx + xpos_[std::size_t(u)];
        const bool face = grid_->imagesAny() && grid_->onImageFace(s);
        for (std::size_t k = 0; k < nbr_.size(); ++k) {
          const long j = face ? grid_->image(s + nbr_[k].first) : s + nbr_[k].first;
          const double v = weight(long(u), j, k);
          s0 += wd[k][0] * v;
          s1 += wd[k][1] * v;
          s2 += wd[k][2] * v;
        }
      }
    part[std::size_t(z)] = {s0, s1, s2};
  }
  return planeTotal(part);
}

std::vector<std::array<double, 3>> LatticeOperator::pairWeights() const {
  std::vector<std::array<double, 3>> wd(nbr_.size());  // w_k d_k dx, as each term multiplied them
  for (std::size_t k = 0; k < nbr_.size(); ++k)
    for (int b = 0; b < 3; ++b) wd[k][std::size_t(b)] = nbr_[k].second * nbr_d_[k][std::size_t(b)] * dx_;
  return wd;
}

std::array<double, 3> LatticeOperator::planeTotal(const std::vector<std::array<double, 3>>& part) const {
  std::array<double, 3> sum{0, 0, 0};
  for (const auto& p : part)
    for (int b = 0; b < 3; ++b) sum[std::size_t(b)] += p[std::size_t(b)];
  for (double& v : sum) v *= grid_->volume;
  return sum;
}

std::array<double, 3> LatticeOperator::pairFlux(const Eigen::VectorXd& x) const {
  // Per neighbour (J >= 0 ? 0.5 : 1) (c_j - x_u), a pair of unknowns being met from both ends; c_j
  // is x_J, 1 on an inlet site, 0 on another held one. Each term is formed from selects rather
  // than an early return for an empty site (whose factor 0 makes the term +-0, which changes no
  // sum), which leaves fewer unpredictable branches.
  if (!grid_->imagesAny()) return pairFluxByPlanes(x);
  return pairMoments([&](long u, long j, std::size_t) {
    const std::int32_t J = unknown_[std::size_t(j)];
    const std::uint8_t t = state_[std::size_t(j)];
    const bool unknown = J >= 0;
    const double xj = x[unknown ? J : 0], at_one = t == kInlet ? 1.0 : 0.0;
    const double cj = unknown ? xj : at_one, factor = unknown ? 0.5 : t != 0 ? 1.0 : 0.0;
    return factor * (cj - x[u]);
  });
}

std::array<double, 3> LatticeOperator::pairFluxByPlanes(const Eigen::VectorXd& x) const {
  // pairMoments' terms and sums, in its order, with each neighbour's factor and c_j read from a
  // window of the planes z - 1 .. z + 1 filled once per plane (a plane's sites in turn), instead
  // of through the neighbour's unknown (two dependent loads a term, which bounded the loop): the
  // same value to the last bit.
  const long nx = dims_[0], ny = dims_[1], nz = dims_[2], plane = nx * ny;
  const long below = nz > 1 ? 1 : 0, planes = 2 * below + 1;  // 2-D: the plane alone
  const std::vector<std::array<double, 3>> wd = pairWeights();
  std::vector<std::array<double, 3>> part(std::size_t(nz), {0, 0, 0});
#pragma omp parallel num_threads(threadsFor(size(), threads_))
  {
    std::vector<double> factor(std::size_t(planes * plane)), value(factor.size());
    auto fill = [&](long z, long slot) {  // plane z into window slot `slot`
      double* f = factor.data() + slot * plane;
      double* c = value.data() + slot * plane;
      if (z < 0 || z >= nz) {
        std::fill(f, f + plane, 0.0);
        std::fill(c, c + plane, 0.0);
        return;
      }
      for (long i = 0; i < plane; ++i) {
        const long j = z * plane + i;
        const std::uint8_t t = state_[std::size_t(j)];
        const bool unknown = (t & kUnknown) != 0;
        f[i] = unknown ? 0.5 : t != 0 ? 1.0 : 0.0;
        c[i] = unknown ? x[unknown_[std::size_t(j)]] : t == kInlet ? 1.0 : 0.0;
      }
    };
    long last = -2;  // the middle plane the window holds
#pragma omp for schedule(static)
    for (long z = 0; z < nz; ++z) {
      const long r0 = z * ny, r1 = (z + 1) * ny;
      if (row_start_[std::size_t(r0)] == row_start_[std::size_t(r1)]) continue;  // no unknowns
      if (last == z - 1 && planes == 3) {  // slide: planes z - 1 and z are there already
        std::copy(factor.begin() + plane, factor.end(), factor.begin());
        std::copy(value.begin() + plane, value.end(), value.begin());
        fill(z + 1, 2);
      } else {
        for (long p = 0; p < planes; ++p) fill(z - below + p, p);
      }
      last = z;
      const long window = (z - below) * plane;  // box site of the window's first entry
      double s0 = 0.0, s1 = 0.0, s2 = 0.0;
      for (long r = r0; r < r1; ++r)
        for (std::int64_t u = row_start_[std::size_t(r)]; u < row_start_[std::size_t(r) + 1]; ++u) {
          const long at = r * nx + xpos_[std::size_t(u)] - window;
          const double xu = x[u];
          for (std::size_t k = 0; k < nbr_.size(); ++k) {
            const long j = at + nbr_[k].first;
            const double v = factor[std::size_t(j)] * (value[std::size_t(j)] - xu);
            s0 += wd[k][0] * v;
            s1 += wd[k][1] * v;
            s2 += wd[k][2] * v;
          }
        }
      part[std::size_t(z)] = {s0, s1, s2};
    }
  }
  return planeTotal(part);
}

Eigen::VectorXd LatticeOperator::cellSource(int axis) const {
  const double dx = dx_;
  Eigen::VectorXd f(static_cast<Eigen::Index>(size()));
  forEachRow(threads_, [&](long r, long u0, long u1) {
    for (long u = u0; u < u1; ++u) {
      const long s = r * dims_[0] + xpos_[std::size_t(u)];
      const bool face = grid_->imagesAny() && grid_->onImageFace(s);
      double sum = 0.0;
      for (std::size_t k = 0; k < nbr_.size(); ++k) {
        const long j = face ? grid_->image(s + nbr_[k].first) : s + nbr_[k].first;
        if (unknown_[std::size_t(j)] >= 0) sum += nbr_[k].second * nbr_d_[k][std::size_t(axis)];
      }
      f[u] = dx * sum;
    }
  });
  return f;
}

std::array<double, 3> LatticeOperator::cellFlux(const Eigen::VectorXd& chi, int axis) const {
  const double dx = dx_;
  return pairMoments([&](long u, long j, std::size_t k) {
    const std::int32_t J = unknown_[std::size_t(j)];
    if (J < 0) return 0.0;
    return 0.5 * (nbr_d_[k][std::size_t(axis)] * dx + chi[J] - chi[u]);
  });
}

Eigen::VectorXd LatticeOperator::scatter(const std::vector<double>& c) const {
  requireParticles("scatter");
  Eigen::VectorXd x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(size()));
  for (std::size_t i = 0; i < grid_->site.size(); ++i)
    if ((*dynamic_)[i]) x[unknown_[std::size_t(grid_->site[i])]] = c[i];
  return x;
}

void LatticeOperator::gather(const Eigen::VectorXd& x, std::vector<double>& c) const {
  requireParticles("gather");
  for (std::size_t i = 0; i < grid_->site.size(); ++i)
    if ((*dynamic_)[i]) c[i] = x[unknown_[std::size_t(grid_->site[i])]];
}

std::unique_ptr<Preconditioner> LatticeOperator::preconditioner() const {
  return multigridPreconditioner(*this);
}

}  // namespace poresph::detail
