// detectLattice: two passes over the positions (bounds, then site indices) so that no per-axis
// index array is kept: at 8 x 10^6 particles that saves 200 MB.
#include "discretisation/lattice_detect.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/parallel.hpp"
#include "poresph/kernel.hpp"

namespace poresph::detail {

std::array<double, 3> latticePairWeights(int dim, double dx, double h, double volume, double D) {
  // K = pairDiffusivity(D, D) = 2 D; pairs at r >= 2h do not interact (as in the cell list).
  const CubicSpline kernel(dim, h);
  const double lim = kernel.support() * (1.0 - kSupportTolerance);
  std::array<double, 3> w{0, 0, 0};
  for (int cls = 1; cls <= 3; ++cls) {
    const double r = std::sqrt(double(cls)) * dx;
    if (r * r < lim * lim) w[std::size_t(cls - 1)] = volume * pairDiffusivity(D, D) * kernel.F(r);
  }
  return w;
}

std::optional<LatticeGrid> detectLattice(const ParticleSet& p, double h, double D_e, const std::array<bool, 3>& wrap,
                                         const std::array<bool, 3>& mirror, int threads) {
  const double dx = p.dx;
  if (p.size() == 0 || h > dx * (1.0 + 1e-12)) return std::nullopt;  // the stencil would reach beyond the 3^d cube
  const double v0 = p.volume[0], d0 = p.diffusivity[0];
  auto index = [&](std::size_t i, int a, long& k) {
    const double u = (p.position[i][a] - p.lo[a]) / dx - 0.5;
    const double r = std::round(u);
    k = long(r);
    return std::abs(u - r) <= 1e-6;
  };
  const long n = long(p.size());
  const int nt = threadsFor(p.size(), threads);
  std::array<long, 3> lo{0, 0, 0}, hi{0, 0, 0};
  for (int a = 0; a < p.dim; ++a) {
    lo[std::size_t(a)] = std::numeric_limits<long>::max();
    hi[std::size_t(a)] = std::numeric_limits<long>::min();
  }
  bool lattice = true;
#pragma omp parallel num_threads(nt)
  {
    std::array<long, 3> tlo = lo, thi = hi;
    bool tok = true;
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      if (!tok) continue;
      const std::size_t q = std::size_t(i);
      if (std::abs(p.volume[q] - v0) > 1e-12 * v0 || p.diffusivity[q] != d0) tok = false;
      for (int a = 0; a < p.dim && tok; ++a) {
        long k = 0;
        if (!index(q, a, k)) tok = false;
        tlo[std::size_t(a)] = std::min(tlo[std::size_t(a)], k);
        thi[std::size_t(a)] = std::max(thi[std::size_t(a)], k);
      }
    }
#pragma omp critical
    {
      lattice = lattice && tok;
      for (int a = 0; a < p.dim; ++a) {
        lo[std::size_t(a)] = std::min(lo[std::size_t(a)], tlo[std::size_t(a)]);
        hi[std::size_t(a)] = std::max(hi[std::size_t(a)], thi[std::size_t(a)]);
      }
    }
  }
  if (!lattice) return std::nullopt;
  LatticeGrid g;
  g.wrap = wrap;
  g.mirror = mirror;
  for (int a = 0; a < p.dim; ++a) {
    if (wrap[std::size_t(a)] || mirror[std::size_t(a)]) {  // the box is the column: its sites 0 .. N-1
      const long na = std::lround((p.hi[a] - p.lo[a]) / dx);
      if (lo[a] < 0 || hi[a] >= na) return std::nullopt;  // not the column's own lattice
      lo[a] = 0;
      hi[a] = na - 1;
    }
    lo[a] -= 1;
    g.dims[a] = hi[a] - lo[a] + 2;
  }
  if (double(g.dims[0]) * double(g.dims[1]) * double(g.dims[2]) > 64.0 * double(p.size()) + 1e6) return std::nullopt;
  g.site.resize(p.size());
#pragma omp parallel for num_threads(nt) schedule(static)
  for (long i = 0; i < n; ++i) {
    std::array<long, 3> k{0, 0, 0};
    for (int a = 0; a < p.dim; ++a) {
      index(std::size_t(i), a, k[a]);
      k[a] -= lo[a];
    }
    g.site[std::size_t(i)] = k[0] + g.dims[0] * (k[1] + g.dims[1] * k[2]);
  }
  std::vector<std::uint8_t> taken(g.sites(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Two particles on one site double its volume and mass in every sum: no answer is right.
    if (taken[std::size_t(g.site[i])]++) {
      std::size_t first = 0;
      while (g.site[first] != g.site[i]) ++first;
      throw std::invalid_argument("particles " + std::to_string(first) + " and " + std::to_string(i) +
                                  " sit on the same lattice site (a particle set listed twice?)");
    }
  }
  g.w = latticePairWeights(p.dim, dx, h, v0, D_e * d0);
  g.volume = v0;
  g.diffusivity = d0;
  return g;
}

}  // namespace poresph::detail
