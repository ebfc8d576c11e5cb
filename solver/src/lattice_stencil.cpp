// The lattice fast path: when every particle sits on a site of the dx lattice and all share one
// volume and one diffusivity, the operator is a fixed-weight stencil on a dense array,
//   f_i = w1 S1_i + w2 S2_i + w3 S3_i - diag_i C_i   on dynamic sites, 0 elsewhere,
// where S1, S2, S3 sum C over the face (r = dx), edge (sqrt 2 dx) and corner (sqrt 3 dx) neighbours,
// empty (solid) sites hold C = 0, held particles their fixed value, and diag_i sums the weights of
// the particles present around site i. With h <= dx no pair beyond the 3^d cube interacts.
// In 3-D the 26-neighbour sum is split by planes: with P1, P2 the in-plane face and diagonal sums,
//   H(z) = w1 C(z) + w2 P1(z) + w3 P2(z)  (what plane z gives each neighbouring plane),
//   K(z) = w1 P1(z) + w2 P2(z)            (what it gives itself),
//   f(z) = K(z) + H(z-1) + H(z+1) - diag C(z),
// so a site costs one in-plane 9-point pass and one 5-input update per evaluation.
// Layout: rows of `stride` sites (a multiple of one 64-byte vector), x = 0 .. nx-1 real, the rest
// padding; the left neighbour of x = 0 is the previous row's padding. One padding row on each side
// in y and one padding plane on each side in z. Every array is 64-byte aligned, so the row
// kernels run on whole aligned vectors.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include <omp.h>

#include "poresph/kernel.hpp"
#include "sph_operator.hpp"
#include "stepper.hpp"
#include "team_barrier.hpp"

namespace poresph::detail {

namespace {

constexpr std::size_t kVectorBytes = 64;

// A zero-initialised, 64-byte aligned array with one zero vector of guard on each side (the row
// kernels read one element before and after the rows they compute).
template <class T>
class AlignedArray {
 public:
  static constexpr std::size_t kGuard = kVectorBytes / sizeof(T);
  AlignedArray() = default;
  explicit AlignedArray(std::size_t n) : n_(n) {
    const std::size_t bytes = (n + 2 * kGuard) * sizeof(T);
    void* p = std::aligned_alloc(kVectorBytes, (bytes + kVectorBytes - 1) / kVectorBytes * kVectorBytes);
    if (!p) throw std::bad_alloc();
    mem_.reset(static_cast<T*>(p));
    std::fill_n(mem_.get(), n + 2 * kGuard, T(0));
  }
  T* data() const { return mem_.get() + kGuard; }
  std::size_t size() const { return n_; }
  T& operator[](std::size_t i) const { return data()[i]; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> mem_;
  std::size_t n_ = 0;
};

template <class T>
struct Weights {
  T w1, w2, w3, dt;
};

// Row kernels over x in [x0, x1). Compiled for AVX-512, AVX2 and the baseline and chosen at load
// time, so the portable build still runs the widest vectors the CPU has. The AVX-512 clone
// contracts a * b + c into FMAs and the others do not, so clones differ in the last bits; one
// machine always runs the same clone, and every site's arithmetic is the same whichever thread
// computes it. Held and empty sites carry diag < 0 and keep their value.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define PORESPH_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PORESPH_CLONES
#endif

// The row kernels, written once for double and float state. sumsRow: H and K of one row from the
// rows above and below (py apart); updateRow3: the 3-D predictor (out = C + dt f) or corrector
// (out = (out + C~ + dt f(C~)) / 2) from H of the planes below and above and K of the own plane;
// updateRow2: the 2-D 9-point update.
#define PORESPH_ROW_KERNELS(T) \
PORESPH_CLONES \
void sumsRow(const T* __restrict c, long py, T* __restrict H, T* __restrict K, Weights<T> w, long x0, long x1) { \
  const T *n = c - py, *s = c + py; \
_Pragma("omp simd") \
  for (long x = x0; x < x1; ++x) { \
    const T p1 = (c[x - 1] + c[x + 1]) + (n[x] + s[x]); \
    const T p2 = (n[x - 1] + n[x + 1]) + (s[x - 1] + s[x + 1]); \
    H[x] = w.w1 * c[x] + (w.w2 * p1 + w.w3 * p2); \
    K[x] = w.w1 * p1 + w.w2 * p2; \
  } \
} \
 \
PORESPH_CLONES \
void updateRow3(const T* __restrict hb, const T* __restrict ht, const T* __restrict k, const T* __restrict c, \
                const T* __restrict dg, T* __restrict out, Weights<T> w, bool corrector, long x0, long x1) { \
  if (corrector) { \
_Pragma("omp simd") \
    for (long x = x0; x < x1; ++x) { \
      const T f = dg[x] < T(0) ? T(0) : (k[x] + (hb[x] + ht[x])) - dg[x] * c[x]; \
      out[x] = T(0.5) * (out[x] + c[x] + w.dt * f); \
    } \
  } else { \
_Pragma("omp simd") \
    for (long x = x0; x < x1; ++x) { \
      const T f = dg[x] < T(0) ? T(0) : (k[x] + (hb[x] + ht[x])) - dg[x] * c[x]; \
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
  static constexpr long kLanes = long(kVectorBytes / sizeof(T));

 public:
  /// idx: lattice index of each particle (0-based, x fastest); n: the lattice's extent.
  LatticeStepper(const StepperInput& in, const std::vector<std::array<long, 3>>& idx, std::array<long, 3> n,
                 std::array<double, 3> w, int threads)
      : w_(w), threads_(threads) {
    const ParticleSet& p = *in.particles;
    const bool planar = n[2] == 1;
    stride_ = (n[0] + 1 + kLanes - 1) / kLanes * kLanes;  // at least one padding site per row
    ny_ = n[1] + 2;
    nz_ = planar ? 1 : n[2] + 2;
    plane_ = stride_ * ny_;
    const std::size_t cells = std::size_t(plane_ * nz_);
    site_.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      site_[i] = idx[i][0] + stride_ * ((idx[i][1] + 1) + ny_ * (planar ? 0 : idx[i][2] + 1));
    c_ = AlignedArray<T>(cells);
    diag_ = AlignedArray<T>(cells);
    std::fill_n(diag_.data(), cells, T(-1));
    std::vector<std::uint8_t> present(cells, 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      c_[std::size_t(site_[i])] = T((*in.c)[i]);
      present[std::size_t(site_[i])] = 1;
      if ((*in.dynamic)[i]) dynamic_.push_back(i);
    }
    const int zr = planar ? 0 : 1;
    for (std::size_t i : dynamic_) {
      const long s = site_[i];
      double d = 0.0;
      for (int dz = -zr; dz <= zr; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int cls = std::abs(dx) + std::abs(dy) + std::abs(dz);
            if (cls == 0 || w_[cls - 1] == 0.0) continue;
            const long j = s + dx + stride_ * (dy + ny_ * dz);  // a 2-D corner may fall off the array
            if (j >= 0 && j < long(cells) && present[std::size_t(j)]) {
              d += w_[cls - 1];
              ++interactions_;
            }
          }
      diag_[std::size_t(s)] = T(d);
    }
    // Per row (y, z), the x range holding dynamic sites, widened to whole vectors; rows without
    // any are skipped (their sites are held or empty and keep their value).
    const long rows = ny_ * nz_;
    xb_.assign(std::size_t(rows), 0);
    xe_.assign(std::size_t(rows), 0);
    for (std::size_t i : dynamic_) {
      const long s = site_[i], x = s % stride_, r = s / stride_;
      long& b = xb_[std::size_t(r)];
      long& e = xe_[std::size_t(r)];
      if (e == 0) b = x, e = x + 1;
      b = std::min(b, x);
      e = std::max(e, x + 1);
    }
    for (long r = 0; r < rows; ++r)
      if (xe_[std::size_t(r)] > 0) {
        xb_[std::size_t(r)] = xb_[std::size_t(r)] / kLanes * kLanes;
        xe_[std::size_t(r)] = (xe_[std::size_t(r)] + kLanes - 1) / kLanes * kLanes;
      }
    if (!planar) {
      // Each thread's block needs two planes of its own (its neighbours read two planes of it).
      threads_ = int(std::min<long>(threads_, std::max(1L, (nz_ - 2) / 2)));
      halo_ = AlignedArray<T>(std::size_t(8 * threads_ * plane_));
      zero_ = AlignedArray<T>(std::size_t(plane_));
    } else {
      ct_ = AlignedArray<T>(cells);
      std::copy_n(c_.data(), cells, ct_.data());
    }
  }

  void advance(long steps, double dt, double dt_last) override {
    TeamBarrier barrier;
#pragma omp parallel num_threads(threads_)
    {
#pragma omp single
      barrier.reset(omp_get_num_threads());
      const int nt = omp_get_num_threads(), id = omp_get_thread_num();
      if (nz_ > 1) {
        Wavefront wf(*this, id, nt);
        for (long k = 0; k < steps; ++k) {
          wf.publish(k % 2);
          barrier.wait();
          wf.step(k % 2, weights(k, steps, dt, dt_last));
        }
      } else {
        for (long k = 0; k < steps; ++k) {
          const Weights<T> w = weights(k, steps, dt, dt_last);
          sweep2(id, nt, c_.data(), ct_.data(), w, false);
          barrier.wait();
          sweep2(id, nt, ct_.data(), c_.data(), w, true);
          barrier.wait();
        }
      }
    }
  }

  void gather(std::vector<double>& out) const override {
    for (std::size_t i : dynamic_) out[i] = double(c_[std::size_t(site_[i])]);
  }

  std::size_t interactions() const override { return interactions_; }

 private:
  Weights<T> weights(long k, long steps, double dt, double dt_last) const {
    return {T(w_[0]), T(w_[1]), T(w_[2]), T(k + 1 < steps ? dt : dt_last)};
  }

  // 2-D: predictor out = in + dt f(in) (in = C, out = C~), corrector out = (out + in + dt f(in)) / 2
  // (in = C~, out = C), each a full sweep; thread id of nt takes a contiguous block of rows.
  void sweep2(int id, int nt, const T* in, T* out, Weights<T> w, bool corrector) {
    const long rows = ny_ - 2;
    const T* dg = diag_.data();
    for (long y = 1 + rows * id / nt; y < 1 + rows * (id + 1) / nt; ++y) {
      const long o = stride_ * y;
      if (xe_[std::size_t(y)] > 0)
        updateRow2(in + o, stride_, dg + o, out + o, w, corrector, xb_[std::size_t(y)], xe_[std::size_t(y)]);
    }
  }

  // 3-D: one sweep per Heun step. Thread id owns planes [z0, z1) of C and walks them upwards: at
  // plane z it computes H, K of C on plane z+1, the predictor C~ on plane z, H, K of C~ on plane
  // z, and the corrector on plane z-1, which overwrites C there in place (no later work of this
  // step reads old C below z). The four passes are interleaved row by row, so each input row is
  // still in L1 when the next pass reads it; C~ and the sums live in per-thread rings of two or
  // three planes (L2). A step thus streams C in and out once and the diagonal once. At the
  // block's ends the thread recomputes C~ on the neighbours' edge planes from copies of their old
  // C that each thread publishes before the step (two planes per side, double-buffered by step
  // parity, so one barrier per step suffices). Every site's arithmetic is the same whichever
  // thread does it, so the result does not depend on the thread count.
  class Wavefront {
   public:
    Wavefront(LatticeStepper& s, int id, int nt)
        : s_(s), id_(id), nt_(nt), sx_(s.stride_), ny_(s.ny_), nz_(s.nz_), plane_(s.plane_),
          z0_(1 + (nz_ - 2) * id / nt), z1_(1 + (nz_ - 2) * (id + 1) / nt), ring_(std::size_t(12 * plane_)) {}

    // Copies this block's two bottom and two top planes of C (this step's input) for the neighbours.
    void publish(long parity) {
      if (id_ > 0) std::copy_n(c(z0_), 2 * plane_, halo(parity, id_, 0));
      if (id_ + 1 < nt_) std::copy_n(c(z1_ - 2), 2 * plane_, halo(parity, id_, 2));
    }

    void step(long parity, Weights<T> w) {
      parity_ = parity;
      w_ = w;
      const long zlo = z0_ - 1, zhi = z1_;  // predictor planes; correctors run on [z0, z1)
      for (long z = zlo - 1; z <= zlo; ++z)
        if (!padding(z))
          for (long y = 1; y < ny_ - 1; ++y) sumsC(z, y);
      for (long z = zlo; z <= zhi; ++z) {
        const bool next = !padding(z + 1), own = !padding(z), below = z > z0_;
        for (long y = 1; y < ny_; ++y) {
          if (y < ny_ - 1) {
            if (next) sumsC(z + 1, y);
            if (own) predict(z, y);
          }
          if (y > 1) {
            if (own) sumsCt(z, y - 1);
            if (below) correct(z - 1, y - 1);
          }
        }
      }
    }

   private:
    bool padding(long z) const { return z <= 0 || z >= nz_ - 1; }
    T* c(long z) const { return s_.c_.data() + plane_ * z; }
    T* halo(long parity, int id, int k) const { return s_.halo_.data() + plane_ * (4 * (2 * id + parity) + k); }
    // Old C of plane z: own planes and the padding from the state, the neighbours' from their copies.
    const T* in(long z) const {
      if (z < z0_ && z > 0) return halo(parity_, id_ - 1, int(z - z0_ + 4));
      if (z >= z1_ && z < nz_ - 1) return halo(parity_, id_ + 1, int(z - z1_));
      return c(z);
    }
    // Rings (plane z at slot z mod 2 or 3): H and K of C, C~, H and K of C~; zero on padding planes.
    T* slot(int first, int n, long z) const { return ring_.data() + plane_ * (first + z % n); }
    T* hc(long z) const { return padding(z) ? s_.zero_.data() : slot(0, 3, z); }
    T* kc(long z) const { return slot(3, 2, z); }
    T* ct(long z) const { return padding(z) ? s_.zero_.data() : slot(5, 2, z); }
    T* hct(long z) const { return padding(z) ? s_.zero_.data() : slot(7, 3, z); }
    T* kct(long z) const { return slot(10, 2, z); }

    void sumsC(long z, long y) const {
      const long o = sx_ * y;
      sumsRow(in(z) + o, sx_, hc(z) + o, kc(z) + o, w_, 0, sx_);
    }
    void sumsCt(long z, long y) const {
      const long o = sx_ * y;
      sumsRow(ct(z) + o, sx_, hct(z) + o, kct(z) + o, w_, 0, sx_);
    }
    // C~ on the whole row: held and empty sites keep C, rows without dynamic sites are copied.
    void predict(long z, long y) const {
      const long o = sx_ * y;
      if (s_.xe_[std::size_t(y + ny_ * z)] == 0)
        std::copy_n(in(z) + o, sx_, ct(z) + o);
      else
        updateRow3(hc(z - 1) + o, hc(z + 1) + o, kc(z) + o, in(z) + o, s_.diag_.data() + plane_ * z + o, ct(z) + o, w_,
                   false, 0, sx_);
    }
    // C(t + dt) in place on the row's dynamic range.
    void correct(long z, long y) const {
      const std::size_t r = std::size_t(y + ny_ * z);
      if (s_.xe_[r] == 0) return;
      const long o = sx_ * y;
      updateRow3(hct(z - 1) + o, hct(z + 1) + o, kct(z) + o, ct(z) + o, s_.diag_.data() + plane_ * z + o, c(z) + o, w_,
                 true, s_.xb_[r], s_.xe_[r]);
    }

    const LatticeStepper& s_;
    int id_, nt_;
    long sx_, ny_, nz_, plane_, z0_, z1_, parity_ = 0;
    Weights<T> w_{};
    AlignedArray<T> ring_;
  };

  long stride_ = 0, ny_ = 0, nz_ = 0, plane_ = 0;  // row stride, rows and planes (padding included)
  std::vector<long> site_;                                  // particle -> dense site
  std::vector<std::size_t> dynamic_;
  std::array<double, 3> w_;
  int threads_;
  AlignedArray<T> c_, diag_;  // dense sites; diag < 0 marks held, empty and padding sites
  AlignedArray<T> ct_;        // 2-D: C~ on the dense sites
  AlignedArray<T> halo_;      // 3-D: per thread and step parity, its two bottom and two top planes of C
  AlignedArray<T> zero_;      // 3-D: C~ and the sums on a padding plane
  std::vector<long> xb_, xe_;  // per row: x range of dynamic sites, whole vectors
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
  std::array<long, 3> n{1, 1, 1};
  for (int a = 0; a < p.dim; ++a) n[a] = hi[a] - lo[a] + 1;
  // A dense array far larger than the set (a sparse scatter of lattice particles) is not worth it.
  const double padded = double(n[0] + 8) * double(n[1] + 2) * double(p.dim == 3 ? n[2] + 2 : 1);
  if (padded > 64.0 * double(p.size()) + 1e6) return nullptr;
  std::vector<std::uint8_t> taken(std::size_t(n[0] * n[1] * n[2]), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int a = 0; a < 3; ++a) idx[i][a] -= lo[a];
    if (taken[std::size_t(idx[i][0] + n[0] * (idx[i][1] + n[1] * idx[i][2]))]++)
      return nullptr;  // two particles on one site: not a lattice set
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
  if (in.single_precision) return std::make_unique<LatticeStepper<float>>(in, idx, n, w, threads);
  return std::make_unique<LatticeStepper<double>>(in, idx, n, w, threads);
}

}  // namespace poresph::detail
