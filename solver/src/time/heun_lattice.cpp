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
// Periodic or mirrored x or y (the lateral faces of a column along z; the 2-D plane): the padding
// sites are ghosts holding the opposite face's values (periodic) or their neighbours' (mirror),
// refilled whenever a plane of C or C~ is complete, so the kernels run unchanged. With ghosts in
// x, each row keeps its own left ghost at x = 0 (real sites at 1 .. nx), so that no ghost lives
// in another row's or ring slot's memory.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <omp.h>

#include "common/parallel.hpp"
#include "common/team_barrier.hpp"
#include "discretisation/lattice_detect.hpp"
#include "poresph/stencil.hpp"
#include "time/stepper.hpp"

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
  explicit AlignedArray(std::size_t n) {
    const std::size_t bytes = (n + 2 * kGuard) * sizeof(T);
    void* p = std::aligned_alloc(kVectorBytes, (bytes + kVectorBytes - 1) / kVectorBytes * kVectorBytes);
    if (!p) throw std::bad_alloc();
    mem_.reset(static_cast<T*>(p));
    std::fill_n(mem_.get(), n + 2 * kGuard, T(0));
  }
  T* data() const { return mem_.get() + kGuard; }
  T& operator[](std::size_t i) const { return data()[i]; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> mem_;
};

template <class T>
struct Weights {
  T w1, w2, w3, dt;
};

// Per site, instead of its diagonal: the numbers of present face, edge and corner neighbours
// (bits 0-2, 3-6, 7-10), or kHeld for held, empty and padding sites. Four bytes instead of eight
// a site (less traffic: 8 % faster on two threads), and the diagonal w1 n1 + w2 n2 + w3 n3 costs
// a few integer operations. (Two-byte codes defeat GCC 12's vectoriser: 2 x slower.)
using Code = std::int32_t;
constexpr Code kHeld = 0x8000;

template <class T>
inline __attribute__((always_inline)) T diagonal(Code k, Weights<T> w) {
  return w.w1 * T(k & 7) + (w.w2 * T((k >> 3) & 15) + w.w3 * T((k >> 7) & 15));
}

// Kernels inlined into the cloned functions below. sumsRows: H and K of rows of a plane;
// updateRow3 (over x in [x0, x1)): the 3-D predictor (out = C + dt f) or corrector
// (out = (out + C~ + dt f(C~)) / 2) from H of the planes below and above and K of the own plane;
// updateRow2: the 2-D 9-point update. Held and empty sites (code kHeld) get f = 0 and so keep
// their value exactly.
#define PORESPH_INLINE inline __attribute__((always_inline))

// H and K of the rows [a, b) of plane c from column x on, walked by columns of NC vectors: each
// row's C and pair sum q = c[x-1] + c[x+1] are loaded once and kept in registers for the two rows
// after it, and the x neighbours are shifted in from the aligned vectors beside the group, so a
// vector costs (NC + 2) / NC aligned loads and two stores. (Unaligned loads of the neighbours
// cross a cache line each: with them, one column at a time, a step took 12 % longer than four
// columns with shifts.) The vector extension types spell the walk out: GCC does not vectorise
// it from scalar loops.
template <int NC, class T>
PORESPH_INLINE void sumsColumns(const T* __restrict c, long sx, T* __restrict H, T* __restrict K, Weights<T> w,
                                long a, long b, long x) {
  typedef T V __attribute__((vector_size(kVectorBytes)));
  using E = std::conditional_t<sizeof(T) == 8, std::int64_t, std::int32_t>;
  typedef E I __attribute__((vector_size(kVectorBytes)));
  constexpr long lanes = long(kVectorBytes / sizeof(T));
  // The value goes out by reference, since returning a 64-byte vector from a function not
  // compiled for AVX-512 changes the ABI.
  const auto load = [](V& v, const T* p) { std::memcpy(&v, p, sizeof v); };
  I lm, rm;
  for (long i = 0; i < lanes; ++i) lm[i] = lanes - 1 + i, rm[i] = i + 1;
  // One row of the NC columns: C and q, the x neighbours shifted in from aligned loads.
  const auto row = [&](V (&cv)[NC], V (&q)[NC], const T* p) {
    V l, r;
    load(l, p - lanes);
#pragma GCC unroll 8
    for (int i = 0; i < NC; ++i) load(cv[i], p + i * lanes);
    load(r, p + NC * lanes);
#pragma GCC unroll 8
    for (int i = 0; i < NC; ++i) {
      const V& left = i == 0 ? l : cv[i - 1];
      const V& right = i + 1 == NC ? r : cv[i + 1];
      q[i] = __builtin_shuffle(left, cv[i], lm) + __builtin_shuffle(cv[i], right, rm);
    }
  };
  const T* col = c + x;
  V cm[NC], c0[NC], qm[NC], q0[NC];
  row(cm, qm, col + sx * (a - 1));
  row(c0, q0, col + sx * a);
  for (long y = a; y < b; ++y) {
    V cp[NC], qp[NC];
    row(cp, qp, col + sx * (y + 1));
#pragma GCC unroll 8
    for (int i = 0; i < NC; ++i) {
      const V p1 = q0[i] + (cm[i] + cp[i]), p2 = qm[i] + qp[i];
      const V h = w.w1 * c0[i] + (w.w2 * p1 + w.w3 * p2), k = w.w1 * p1 + w.w2 * p2;
      std::memcpy(H + sx * y + x + i * lanes, &h, sizeof h);
      std::memcpy(K + sx * y + x + i * lanes, &k, sizeof k);
      cm[i] = c0[i], c0[i] = cp[i], qm[i] = q0[i], q0[i] = qp[i];
    }
  }
}

// H and K of the rows [a, b) of plane c.
template <class T>
PORESPH_INLINE void sumsRows(const T* __restrict c, long sx, T* __restrict H, T* __restrict K, Weights<T> w, long a,
                             long b) {
  constexpr int kColumns = 4;  // 2 and 8 (register spills) were slower
  constexpr long lanes = long(kVectorBytes / sizeof(T));
  long x = 0;
  for (; x + kColumns * lanes <= sx; x += kColumns * lanes) sumsColumns<kColumns>(c, sx, H, K, w, a, b, x);
  for (; x < sx; x += lanes) sumsColumns<1>(c, sx, H, K, w, a, b, x);
}

template <class T>
PORESPH_INLINE void updateRow3(const T* __restrict hb, const T* __restrict ht, const T* __restrict k,
                               const T* __restrict c, const Code* __restrict dg, T* __restrict out, Weights<T> w,
                               bool corrector, long x0, long x1) {
  if (corrector) {
#pragma omp simd
    for (long x = x0; x < x1; ++x) {
      const Code code = dg[x];
      const T g = (k[x] + (hb[x] + ht[x])) - diagonal(code, w) * c[x];
      const T f = T(1 - (code >> 15)) * g;  // 0 on held sites (kHeld is bit 15)
      out[x] = T(0.5) * (out[x] + c[x] + w.dt * f);
    }
  } else {
#pragma omp simd
    for (long x = x0; x < x1; ++x) {
      const Code code = dg[x];
      const T g = (k[x] + (hb[x] + ht[x])) - diagonal(code, w) * c[x];
      const T f = T(1 - (code >> 15)) * g;  // 0 on held sites (kHeld is bit 15)
      out[x] = c[x] + w.dt * f;
    }
  }
}

// Ghosts of periodic or mirrored faces (see the layout above): row ghosts x = 0 and gx - 1 from
// the opposite real sites (periodic) or their neighbours (mirror), then whole ghost rows 0 and
// ny - 1 the same way.
enum class Face : std::uint8_t { Wall, Periodic, Mirror };

template <class A>
PORESPH_INLINE void fillRowGhosts(A* row, long gx, Face f) {
  const bool periodic = f == Face::Periodic;
  row[0] = row[periodic ? gx - 2 : 1];
  row[gx - 1] = row[periodic ? 1 : gx - 2];
}

template <class A>
PORESPH_INLINE void fillPlaneGhosts(A* plane, long sx, long ny, long gx, Face fx, Face fy) {
  if (fx != Face::Wall)
    for (long y = 0; y < ny; ++y) fillRowGhosts(plane + sx * y, gx, fx);
  if (fy != Face::Wall) {
    const bool periodic = fy == Face::Periodic;
    std::copy_n(plane + sx * (periodic ? ny - 2 : 1), sx, plane);
    std::copy_n(plane + sx * (periodic ? 1 : ny - 2), sx, plane + sx * (ny - 1));
  }
}

/// One plane step of the 3-D wavefront (see LatticeStepper::Wavefront): sums of C on the plane
/// above, the predictor on the own plane and the sums of its C~, the corrector on the plane below,
/// interleaved by chunks of rows. A null pointer skips a pass (padding planes, the block's ends).
template <class T>
struct PlaneStep {
  long sx, ny;
  Weights<T> w;
  const T* cn;  // C above -> its H, K
  T *hn, *kn;
  const T *hb, *k, *c;  // predictor: H below (H above is hn), K, C, codes -> C~
  const Code* dg;
  T* ct;
  bool copy;       // the own plane has no dynamic site: C~ = C
  T *hct, *kct;    // H, K of C~ (null: not needed)
  const T *qb, *qa, *qk, *qc;  // corrector: H of C~ below and above, K, C~, codes -> C in place
  const Code* qdg;
  T* out;
  long gx;         // periodic or mirrored faces: the row's sites with their ghosts,
  Face fx, fy;     // and the faces in x and y (C~ and C get their ghosts here)
};

// Rows per chunk of the interleaved passes: long enough loops to amortise their set-up, short
// enough that the chunk's rows of all the arrays stay in L1.
constexpr long kChunkRows = 8;

template <class T>
PORESPH_INLINE void predictRows(const PlaneStep<T>& p, long a, long b) {
  const long o = p.sx * a, n = p.sx * (b - a);
  if (p.copy)
    std::copy_n(p.c + o, n, p.ct + o);
  else
    updateRow3(p.hb + o, p.hn + o, p.k + o, p.c + o, p.dg + o, p.ct + o, p.w, false, 0, n);
  if (p.fx != Face::Wall)
    for (long y = a; y < b; ++y) fillRowGhosts(p.ct + p.sx * y, p.gx, p.fx);
}

template <class T>
PORESPH_INLINE void planeStepImpl(const PlaneStep<T>& p) {
  const long sx = p.sx, last = p.ny - 1;  // rows [1, last) are computed
  const bool ends_first = p.ct && p.fy != Face::Wall;
  if (ends_first) {
    // C~'s ghost rows before the interleaved passes read them: its first and last real rows now,
    // so the loop below leaves them out.
    if (p.cn) sumsRows(p.cn, sx, p.hn, p.kn, p.w, 1, 2);
    predictRows(p, 1, 2);
    if (last - 1 > 1) {
      if (p.cn) sumsRows(p.cn, sx, p.hn, p.kn, p.w, last - 1, last);
      predictRows(p, last - 1, last);
    }
    const bool periodic = p.fy == Face::Periodic;
    std::copy_n(p.ct + sx * (periodic ? last - 1 : 1), sx, p.ct);
    std::copy_n(p.ct + sx * (periodic ? 1 : last - 1), sx, p.ct + sx * last);
  }
  for (long a = 1; a < last; a += kChunkRows) {
    // Rows [a, b) of the plane above and the own plane, then the lagging rows [la, lb) of C~'s
    // sums and the corrector (row y needs C~ of row y + 1). Each pass is one loop over the rows'
    // sites, padding included: held and empty sites keep their value through the same arithmetic.
    const long b = std::min(a + kChunkRows, last), la = std::max(1L, a - 1), lb = b == last ? last : b - 1;
    const long lo = sx * la, ln = sx * (lb - la);
    const long pa = ends_first ? std::max(a, 2L) : a, pb = ends_first ? std::min(b, last - 1) : b;
    if (p.cn && pb > pa) sumsRows(p.cn, sx, p.hn, p.kn, p.w, pa, pb);
    if (p.ct && pb > pa) predictRows(p, pa, pb);
    if (p.hct) sumsRows(p.ct, sx, p.hct, p.kct, p.w, la, lb);
    if (p.out) updateRow3(p.qb + lo, p.qa + lo, p.qk + lo, p.qc + lo, p.qdg + lo, p.out + lo, p.w, true, 0, ln);
  }
  if (p.out) fillPlaneGhosts(p.out, sx, p.ny, p.gx, p.fx, p.fy);
}

template <class T>
PORESPH_INLINE void updateRow2(const T* __restrict c, long py, const Code* __restrict dg, T* __restrict out,
                               Weights<T> w, bool corrector, long x0, long x1) {
  const T *n = c - py, *s = c + py;
#pragma omp simd
  for (long x = x0; x < x1; ++x) {
    const T face = (c[x - 1] + c[x + 1]) + (n[x] + s[x]);
    const T diagonal = (n[x - 1] + n[x + 1]) + (s[x - 1] + s[x + 1]);
    const Code code = dg[x];
    const T g = w.w1 * face + w.w2 * diagonal - poresph::detail::diagonal(code, w) * c[x];
    const T f = T(1 - (code >> 15)) * g;
    out[x] = corrector ? T(0.5) * (out[x] + c[x] + w.dt * f) : c[x] + w.dt * f;
  }
}

// The cloned entry points: compiled for AVX-512, AVX2 and the baseline and chosen at load time,
// so the portable build still runs the widest vectors the CPU has. The AVX-512 clone contracts
// a * b + c into FMAs and the others do not, so clones differ in the last bits; one machine always
// runs the same clone, and every site's arithmetic is the same whichever thread computes it.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define PORESPH_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PORESPH_CLONES
#endif

#define PORESPH_CLONED_KERNELS(T) \
PORESPH_CLONES void planeStep(const PlaneStep<T>& p) { planeStepImpl(p); } \
PORESPH_CLONES void rowUpdate2(const T* c, long py, const Code* dg, T* out, Weights<T> w, bool corrector, long x0, \
                               long x1) { \
  updateRow2(c, py, dg, out, w, corrector, x0, x1); \
}

PORESPH_CLONED_KERNELS(double)
PORESPH_CLONED_KERNELS(float)

template <class T>
class LatticeStepper final : public Stepper {
  static constexpr long kLanes = long(kVectorBytes / sizeof(T));

 public:
  /// Starts from c on the unknowns and holds every other particle at its c. The discretisation's
  /// dense box (lattice_detect.hpp) is rebased onto this stepper's padded rows.
  LatticeStepper(const Discretisation& d, const std::vector<double>& c, int threads)
      : w_(d.lattice()->w), threads_(threads) {
    const ParticleSet& p = d.particles();
    const LatticeGrid& grid = *d.lattice();
    const long gx = grid.dims[0], gy = grid.dims[1];
    const bool planar = grid.dims[2] == 1;
    if ((grid.wrap[2] || grid.mirror[2]) && !planar)
      throw std::logic_error("LatticeStepper: the stencil has periodic or mirrored faces in x and y only");
    for (std::size_t a = 0; a < 2; ++a)
      face_[a] = grid.wrap[a] ? Face::Periodic : grid.mirror[a] ? Face::Mirror : Face::Wall;
    gx_ = gx;
    // At least one padding site per row; two with ghosts in x (each row's own).
    const long shift = face_[0] == Face::Wall ? 1 : 0;  // real x = 0 is the box's x = 1 without
    stride_ = (gx - shift + kLanes - 1) / kLanes * kLanes;
    ny_ = gy;
    nz_ = grid.dims[2];
    plane_ = stride_ * ny_;
    const std::size_t cells = std::size_t(plane_ * nz_);
    // The box pads x on both sides; here x = 0 is the first real site and the row's tail pads it.
    site_ = grid.site;
    for (std::int64_t& s : site_) s = s % gx - shift + stride_ * (s / gx);
    c_ = AlignedArray<T>(cells);
    code_ = AlignedArray<Code>(cells);
    std::fill_n(code_.data(), cells, kHeld);
    std::vector<std::uint8_t> present(cells, 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      c_[std::size_t(site_[i])] = T(c[i]);
      present[std::size_t(site_[i])] = 1;
      if (d.unknowns()[i]) dynamic_.push_back(i);
    }
    if (ghosts())
      for (long z = 0; z < nz_; ++z) {
        fillPlaneGhosts(c_.data() + plane_ * z, stride_, ny_, gx_, face_[0], face_[1]);
        fillPlaneGhosts(present.data() + plane_ * z, stride_, ny_, gx_, face_[0], face_[1]);
      }
    const std::vector<StencilOffset> stencil = interactionStencil(planar ? 2 : 3, 1.0);  // h <= dx: the 3^d cube
    for (std::size_t i : dynamic_) {
      const long s = site_[i];
      std::array<int, 3> count{0, 0, 0};
      for (const StencilOffset& o : stencil) {
        if (w_[std::size_t(o.r2 - 1)] == 0.0) continue;
        const long j = s + o.d[0] + stride_ * (o.d[1] + ny_ * o.d[2]);  // a 2-D corner may fall off the array
        if (j >= 0 && j < long(cells) && present[std::size_t(j)]) {
          ++count[std::size_t(o.r2 - 1)];
          ++interactions_;
        }
      }
      code_[std::size_t(s)] = Code(count[0] | count[1] << 3 | count[2] << 7);
    }
    if (!planar) {
      dynamic_plane_.assign(std::size_t(nz_), 0);
      for (std::size_t i : dynamic_) dynamic_plane_[std::size_t(site_[i] / plane_)] = 1;
      // Each thread's block needs two planes of its own (its neighbours read two planes of it).
      threads_ = int(std::min<long>(threads_, std::max(1L, (nz_ - 2) / 2)));
      halo_ = AlignedArray<T>(std::size_t(8 * threads_ * plane_));
      zero_ = AlignedArray<T>(std::size_t(plane_));
      return;
    }
    ct_ = AlignedArray<T>(cells);
    std::copy_n(c_.data(), cells, ct_.data());
    // 2-D: per row, the x range holding dynamic sites, widened to whole vectors; rows without any
    // are skipped (their sites are held or empty and keep their value).
    xb_.assign(std::size_t(ny_), 0);
    xe_.assign(std::size_t(ny_), 0);
    for (std::size_t i : dynamic_) {
      const long s = site_[i], x = s % stride_, r = s / stride_;
      long& b = xb_[std::size_t(r)];
      long& e = xe_[std::size_t(r)];
      if (e == 0) b = x, e = x + 1;
      b = std::min(b, x);
      e = std::max(e, x + 1);
    }
    for (long r = 0; r < ny_; ++r)
      if (xe_[std::size_t(r)] > 0) {
        xb_[std::size_t(r)] = xb_[std::size_t(r)] / kLanes * kLanes;
        xe_[std::size_t(r)] = (xe_[std::size_t(r)] + kLanes - 1) / kLanes * kLanes;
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
        // A completed half step's ghosts, before the other half step reads them.
        const auto refill = [&](T* a) {
          if (!ghosts()) return;
          if (id == 0) fillPlaneGhosts(a, stride_, ny_, gx_, face_[0], face_[1]);
          barrier.wait();
        };
        for (long k = 0; k < steps; ++k) {
          const Weights<T> w = weights(k, steps, dt, dt_last);
          sweep2(id, nt, c_.data(), ct_.data(), w, false);
          barrier.wait();
          refill(ct_.data());
          sweep2(id, nt, ct_.data(), c_.data(), w, true);
          barrier.wait();
          refill(c_.data());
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
    const Code* dg = code_.data();
    for (long y = 1 + rows * id / nt; y < 1 + rows * (id + 1) / nt; ++y) {
      const long o = stride_ * y;
      if (xe_[std::size_t(y)] > 0)
        rowUpdate2(in + o, stride_, dg + o, out + o, w, corrector, xb_[std::size_t(y)], xe_[std::size_t(y)]);
    }
  }

  // 3-D: one sweep per Heun step. Thread id owns planes [z0, z1) of C and walks them upwards: at
  // plane z it computes H, K of C on plane z+1, the predictor C~ on plane z, H, K of C~ on plane
  // z, and the corrector on plane z-1, which overwrites C there in place (no later work of this
  // step reads old C below z). The four passes are interleaved by chunks of rows, so each input
  // row is still in L1 when the next pass reads it; C~ and the sums live in per-thread rings of
  // two or three planes (L2). A step thus streams C in and out once and the codes once. At the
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
      const long zlo = z0_ - 1, zhi = z1_;  // predictor planes; correctors run on [z0, z1)
      // Sums of C on the two planes below the first predictor plane (through the same cloned
      // kernel as the wavefront, so that the neighbour computing these planes gets the same bits).
      for (long z = zlo - 1; z <= zlo; ++z)
        if (needed(z)) {
          PlaneStep<T> p{};
          p.sx = sx_, p.ny = ny_, p.w = w;
          p.gx = s_.gx_, p.fx = s_.face_[0], p.fy = s_.face_[1];
          p.cn = in(z), p.hn = hc(z), p.kn = kc(z);
          planeStep(p);
        }
      // Planes without dynamic sites (the boundary layers) need no corrector, a copy for C~
      // and, away from dynamic planes, nothing at all.
      for (long z = zlo; z <= zhi; ++z) {
        PlaneStep<T> p{};
        p.sx = sx_, p.ny = ny_, p.w = w;
        p.gx = s_.gx_, p.fx = s_.face_[0], p.fy = s_.face_[1];
        if (needed(z + 1)) p.cn = in(z + 1), p.hn = hc(z + 1), p.kn = kc(z + 1);
        if (needed(z)) {
          p.hb = hc(z - 1), p.hn = hc(z + 1), p.k = kc(z), p.c = in(z), p.dg = dg(z), p.ct = ct(z);
          p.copy = !dynamic(z);
          p.hct = hct(z), p.kct = kct(z);
        }
        if (z > z0_ && dynamic(z - 1)) {
          p.qb = hct(z - 2), p.qa = hct(z), p.qk = kct(z - 1), p.qc = ct(z - 1), p.qdg = dg(z - 1), p.out = c(z - 1);
        }
        planeStep(p);
      }
    }

   private:
    bool padding(long z) const { return z <= 0 || z >= nz_ - 1; }
    bool dynamic(long z) const { return !padding(z) && s_.dynamic_plane_[std::size_t(z)]; }
    // Sums of C and C~ on plane z are read by the stages of planes z-1 .. z+1.
    bool needed(long z) const { return !padding(z) && (dynamic(z - 1) || dynamic(z) || dynamic(z + 1)); }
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

    const Code* dg(long z) const { return s_.code_.data() + plane_ * z; }

    const LatticeStepper& s_;
    int id_, nt_;
    long sx_, ny_, nz_, plane_, z0_, z1_, parity_ = 0;
    AlignedArray<T> ring_;
  };

  long stride_ = 0, ny_ = 0, nz_ = 0, plane_ = 0;  // row stride, rows and planes (padding included)
  long gx_ = 0;                                      // the box's sites per row, padding included
  std::array<Face, 2> face_{Face::Wall, Face::Wall};  // x, y: ghosts in the padding unless walls
  bool ghosts() const { return face_[0] != Face::Wall || face_[1] != Face::Wall; }
  std::vector<std::int64_t> site_;                          // particle -> dense site
  std::vector<std::size_t> dynamic_;
  std::array<double, 3> w_;
  int threads_;
  AlignedArray<T> c_;         // dense sites
  AlignedArray<Code> code_;   // dense sites: neighbour counts, or kHeld
  AlignedArray<T> ct_;        // 2-D: C~ on the dense sites
  AlignedArray<T> halo_;      // 3-D: per thread and step parity, its two bottom and two top planes of C
  AlignedArray<T> zero_;      // 3-D: C~ and the sums on a padding plane
  std::vector<std::uint8_t> dynamic_plane_;  // 3-D: planes holding dynamic sites
  std::vector<long> xb_, xe_;  // 2-D, per row: x range of dynamic sites, whole vectors
  std::size_t interactions_ = 0;
};

}  // namespace

std::unique_ptr<Stepper> makeLatticeStepper(const Discretisation& d, const std::vector<double>& c,
                                           bool single_precision) {
  if (single_precision) return std::make_unique<LatticeStepper<float>>(d, c, d.threads());
  return std::make_unique<LatticeStepper<double>>(d, c, d.threads());
}

}  // namespace poresph::detail
