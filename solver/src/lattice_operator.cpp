// The matrix-free lattice operator: set-up (diagonal, held source, row ranges) and the sweep.
#include "lattice_operator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <omp.h>

namespace poresph::detail {

namespace {

// Row kernels compiled for AVX-512, AVX2 and the baseline and chosen at load time (as in
// lattice_stencil.cpp); ISO C++ mode does not contract into FMAs, so every clone gives the same bits.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define PORESPH_OP_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PORESPH_OP_CLONES
#endif

struct Coef {
  double a, s, gamma, delta, w1, w2, w3;
};

// 3-D: c = row (y, z); n/s = y -+ 1; b/t = z -+ 1; nb, nt, sb, st the four diagonal rows.
PORESPH_OP_CLONES
void row3(const double* __restrict c, const double* __restrict n, const double* __restrict s,
          const double* __restrict b, const double* __restrict t, const double* __restrict nb,
          const double* __restrict nt, const double* __restrict sb, const double* __restrict st,
          const double* __restrict dg, const double* base, double* y, Coef k, long x0, long x1) {
  const bool keep = k.gamma != 0.0;
#pragma omp simd
  for (long x = x0; x < x1; ++x) {
    const double face = (c[x - 1] + c[x + 1]) + (n[x] + s[x]) + (b[x] + t[x]);
    const double edge = ((n[x - 1] + n[x + 1]) + (s[x - 1] + s[x + 1])) + ((b[x - 1] + b[x + 1]) + (t[x - 1] + t[x + 1])) +
                        ((nb[x] + nt[x]) + (sb[x] + st[x]));
    const double corner = ((nb[x - 1] + nb[x + 1]) + (nt[x - 1] + nt[x + 1])) + ((sb[x - 1] + sb[x + 1]) + (st[x - 1] + st[x + 1]));
    const double kx = dg[x] * c[x] - (k.w1 * face + k.w2 * edge + k.w3 * corner);
    const double ax = k.delta * (k.a * c[x] + k.s * kx);
    y[x] = dg[x] < 0.0 ? 0.0 : keep ? k.gamma * base[x] + ax : ax;
  }
}

PORESPH_OP_CLONES
void row2(const double* __restrict c, const double* __restrict n, const double* __restrict s,
          const double* __restrict dg, const double* base, double* y, Coef k, long x0, long x1) {
  const bool keep = k.gamma != 0.0;
#pragma omp simd
  for (long x = x0; x < x1; ++x) {
    const double face = (c[x - 1] + c[x + 1]) + (n[x] + s[x]);
    const double diagonal = (n[x - 1] + n[x + 1]) + (s[x - 1] + s[x + 1]);
    const double kx = dg[x] * c[x] - (k.w1 * face + k.w2 * diagonal);
    const double ax = k.delta * (k.a * c[x] + k.s * kx);
    y[x] = dg[x] < 0.0 ? 0.0 : keep ? k.gamma * base[x] + ax : ax;
  }
}

}  // namespace

LatticeOperator::LatticeOperator(const LatticeGrid& g, const std::vector<bool>& dynamic,
                                 const std::vector<double>& held, int threads)
    : dims_(g.dims), w_(g.w), threads_(threads) {
  const long nx = dims_[0], ny = dims_[1], nz = dims_[2];
  const int zr = nz > 1 ? 1 : 0;
  for (int dz = -zr; dz <= zr; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int cls = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (cls > 0 && w_[std::size_t(cls - 1)] != 0.0) nbr_.emplace_back(dx + nx * (dy + ny * dz), w_[std::size_t(cls - 1)]);
      }
  // The 2-D sweep has no corner class.
  if (nz == 1) w_[2] = 0.0;
  const std::size_t n = sites();
  // diag_ = 0 marks dynamic sites, -1 the rest; b_ holds the held values meanwhile (NaN on empty
  // sites), read only on held sites while the row pass writes only dynamic ones.
  diag_ = Eigen::VectorXd::Constant(long(n), -1.0);
  b_ = Eigen::VectorXd::Constant(long(n), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < g.site.size(); ++i) {
    const auto s = g.site[i];
    if (dynamic[i]) {
      diag_[s] = 0.0;
      b_[s] = 0.0;
      ++dynamic_count_;
    } else {
      b_[s] = held[i];
    }
  }
  const long rows = ny * nz;
  xb_.assign(std::size_t(rows), 0);
  xe_.assign(std::size_t(rows), 0);
  std::size_t pairs = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(+ : pairs)
  for (long r = 0; r < rows; ++r) {
    for (long x = 0; x < nx; ++x) {
      const long s = r * nx + x;
      if (diag_[s] < 0.0) continue;
      double d = 0.0, src = 0.0;
      for (const auto& [off, w] : nbr_) {
        const long j = s + off;
        if (std::isnan(b_[j])) continue;
        d += w;
        ++pairs;
        if (diag_[j] < 0.0) src += w * b_[j];
      }
      diag_[s] = d;
      b_[s] = src;
      if (xe_[std::size_t(r)] == 0) xb_[std::size_t(r)] = std::int32_t(x);
      xe_[std::size_t(r)] = std::int32_t(x + 1);
    }
  }
  interactions_ = pairs;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (long s = 0; s < long(n); ++s)
    if (diag_[s] < 0.0) b_[s] = 0.0;
  begin_ = end_ = 0;
  for (long r = 0; r < rows; ++r)
    if (xe_[std::size_t(r)] > 0) {
      if (end_ == 0) begin_ = std::size_t(r * nx + xb_[std::size_t(r)]);
      end_ = std::size_t(r * nx + xe_[std::size_t(r)]);
    }
}

void LatticeOperator::apply(const Eigen::VectorXd& xv, Eigen::VectorXd& yv, double a, double s, double gamma,
                            double delta, const Eigen::VectorXd* basev) const {
  const long nx = dims_[0], ny = dims_[1], nz = dims_[2], plane = nx * ny;
  const double* x = xv.data();
  const double* dg = diag_.data();
  double* y = yv.data();
  const double* base = basev ? basev->data() : y;
  const Coef k{a, s, gamma, delta, w_[0], w_[1], w_[2]};
  const long rows = ny * nz;
  const int nt = rows * nx < 40000 ? 1 : threads_;
#pragma omp parallel for num_threads(nt) schedule(static)
  for (long r = 0; r < rows; ++r) {
    if (xe_[std::size_t(r)] == 0) continue;
    const long o = nx * r;
    const long x0 = xb_[std::size_t(r)], x1 = xe_[std::size_t(r)];
    if (nz > 1)
      row3(x + o, x + o - nx, x + o + nx, x + o - plane, x + o + plane, x + o - nx - plane, x + o - nx + plane,
           x + o + nx - plane, x + o + nx + plane, dg + o, base + o, y + o, k, x0, x1);
    else
      row2(x + o, x + o - nx, x + o + nx, dg + o, base + o, y + o, k, x0, x1);
  }
}

double chunkedDot(const double* a, const double* b, std::size_t begin, std::size_t end, int threads) {
  constexpr std::size_t kChunk = 8192;
  if (end <= begin) return 0.0;
  const long chunks = long((end - begin + kChunk - 1) / kChunk);
  std::vector<double> part(static_cast<std::size_t>(chunks));
  const int nt = chunks < 4 ? 1 : threads;
#pragma omp parallel for num_threads(nt) schedule(static)
  for (long c = 0; c < chunks; ++c) {
    const std::size_t i0 = begin + std::size_t(c) * kChunk, i1 = std::min(end, i0 + kChunk);
    double sum = 0.0;
#pragma omp simd reduction(+ : sum)
    for (std::size_t i = i0; i < i1; ++i) sum += a[i] * b[i];
    part[std::size_t(c)] = sum;
  }
  double sum = 0.0;
  for (double p : part) sum += p;
  return sum;
}

}  // namespace poresph::detail
