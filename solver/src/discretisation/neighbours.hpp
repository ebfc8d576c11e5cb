#pragma once
// Cell-list neighbour search for arbitrary particle positions (2-D or 3-D).
// Cells have edge >= cutoff, so the neighbours of a particle lie in its own and the 3^d adjacent
// cells. Particles are kept sorted by cell (a counting sort), which also gives a cache-friendly
// order for the operator's unknowns. Queries are read-only, so rows can be scanned in parallel;
// the order in which a row's neighbours are visited depends only on the positions.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "poresph/kernel.hpp"
#include "poresph/particle_set.hpp"

namespace poresph::detail {

class CellList {
 public:
  /// Pairs with 0 < r < cutoff (1 - kSupportTolerance) are neighbours.
  CellList(const std::vector<Vec3>& position, int dim, double cutoff);

  /// Particle indices in cell order (the counting-sort permutation).
  const std::vector<std::size_t>& order() const { return order_; }

  /// Calls f(j, d, r) for every neighbour j of particle i, d = x_j - x_i, r = |d|.
  template <class Fn>
  void forEachNeighbour(std::size_t i, Fn&& f) const {
    const Vec3& xi = (*pos_)[i];
    std::array<long, 3> c{0, 0, 0};
    for (int a = 0; a < dim_; ++a) c[a] = cellCoord(xi[a], a);
    const long z0 = dim_ == 3 ? std::max(0L, c[2] - 1) : 0, z1 = dim_ == 3 ? std::min(n_[2] - 1, c[2] + 1) : 0;
    const long y0 = std::max(0L, c[1] - 1), y1 = std::min(n_[1] - 1, c[1] + 1);
    const long x0 = std::max(0L, c[0] - 1), x1 = std::min(n_[0] - 1, c[0] + 1);
    for (long z = z0; z <= z1; ++z)
      for (long y = y0; y <= y1; ++y) {
        const std::size_t row = std::size_t((z * n_[1] + y) * n_[0]);
        for (std::size_t s = start_[row + x0]; s < start_[row + x1 + 1]; ++s) {
          const std::size_t j = order_[s];
          const Vec3& xj = (*pos_)[j];
          Vec3 d{xj[0] - xi[0], xj[1] - xi[1], dim_ == 3 ? xj[2] - xi[2] : 0.0};
          const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
          if (r2 > 0.0 && r2 < limit2_) f(j, d, std::sqrt(r2));
        }
      }
  }

 private:
  long cellCoord(double x, int a) const {
    const long c = long(std::floor((x - origin_[a]) / cell_));
    return std::clamp(c, 0L, n_[a] - 1);
  }

  const std::vector<Vec3>* pos_;
  int dim_;
  double cell_ = 0.0, limit2_ = 0.0;
  Vec3 origin_{0, 0, 0};
  std::array<long, 3> n_{1, 1, 1};
  std::vector<std::size_t> start_;  // per cell (x fastest), offsets into order_; size cells + 1
  std::vector<std::size_t> order_;
};

inline CellList::CellList(const std::vector<Vec3>& position, int dim, double cutoff)
    : pos_(&position), dim_(dim) {
  const double lim = cutoff * (1.0 - kSupportTolerance);
  limit2_ = lim * lim;
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  if (!position.empty()) lo = hi = position[0];
  for (const Vec3& x : position)
    for (int a = 0; a < dim; ++a) {
      lo[a] = std::min(lo[a], x[a]);
      hi[a] = std::max(hi[a], x[a]);
    }
  origin_ = lo;
  // Cells of edge `cutoff`, enlarged if a sparse, spread-out set would need far more cells than
  // particles (correct for any edge >= cutoff; only the number of candidates grows).
  cell_ = cutoff;
  const double max_cells = 8.0 * double(position.size()) + 64.0;
  for (;;) {
    double cells = 1.0;
    for (int a = 0; a < dim; ++a) cells *= std::floor((hi[a] - lo[a]) / cell_) + 1.0;
    if (cells <= max_cells) break;
    cell_ *= 1.25;
  }
  for (int a = 0; a < dim; ++a) n_[a] = long(std::floor((hi[a] - lo[a]) / cell_)) + 1;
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
