// The matrix-free lattice operator: set-up (diagonal, held source, row ranges) and the sweep.
#include "discretisation/lattice_operator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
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

// y[x] = gamma base[x] + ax(x) on the dynamic sites of [x0, x1), 0 elsewhere. base is read only
// when gamma != 0, decided outside the loop: a load under a condition would keep the loop scalar
// on AVX2 (so does the select under -ftrapping-math: solver/CMakeLists.txt). Inlined into each
// clone, so it vectorises for the clone's target.
template <class T, class B, class Ax>
[[gnu::always_inline]] inline void storeRow(const T* __restrict dg, const B* base, T* y, T gamma, long x0, long x1,
                                            Ax&& ax) {
  if (gamma != T(0)) {
#pragma omp simd
    for (long x = x0; x < x1; ++x) {
      const T v = gamma * T(base[x]) + ax(x);
      y[x] = dg[x] < T(0) ? T(0) : v;
    }
  } else {
#pragma omp simd
    for (long x = x0; x < x1; ++x) {
      const T v = ax(x);
      y[x] = dg[x] < T(0) ? T(0) : v;
    }
  }
}

// 3-D: c = row (y, z); n/s = y -+ 1; b/t = z -+ 1; nb, nt, sb, st the four diagonal rows.
// T: the state, diagonal and arithmetic (double for CG, float for the multigrid's smoother); B: base.
template <class T, class B>
PORESPH_OP_CLONES void row3(const T* __restrict c, const T* __restrict n, const T* __restrict s,
                            const T* __restrict b, const T* __restrict t, const T* __restrict nb,
                            const T* __restrict nt, const T* __restrict sb, const T* __restrict st,
                            const T* __restrict dg, const B* base, T* y, Coef<T> k, long x0, long x1) {
  auto ax = [&](long x) {
    const T face = (c[x - 1] + c[x + 1]) + (n[x] + s[x]) + (b[x] + t[x]);
    const T edge = ((n[x - 1] + n[x + 1]) + (s[x - 1] + s[x + 1])) + ((b[x - 1] + b[x + 1]) + (t[x - 1] + t[x + 1])) +
                   ((nb[x] + nt[x]) + (sb[x] + st[x]));
    const T corner = ((nb[x - 1] + nb[x + 1]) + (nt[x - 1] + nt[x + 1])) + ((sb[x - 1] + sb[x + 1]) + (st[x - 1] + st[x + 1]));
    const T kx = dg[x] * c[x] - (k.w1 * face + k.w2 * edge + k.w3 * corner);
    return k.delta * (k.a * c[x] + k.s * kx);
  };
  storeRow(dg, base, y, k.gamma, x0, x1, ax);
}

template <class T, class B>
PORESPH_OP_CLONES void row2(const T* __restrict c, const T* __restrict n, const T* __restrict s,
                            const T* __restrict dg, const B* base, T* y, Coef<T> k, long x0, long x1) {
  auto ax = [&](long x) {
    const T face = (c[x - 1] + c[x + 1]) + (n[x] + s[x]);
    const T diagonal = (n[x - 1] + n[x + 1]) + (s[x - 1] + s[x + 1]);
    const T kx = dg[x] * c[x] - (k.w1 * face + k.w2 * diagonal);
    return k.delta * (k.a * c[x] + k.s * kx);
  };
  storeRow(dg, base, y, k.gamma, x0, x1, ax);
}

}  // namespace

LatticeOperator::LatticeOperator(const ParticleSet& p, const LatticeGrid& g, const std::vector<bool>& dynamic,
                                 int threads)
    : particles_(&p), grid_(&g), dynamic_(&dynamic), dims_(g.dims), w_(g.w), threads_(threads) {
  const long nx = dims_[0], ny = dims_[1], nz = dims_[2];
  for (const StencilOffset& o : interactionStencil(nz > 1 ? 3 : 2, 1.0))  // h <= dx: the 3^d cube at most
    if (const double w = w_[std::size_t(o.r2 - 1)]; w != 0.0) {
      nbr_.emplace_back(o.d[0] + nx * (o.d[1] + ny * o.d[2]), w);
      nbr_d_.push_back({o.d[0], o.d[1], o.d[2]});
    }
  // The 2-D sweep has no corner class.
  if (nz == 1) w_[2] = 0.0;
  const std::size_t n = sites();
  // diag_ = 0 marks dynamic sites, -1 the rest.
  diag_ = Eigen::VectorXd::Constant(long(n), -1.0);
  std::vector<std::uint8_t> present(n, 0);  // 1: a particle, 2: an inlet particle; | kDynamic
  constexpr std::uint8_t kDynamic = 4;
  for (std::size_t i = 0; i < g.site.size(); ++i) {
    present[std::size_t(g.site[i])] = p.kind[i] == Kind::Inlet ? 2 : 1;
    if (dynamic[i]) {
      diag_[g.site[i]] = 0.0;
      present[std::size_t(g.site[i])] |= kDynamic;
      ++dynamic_count_;
    }
  }
  const long rows = ny * nz;
  xb_.assign(std::size_t(rows), 0);
  xe_.assign(std::size_t(rows), 0);
  std::size_t pairs = 0, held = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(+ : pairs, held)
  for (long r = 0; r < rows; ++r) {
    for (long x = 0; x < nx; ++x) {
      const long s = r * nx + x;
      if (diag_[s] < 0.0) continue;
      const bool face = g.imagesAny() && g.onImageFace(s);
      double d = 0.0;
      for (const auto& [off, w] : nbr_) {
        const std::uint8_t t = present[std::size_t(face ? g.image(s + off) : s + off)];
        if (!t) continue;
        d += w;
        ++pairs;
        if (!(t & kDynamic)) ++held;
      }
      diag_[s] = d;
      if (xe_[std::size_t(r)] == 0) xb_[std::size_t(r)] = std::int32_t(x);
      xe_[std::size_t(r)] = std::int32_t(x + 1);
    }
  }
  interactions_ = pairs;
  anchored_ = held > 0;
  begin_ = end_ = 0;
  for (long r = 0; r < rows; ++r)
    if (xe_[std::size_t(r)] > 0) {
      if (end_ == 0) begin_ = std::size_t(r * nx + xb_[std::size_t(r)]);
      end_ = std::size_t(r * nx + xe_[std::size_t(r)]);
    }
  // The couplings across wrapped and mirrored faces, which the sweep (reading zeros in the
  // padding) leaves out.
  image_start_.assign(std::size_t(rows) + 1, 0);
  if (g.imagesAny()) {
    for (long r = 0; r < rows; ++r) {
      for (long x = xb_[std::size_t(r)]; x < xe_[std::size_t(r)]; ++x) {
        const long s = r * nx + x;
        if (diag_[s] < 0.0 || !g.onImageFace(s)) continue;
        for (const auto& [off, w] : nbr_)
          if (const long j = g.image(s + off); j != s + off && diag_[j] >= 0.0) images_.push_back({s, j, w});
      }
      image_start_[std::size_t(r) + 1] = images_.size();
    }
  }
  // The steady problem's held values: 1 on inlet sites, 0 on the other held ones.
  b_ = sourceFrom([&](long j) {
    const std::uint8_t t = present[std::size_t(j)] & ~kDynamic;  // sourceFrom asks of held sites only
    return t == 0 ? kNone : t == 2 ? 1.0 : 0.0;
  });
}

Eigen::VectorXd LatticeOperator::heldSource(const std::vector<double>& held) const {
  Eigen::VectorXd value = Eigen::VectorXd::Constant(long(sites()), kNone);
  for (std::size_t i = 0; i < grid_->site.size(); ++i)
    if (!(*dynamic_)[i]) value[grid_->site[i]] = held[i];
  return sourceFrom([&](long j) { return value[j]; });
}

template <class Held>
Eigen::VectorXd LatticeOperator::sourceFrom(Held&& held) const {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(long(sites()));
  const long nx = dims_[0], rows = dims_[1] * dims_[2];
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (long r = 0; r < rows; ++r)
    for (long x = xb_[std::size_t(r)]; x < xe_[std::size_t(r)]; ++x) {
      const long s = r * nx + x;
      if (diag_[s] < 0.0) continue;
      const bool face = grid_->imagesAny() && grid_->onImageFace(s);
      double src = 0.0;
      for (const auto& [off, w] : nbr_) {
        const long j = face ? grid_->image(s + off) : s + off;
        if (diag_[j] >= 0.0) continue;
        const double v = held(j);
        if (!std::isnan(v)) src += w * v;
      }
      b[s] = src;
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
  const long nx = dims_[0], ny = dims_[1], nz = dims_[2], plane = nx * ny;
  const Coef<T> k{T(a), T(s), T(gamma), T(delta), T(w_[0]), T(w_[1]), T(w_[2])};
  const auto [r0, r1] = m.range(0, std::size_t(ny * nz), std::size_t(nx));
  for (long r = long(r0); r < long(r1); ++r) {
    if (xe_[std::size_t(r)] == 0) continue;
    const long o = nx * r;
    const long x0 = xb_[std::size_t(r)], x1 = xe_[std::size_t(r)];
    if (nz > 1)
      row3(x + o, x + o - nx, x + o + nx, x + o - plane, x + o + plane, x + o - nx - plane, x + o - nx + plane,
           x + o + nx - plane, x + o + nx + plane, dg + o, base + o, y + o, k, x0, x1);
    else
      row2(x + o, x + o - nx, x + o + nx, dg + o, base + o, y + o, k, x0, x1);
    for (std::size_t p = image_start_[std::size_t(r)]; p < image_start_[std::size_t(r) + 1]; ++p)
      y[images_[p].site] -= T(delta * s * images_[p].w) * x[images_[p].image];
  }
  m.sync();
}

double LatticeOperator::outletFlow(const Eigen::VectorXd& x) const {
  // An outlet site's neighbours are unknowns, held at 0, or inlet sites held at 1.
  const ParticleSet& p = *particles_;
  std::vector<std::uint8_t> inlet(sites(), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::Inlet) inlet[std::size_t(grid_->site[i])] = 1;
  double flow = 0.0;
  for (std::size_t o = 0; o < p.size(); ++o) {
    if (p.kind[o] != Kind::Outlet) continue;
    for (const auto& [off, w] : nbr_) {
      const long j = grid_->image(long(grid_->site[o]) + off);
      flow += w * (diag_[j] >= 0.0 ? x[j] : inlet[std::size_t(j)] ? 1.0 : 0.0);
    }
  }
  return grid_->volume * flow;
}

template <class Weight>
std::array<double, 3> LatticeOperator::pairMoments(Weight&& weight) const {
  // Each plane's sum over its sites in order, in any thread, then the planes in order: the same
  // value whatever the thread count.
  const double dx = particles_->dx;
  const long plane = dims_[0] * dims_[1], nz = dims_[2];
  std::vector<std::array<double, 3>> part(std::size_t(nz), {0, 0, 0});
#pragma omp parallel for num_threads(threadsFor(end_ - begin_, threads_)) schedule(static)
  for (long z = 0; z < nz; ++z) {
    std::array<double, 3>& sum = part[std::size_t(z)];
    const long s0 = std::max(long(begin_), z * plane), s1 = std::min(long(end_), (z + 1) * plane);
    for (long s = s0; s < s1; ++s) {
      if (diag_[s] < 0.0) continue;
      const bool face = grid_->imagesAny() && grid_->onImageFace(s);
      for (std::size_t k = 0; k < nbr_.size(); ++k) {
        const long j = face ? grid_->image(s + nbr_[k].first) : s + nbr_[k].first;
        const double u = weight(s, j, k);
        for (int b = 0; b < 3; ++b) sum[std::size_t(b)] += nbr_[k].second * nbr_d_[k][std::size_t(b)] * dx * u;
      }
    }
  }
  std::array<double, 3> sum{0, 0, 0};
  for (const auto& p : part)
    for (int b = 0; b < 3; ++b) sum[std::size_t(b)] += p[std::size_t(b)];
  for (double& v : sum) v *= grid_->volume;
  return sum;
}

std::array<double, 3> LatticeOperator::pairFlux(const Eigen::VectorXd& x) const {
  const ParticleSet& p = *particles_;
  std::vector<std::uint8_t> held(sites(), 0);  // 1: a held particle at 0, 2: an inlet one at 1
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(*dynamic_)[i]) held[std::size_t(grid_->site[i])] = p.kind[i] == Kind::Inlet ? 2 : 1;
  return pairMoments([&](long s, long j, std::size_t) {
    const bool unknown = diag_[j] >= 0.0;
    if (!unknown && held[std::size_t(j)] == 0) return 0.0;  // no particle there
    const double cj = unknown ? x[j] : held[std::size_t(j)] == 2 ? 1.0 : 0.0;
    return (unknown ? 0.5 : 1.0) * (cj - x[s]);  // a pair of unknowns is met from both ends
  });
}

Eigen::VectorXd LatticeOperator::cellSource(int axis) const {
  const double dx = particles_->dx;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(long(sites()));
  forRange(begin_, end_, threads_, [&](std::size_t s0, std::size_t s1) {
    for (long s = long(s0); s < long(s1); ++s) {
      if (diag_[s] < 0.0) continue;
      const bool face = grid_->imagesAny() && grid_->onImageFace(s);
      double sum = 0.0;
      for (std::size_t k = 0; k < nbr_.size(); ++k) {
        const long j = face ? grid_->image(s + nbr_[k].first) : s + nbr_[k].first;
        if (diag_[j] >= 0.0) sum += nbr_[k].second * nbr_d_[k][std::size_t(axis)];
      }
      f[s] = dx * sum;
    }
  });
  return f;
}

std::array<double, 3> LatticeOperator::cellFlux(const Eigen::VectorXd& chi, int axis) const {
  const double dx = particles_->dx;
  return pairMoments([&](long s, long j, std::size_t k) {
    if (diag_[j] < 0.0) return 0.0;
    return 0.5 * (nbr_d_[k][std::size_t(axis)] * dx + chi[j] - chi[s]);
  });
}

Eigen::VectorXd LatticeOperator::scatter(const std::vector<double>& c) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(long(sites()));
  for (std::size_t i = 0; i < grid_->site.size(); ++i)
    if ((*dynamic_)[i]) x[grid_->site[i]] = c[i];
  return x;
}

void LatticeOperator::gather(const Eigen::VectorXd& x, std::vector<double>& c) const {
  for (std::size_t i = 0; i < grid_->site.size(); ++i)
    if ((*dynamic_)[i]) c[i] = x[grid_->site[i]];
}

std::unique_ptr<Preconditioner> LatticeOperator::preconditioner() const {
  return multigridPreconditioner(*this);
}

}  // namespace poresph::detail
