// The lattice fast path: when every particle sits on a site of the dx lattice and all share one
// volume and one diffusivity, the operator is a fixed-weight stencil on a dense array,
//   f_i = m_i (w1 S1_i + w2 S2_i + w3 S3_i - diag_i C_i),
// where S1, S2, S3 sum C over the face (r = dx), edge (sqrt 2 dx) and corner (sqrt 3 dx) neighbours,
// empty sites (solid) hold C = 0, diag_i sums the weights of the particles present around site i, and
// m_i = 1 on dynamic particles, 0 elsewhere (held particles keep their value). With h <= dx no pair
// beyond the 3^d cube interacts. Rows (y, z) are split statically over the threads and each site's
// sum has a fixed order, so the thread count does not change the result; x runs innermost, vectorised.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "poresph/kernel.hpp"
#include "sph_operator.hpp"
#include "stepper.hpp"

namespace poresph::detail {

namespace {

class LatticeStepper final : public Stepper {
 public:
  LatticeStepper(const StepperInput& in, std::array<long, 3> dims, std::vector<long> site, std::array<double, 3> w,
                 int threads)
      : dims_(dims), site_(std::move(site)), w_(w), threads_(threads) {
    const ParticleSet& p = *in.particles;
    const std::size_t cells = std::size_t(dims[0] * dims[1] * dims[2]);
    c_.assign(cells, 0.0);
    ct_.assign(cells, 0.0);
    diag_.assign(cells, 0.0);
    mask_.assign(cells, 0.0);
    std::vector<std::uint8_t> present(cells, 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      c_[std::size_t(site_[i])] = (*in.c)[i];
      present[std::size_t(site_[i])] = 1;
      if ((*in.dynamic)[i]) {
        mask_[std::size_t(site_[i])] = 1.0;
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
      diag_[std::size_t(s)] = d;
    }
  }

  void step(double dt) override {
    sweep(c_.data(), ct_.data(), dt, false);
    sweep(ct_.data(), c_.data(), dt, true);
  }

  void gather(std::vector<double>& out) const override {
    for (std::size_t i : dynamic_) out[i] = c_[std::size_t(site_[i])];
  }

  std::size_t interactions() const override { return interactions_; }

 private:
  // Predictor: out = in + dt f(in) (in = C, out = C~). Corrector: out = (out + in + dt f(in)) / 2
  // (in = C~, out = C).
  void sweep(const double* in, double* out, double dt, bool corrector) {
    const long nx = dims_[0], ny = dims_[1], nz = dims_[2];
    const bool three = nz > 1;
    const long zlo = three ? 1 : 0, zhi = three ? nz - 1 : 1;
    const long rows_y = ny - 2, rows = rows_y * (zhi - zlo);
    const double w1 = w_[0], w2 = w_[1], w3 = w_[2];
    const double* diag = diag_.data();
    const double* mask = mask_.data();
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (long row = 0; row < rows; ++row) {
      const long y = 1 + row % rows_y, z = zlo + row / rows_y;
      const long o = nx * (y + ny * z);
      const double* c = in + o;
      const double* n = in + o - nx;  // y - 1
      const double* s = in + o + nx;  // y + 1
      const double* dg = diag + o;
      const double* m = mask + o;
      double* out_row = out + o;
      if (three) {
        const long pz = nx * ny;
        const double* b = c - pz;  // z - 1
        const double* t = c + pz;  // z + 1
        const double* bn = b - nx;
        const double* bs = b + nx;
        const double* tn = t - nx;
        const double* ts = t + nx;
#pragma omp simd
        for (long x = 1; x < nx - 1; ++x) {
          const double face = (c[x - 1] + c[x + 1]) + (n[x] + s[x]) + (b[x] + t[x]);
          const double edge = (n[x - 1] + n[x + 1]) + (s[x - 1] + s[x + 1]) + (b[x - 1] + b[x + 1]) +
                              (t[x - 1] + t[x + 1]) + (bn[x] + bs[x]) + (tn[x] + ts[x]);
          const double corner = (bn[x - 1] + bn[x + 1]) + (bs[x - 1] + bs[x + 1]) + (tn[x - 1] + tn[x + 1]) +
                                (ts[x - 1] + ts[x + 1]);
          const double f = m[x] * (w1 * face + w2 * edge + w3 * corner - dg[x] * c[x]);
          out_row[x] = corrector ? 0.5 * (out_row[x] + c[x] + dt * f) : c[x] + dt * f;
        }
      } else {
#pragma omp simd
        for (long x = 1; x < nx - 1; ++x) {
          const double face = (c[x - 1] + c[x + 1]) + (n[x] + s[x]);
          const double diagonal = (n[x - 1] + n[x + 1]) + (s[x - 1] + s[x + 1]);
          const double f = m[x] * (w1 * face + w2 * diagonal - dg[x] * c[x]);
          out_row[x] = corrector ? 0.5 * (out_row[x] + c[x] + dt * f) : c[x] + dt * f;
        }
      }
    }
  }

  std::array<long, 3> dims_;
  std::vector<long> site_;  // particle -> dense site
  std::vector<std::size_t> dynamic_;
  std::array<double, 3> w_;
  int threads_;
  std::vector<double> c_, ct_, diag_, mask_;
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
  return std::make_unique<LatticeStepper>(in, dims, std::move(site), w, threadsFor(p.size(), in.threads));
}

}  // namespace poresph::detail
