// The lattice fast path: when every particle sits on a site of the dx lattice and all share one
// volume and one diffusivity, the operator is a fixed-weight stencil on a dense array,
//   f_i = w1 S1_i + w2 S2_i + w3 S3_i - diag_i C_i   on dynamic sites, 0 elsewhere,
// where S1, S2, S3 sum C over the face (r = dx), edge (sqrt 2 dx) and corner (sqrt 3 dx) neighbours,
// empty (solid) sites hold C = 0, held particles their fixed value, and diag_i sums the weights of
// the particles present around site i. With h <= dx no pair beyond the 3^d cube interacts.
// In 3-D the 26-neighbour sum is assembled from per-plane partial sums (4 in-plane faces, 4 in-plane
// diagonals) shared by three output planes: about 12 additions and 12 loads per site instead of 26.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <omp.h>

#include "poresph/kernel.hpp"
#include "sph_operator.hpp"
#include "stepper.hpp"
#include "team_barrier.hpp"

namespace poresph::detail {

namespace {

template <class T>
struct Weights {
  T w1, w2, w3, dt;
};

// Row kernels over x in [x0, x1). Compiled for AVX-512, AVX2 and the baseline and chosen at load
// time, so the portable build still runs the widest vectors the CPU has. ISO C++ mode does not
// contract a * b + c into FMAs, so every clone gives bit-identical results. Held and empty sites
// carry diag < 0 and keep their value.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define PORESPH_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PORESPH_CLONES
#endif

// The row kernels, written once for double and float state. pairRow: t = c[x-1] + c[x+1];
// planeRow: p1 = the 4 in-plane face neighbours, p2 = the 4 in-plane diagonal ones (from the pair
// sums tn, t0, ts of rows y-1, y, y+1); updateRow3: the 3-D site update from the plane sums of
// z-1 (b), z and z+1 (t): face = P1(z) + C(z-1) + C(z+1), edge = P2(z) + P1(z-1) + P1(z+1),
// corner = P2(z-1) + P2(z+1); updateRow2: the 2-D 9-point update.
#define PORESPH_ROW_KERNELS(T) \
PORESPH_CLONES \
void planeRow(const T* __restrict c, long py, const T* __restrict tn, const T* __restrict t0, \
              const T* __restrict ts, T* __restrict p1, T* __restrict p2, long x0, long x1) { \
_Pragma("omp simd") \
  for (long x = x0; x < x1; ++x) { \
    p1[x] = t0[x] + (c[x - py] + c[x + py]); \
    p2[x] = tn[x] + ts[x]; \
  } \
} \
 \
PORESPH_CLONES \
void pairRow(const T* __restrict c, T* __restrict t, long x0, long x1) { \
_Pragma("omp simd") \
  for (long x = x0; x < x1; ++x) t[x] = c[x - 1] + c[x + 1]; \
} \
 \
PORESPH_CLONES \
void updateRow3(const T* __restrict cb, const T* __restrict c, const T* __restrict ct, \
                const T* __restrict p1b, const T* __restrict p1, const T* __restrict p1t, \
                const T* __restrict p2b, const T* __restrict p2, const T* __restrict p2t, \
                const T* __restrict dg, T* __restrict out, Weights<T> w, bool corrector, long x0, long x1) { \
  if (corrector) { \
_Pragma("omp simd") \
    for (long x = x0; x < x1; ++x) { \
      const T face = p1[x] + (cb[x] + ct[x]); \
      const T edge = p2[x] + (p1b[x] + p1t[x]); \
      const T corner = p2b[x] + p2t[x]; \
      const T f = dg[x] < T(0) ? T(0) : w.w1 * face + w.w2 * edge + w.w3 * corner - dg[x] * c[x]; \
      out[x] = T(0.5) * (out[x] + c[x] + w.dt * f); \
    } \
  } else { \
_Pragma("omp simd") \
    for (long x = x0; x < x1; ++x) { \
      const T face = p1[x] + (cb[x] + ct[x]); \
      const T edge = p2[x] + (p1b[x] + p1t[x]); \
      const T corner = p2b[x] + p2t[x]; \
      const T f = dg[x] < T(0) ? T(0) : w.w1 * face + w.w2 * edge + w.w3 * corner - dg[x] * c[x]; \
      out[x] = c[x] + w.dt * f; \
    } \
  } \
} \
 \
PORESPH_CLONES \
void updateRow2(const T* __restrict c, long py, const T* __restrict dg, T* __restrict out, Weights<T> w, \
                bool corrector, long x0, long x1) { \
  const T *n = c - py, *s = c + py; \
_Pragma("omp simd") \
  for (long x = x0; x < x1; ++x) { \
    const T face = (c[x - 1] + c[x + 1]) + (n[x] + s[x]); \
    const T diagonal = (n[x - 1] + n[x + 1]) + (s[x - 1] + s[x + 1]); \
    const T f = dg[x] < T(0) ? T(0) : w.w1 * face + w.w2 * diagonal - dg[x] * c[x]; \
    out[x] = corrector ? T(0.5) * (out[x] + c[x] + w.dt * f) : c[x] + w.dt * f; \
  } \
}

PORESPH_ROW_KERNELS(double)
PORESPH_ROW_KERNELS(float)

template <class T>
class LatticeStepper final : public Stepper {
 public:
  LatticeStepper(const StepperInput& in, std::array<long, 3> dims, std::vector<long> site, std::array<double, 3> w,
                 int threads)
      : dims_(dims), site_(std::move(site)), w_(w), threads_(threads), scratch_(std::size_t(threads)) {
    const ParticleSet& p = *in.particles;
    const std::size_t cells = std::size_t(dims[0] * dims[1] * dims[2]);
    c_.assign(cells, T(0));
    ct_.assign(cells, T(0));
    diag_.assign(cells, T(-1));
    std::vector<std::uint8_t> present(cells, 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      c_[std::size_t(site_[i])] = T((*in.c)[i]);
      present[std::size_t(site_[i])] = 1;
      if ((*in.dynamic)[i]) {
        dynamic_.push_back(i);
      }
    }
    ct_ = c_;
    const int zr = dims[2] > 1 ? 1 : 0;
    for (std::size_t i : dynamic_) {
      const long s = site_[i];
      double d = 0.0;
      for (int dz = -zr; dz <= zr; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int cls = std::abs(dx) + std::abs(dy) + std::abs(dz);
            if (cls == 0 || w_[cls - 1] == 0.0) continue;
            const long j = s + dx + dims[0] * (dy + dims[1] * dz);
            if (present[std::size_t(j)]) {
              d += w_[cls - 1];
              ++interactions_;
            }
          }
      diag_[std::size_t(s)] = T(d);
    }
    // Per row (y, z), the x range holding dynamic sites; rows without any are skipped (their
    // sites are held or empty and C~ = C there for good).
    const long rows = dims[1] * dims[2];
    xb_.assign(std::size_t(rows), 0);
    xe_.assign(std::size_t(rows), 0);
    for (std::size_t i : dynamic_) {
      const long s = site_[i], x = s % dims[0], r = s / dims[0];
      long& b = xb_[std::size_t(r)];
      long& e = xe_[std::size_t(r)];
      if (e == 0) b = x, e = x + 1;
      b = std::min(b, x);
      e = std::max(e, x + 1);
    }
  }

  void advance(long steps, double dt, double dt_last) override {
    TeamBarrier barrier;
#pragma omp parallel num_threads(threads_)
    {
#pragma omp single
      barrier.reset(omp_get_num_threads());
      const int nt = omp_get_num_threads(), id = omp_get_thread_num();
      for (long k = 0; k < steps; ++k) {
        const Weights<T> w{T(w_[0]), T(w_[1]), T(w_[2]), T(k + 1 < steps ? dt : dt_last)};
        sweep(id, nt, c_.data(), ct_.data(), w, false);
        barrier.wait();
        sweep(id, nt, ct_.data(), c_.data(), w, true);
        barrier.wait();
      }
    }
  }

  void gather(std::vector<double>& out) const override {
    for (std::size_t i : dynamic_) out[i] = double(c_[std::size_t(site_[i])]);
  }

  std::size_t interactions() const override { return interactions_; }

 private:
  // Predictor: out = in + dt f(in) (in = C, out = C~). Corrector: out = (out + in + dt f(in)) / 2
  // (in = C~, out = C). Thread id of nt takes a contiguous block of planes (3-D) or rows (2-D);
  // each site's arithmetic is the same whichever thread computes it.
  void sweep(int id, int nt, const T* in, T* out, Weights<T> w, bool corrector) {
    if (dims_[2] > 1)
      sweep3(id, nt, in, out, w, corrector);
    else
      sweep2(id, nt, in, out, w, corrector);
  }

  void sweep2(int id, int nt, const T* in, T* out, Weights<T> w, bool corrector) {
    const long nx = dims_[0], rows = dims_[1] - 2;
    const T* dg = diag_.data();
    for (long y = 1 + rows * id / nt; y < 1 + rows * (id + 1) / nt; ++y) {
      const long o = nx * y;
      if (xe_[std::size_t(y)] > 0)
        updateRow2(in + o, nx, dg + o, out + o, w, corrector, xb_[std::size_t(y)], xe_[std::size_t(y)]);
    }
  }

  void sweep3(int id, int nt, const T* in, T* out, Weights<T> w, bool corrector) {
    const long nx = dims_[0], ny = dims_[1], nz = dims_[2], plane = nx * ny;
    const T* dg = diag_.data();
    const long planes = nz - 2, z0 = 1 + planes * id / nt, z1 = 1 + planes * (id + 1) / nt;
    std::vector<T>& buf = scratch_[std::size_t(id)];
    buf.resize(std::size_t(7 * plane));
    T* tbuf = buf.data();  // pair sums t of one plane
    auto p1 = [&](long z) { return buf.data() + plane * (1 + z % 3); };
    auto p2 = [&](long z) { return buf.data() + plane * (4 + z % 3); };
    // Plane sums P1, P2 of plane z over the interior sites.
    auto planeSums = [&](long z) {
      const T* c = in + plane * z;
      for (long y = 0; y < ny; ++y) pairRow(c + nx * y, tbuf + nx * y, 1, nx - 1);
      for (long y = 1; y < ny - 1; ++y)
        planeRow(c + nx * y, nx, tbuf + nx * (y - 1), tbuf + nx * y, tbuf + nx * (y + 1), p1(z) + nx * y,
                 p2(z) + nx * y, 1, nx - 1);
    };
    if (z0 >= z1) return;
    planeSums(z0 - 1);
    planeSums(z0);
    for (long z = z0; z < z1; ++z) {
      planeSums(z + 1);
      for (long y = 1; y < ny - 1; ++y) {
        const std::size_t r = std::size_t(y + ny * z);
        if (xe_[r] == 0) continue;
        const long o = nx * y, oz = plane * z + o;
        updateRow3(in + oz - plane, in + oz, in + oz + plane, p1(z - 1) + o, p1(z) + o, p1(z + 1) + o, p2(z - 1) + o,
                   p2(z) + o, p2(z + 1) + o, dg + oz, out + oz, w, corrector, xb_[r], xe_[r]);
      }
    }
  }

  std::array<long, 3> dims_;
  std::vector<long> site_;  // particle -> dense site
  std::vector<std::size_t> dynamic_;
  std::array<double, 3> w_;
  int threads_;
  std::vector<T> c_, ct_, diag_;            // dense sites; diag < 0 marks held and empty sites
  std::vector<long> xb_, xe_;                    // per row: x range of dynamic sites
  std::vector<std::vector<T>> scratch_;           // per thread: pair sums and 3 planes of P1, P2
  std::size_t interactions_ = 0;
};

}  // namespace

std::unique_ptr<Stepper> makeLatticeStepper(const StepperInput& in) {
  const ParticleSet& p = *in.particles;
  const double dx = p.dx;
  if (in.h > dx * (1.0 + 1e-12)) return nullptr;  // the stencil would reach beyond the 3^d cube
  const double v0 = p.volume[0], d0 = p.diffusivity[0];
  std::vector<std::array<long, 3>> idx(p.size());
  std::array<long, 3> lo{0, 0, 0}, hi{0, 0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::abs(p.volume[i] - v0) > 1e-12 * v0 || p.diffusivity[i] != d0) return nullptr;
    for (int a = 0; a < p.dim; ++a) {
      const double u = (p.position[i][a] - p.lo[a]) / dx - 0.5;
      const double k = std::round(u);
      if (std::abs(u - k) > 1e-6) return nullptr;
      idx[i][a] = long(k);
    }
    for (int a = 0; a < 3; ++a) {
      lo[a] = i == 0 ? idx[i][a] : std::min(lo[a], idx[i][a]);
      hi[a] = i == 0 ? idx[i][a] : std::max(hi[a], idx[i][a]);
    }
  }
  // One padding site on each side (two-dimensional sets have a single z plane).
  std::array<long, 3> dims{1, 1, 1};
  for (int a = 0; a < p.dim; ++a) {
    lo[a] -= 1;
    dims[a] = hi[a] - lo[a] + 2;
  }
  // A dense array far larger than the set (a sparse scatter of lattice particles) is not worth it.
  if (double(dims[0]) * double(dims[1]) * double(dims[2]) > 64.0 * double(p.size()) + 1e6) return nullptr;
  std::vector<long> site(p.size());
  std::vector<std::uint8_t> taken(std::size_t(dims[0] * dims[1] * dims[2]), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    site[i] = (idx[i][0] - lo[0]) + dims[0] * ((idx[i][1] - lo[1]) + dims[1] * (idx[i][2] - lo[2]));
    if (taken[std::size_t(site[i])]++) return nullptr;  // two particles on one site: not a lattice set
  }
  // Weights V K F(r), K = 4 D D / (D + D) = 2 D; pairs at r >= 2h do not interact (as in the cell list).
  const CubicSpline kernel(p.dim, in.h);
  const double D = in.D_e * d0, lim = kernel.support() * (1.0 - kSupportTolerance);
  std::array<double, 3> w{0, 0, 0};
  for (int cls = 1; cls <= 3; ++cls) {
    const double r = std::sqrt(double(cls)) * dx;
    if (r * r < lim * lim) w[std::size_t(cls - 1)] = v0 * 4.0 * D * D / (D + D) * kernel.F(r);
  }
  const int threads = threadsFor(p.size(), in.threads);
  if (in.single_precision) return std::make_unique<LatticeStepper<float>>(in, dims, std::move(site), w, threads);
  return std::make_unique<LatticeStepper<double>>(in, dims, std::move(site), w, threads);
}

}  // namespace poresph::detail
