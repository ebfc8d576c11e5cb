#pragma once
// Cell-list neighbour search for arbitrary particle positions (2-D or 3-D).
// Cells have edge >= cutoff, so the neighbours of a particle lie in its own and the 3^d adjacent
// cells. Particles are kept sorted by cell (a counting sort), which also gives a cache-friendly
// order for the operator's unknowns. Queries are read-only, so rows can be scanned in parallel;
// the order in which a row's neighbours are visited depends only on the positions.
// Periodic axes (Wrap) are searched across the faces with the minimum-image displacement; the
// period must then be at least twice the cutoff, so that no pair interacts through two images
// (the Discretisation refuses shorter ones).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "poresph/kernel.hpp"
#include "poresph/particle_set.hpp"

namespace poresph::detail {

/// The faces a neighbour search reaches across: period[a] > 0 wraps axis a, whose positions lie
/// in [lo[a], lo[a] + period[a]]; mirror[a] reflects the neighbours near the faces lo[a] and
/// hi[a] into images beyond them (an image of the particle itself is left out: it carries no flux).
struct Wrap {
  std::array<double, 3> period{0, 0, 0};
  std::array<bool, 3> mirror{false, false, false};
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
};

/// The Wrap of a particle set's box: `periodic` axes wrapped, `mirrored` ones reflected.
inline Wrap wrapOf(const ParticleSet& p, const std::array<bool, 3>& periodic,
                   const std::array<bool, 3>& mirrored = {false, false, false}) {
  Wrap w;
  w.lo = p.lo;
  w.hi = p.hi;
  for (int a = 0; a < p.dim; ++a) {
    if (periodic[std::size_t(a)]) w.period[std::size_t(a)] = p.hi[a] - p.lo[a];
    w.mirror[std::size_t(a)] = mirrored[std::size_t(a)];
  }
  return w;
}

class CellList {
 public:
  /// Pairs with 0 < r < cutoff (1 - kSupportTolerance) are neighbours.
  CellList(const std::vector<Vec3>& position, int dim, double cutoff, const Wrap& wrap = {});

  /// Particle indices in cell order (the counting-sort permutation).
  const std::vector<std::size_t>& order() const { return order_; }

  /// Calls f(j, d, r) for every neighbour j of particle i, d = x_j - x_i, r = |d|.
  template <class Fn>
  void forEachNeighbour(std::size_t i, Fn&& f) const {
    const Vec3& xi = (*pos_)[i];
    std::array<long, 3> c{0, 0, 0}, lo{0, 0, 0}, hi{0, 0, 0};
    for (int a = 0; a < dim_; ++a) {
      c[a] = cellCoord(xi[a], a);
      if (period_[a] > 0.0 && n_[a] < 3) {  // every cell is adjacent: visit each once
        lo[a] = 0;
        hi[a] = n_[a] - 1;
      } else if (period_[a] > 0.0) {
        lo[a] = c[a] - 1;
        hi[a] = c[a] + 1;
      } else {
        lo[a] = std::max(0L, c[a] - 1);
        hi[a] = std::min(n_[a] - 1, c[a] + 1);
      }
    }
    // Reflections: per mirrored axis, none (0) and the faces the particle is near (1: lo, 2: hi).
    std::array<int, 3> faces{1, 1, 1};
    for (int a = 0; a < dim_; ++a)
      if (mirror_[a]) faces[a] = 1 + (xi[a] - lo_[a] < reach_) + (hi_[a] - xi[a] < reach_);
    auto wrapped = [&](long k, int a) { return k < 0 ? k + n_[a] : k >= n_[a] ? k - n_[a] : k; };
    for (int fz = 0; fz < faces[2]; ++fz)
      for (int fy = 0; fy < faces[1]; ++fy)
        for (int fx = 0; fx < faces[0]; ++fx) {
          const std::array<int, 3> face{fx, fy, fz};
          const bool image = fx || fy || fz;
          for (long zc = lo[2]; zc <= hi[2]; ++zc)
            for (long yc = lo[1]; yc <= hi[1]; ++yc) {
              const std::size_t row = std::size_t((wrapped(zc, 2) * n_[1] + wrapped(yc, 1)) * n_[0]);
              for (long xc = lo[0]; xc <= hi[0]; ++xc) {
                const std::size_t cell = row + std::size_t(wrapped(xc, 0));
                for (std::size_t s = start_[cell]; s < start_[cell + 1]; ++s) {
                  const std::size_t j = order_[s];
                  if (image && j == i) continue;
                  Vec3 xj = (*pos_)[j];
                  for (int a = 0; a < dim_; ++a) {
                    const int k = face[std::size_t(a)] == 1 && !(xi[a] - lo_[a] < reach_) ? 2 : face[std::size_t(a)];
                    if (k == 1) xj[a] = 2.0 * lo_[a] - xj[a];
                    if (k == 2) xj[a] = 2.0 * hi_[a] - xj[a];
                  }
                  Vec3 d{xj[0] - xi[0], xj[1] - xi[1], dim_ == 3 ? xj[2] - xi[2] : 0.0};
                  for (int a = 0; a < dim_; ++a)
                    if (period_[a] > 0.0) d[a] -= period_[a] * std::round(d[a] / period_[a]);
                  const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                  if (r2 > 0.0 && r2 < limit2_) f(j, d, std::sqrt(r2));
                }
              }
            }
        }
  }

 private:
  long cellCoord(double x, int a) const {
    const long c = long(std::floor((x - origin_[a]) / cell_[a]));
    return std::clamp(c, 0L, n_[a] - 1);
  }

  const std::vector<Vec3>* pos_;
  int dim_;
  double limit2_ = 0.0;
  std::array<double, 3> cell_{0, 0, 0}, period_{0, 0, 0};
  std::array<bool, 3> mirror_{false, false, false};
  Vec3 lo_{0, 0, 0}, hi_{0, 0, 0};  // the mirror faces
  double reach_ = 0.0;              // a particle this close to a mirror face has images beyond it
  Vec3 origin_{0, 0, 0};
  std::array<long, 3> n_{1, 1, 1};
  std::vector<std::size_t> start_;  // per cell (x fastest), offsets into order_; size cells + 1
  std::vector<std::size_t> order_;
};

inline CellList::CellList(const std::vector<Vec3>& position, int dim, double cutoff, const Wrap& wrap)
    : pos_(&position), dim_(dim), period_(wrap.period), mirror_(wrap.mirror), lo_(wrap.lo), hi_(wrap.hi) {
  const double lim = cutoff * (1.0 - kSupportTolerance);
  limit2_ = lim * lim;
  reach_ = lim;  // the image of j is within lim of i only if i is within lim of the face
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  if (!position.empty()) lo = hi = position[0];
  for (const Vec3& x : position)
    for (int a = 0; a < dim; ++a) {
      lo[a] = std::min(lo[a], x[a]);
      hi[a] = std::max(hi[a], x[a]);
    }
  // Cells of edge `cutoff`, enlarged if a sparse, spread-out set would need far more cells than
  // particles (correct for any edge >= cutoff; only the number of candidates grows). A periodic
  // axis is cut into whole cells from the box's lo.
  auto layout = [&](double edge) {
    double cells = 1.0;
    for (int a = 0; a < dim; ++a) {
      if (period_[a] > 0.0) {
        origin_[a] = wrap.lo[a];
        n_[a] = std::max(1L, long(std::floor(period_[a] / edge)));
        cell_[a] = period_[a] / double(n_[a]);
      } else {
        origin_[a] = lo[a];
        n_[a] = long(std::floor((hi[a] - lo[a]) / edge)) + 1;
        cell_[a] = edge;
      }
      cells *= double(n_[a]);
    }
    return cells;
  };
  const double max_cells = 8.0 * double(position.size()) + 64.0;
  for (double edge = cutoff; layout(edge) > max_cells;) edge *= 1.25;
  const std::size_t cells = std::size_t(n_[0] * n_[1] * n_[2]);
  std::vector<std::size_t> cell_of(position.size());
  start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < position.size(); ++i) {
    std::size_t c = 0;
    for (int a = dim - 1; a >= 0; --a) c = c * std::size_t(n_[a]) + std::size_t(cellCoord(position[i][a], a));
    cell_of[i] = c;
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  order_.resize(position.size());
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < position.size(); ++i) order_[fill[cell_of[i]]++] = i;
}

}  // namespace poresph::detail
