#include "sph_operator.hpp"

#include <algorithm>
#include <utility>

#include <omp.h>

#include "neighbours.hpp"
#include "poresph/kernel.hpp"

namespace poresph::detail {

int resolveThreads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

int threadsFor(std::size_t rows, int threads) {
  return std::max(1, std::min(resolveThreads(threads), int(1 + rows / 20000)));
}

SphSystem buildSphSystem(const ParticleSet& p, const std::vector<bool>& dynamic, const std::vector<double>& held,
                         double D_e, double h, int threads) {
  const int nt = resolveThreads(threads);
  const CubicSpline kernel(p.dim, h);
  const CellList cells(p.position, p.dim, kernel.support());
  SphSystem s;
  s.unknown.assign(p.size(), -1);
  for (std::size_t i : cells.order())
    if (dynamic[i]) {
      s.unknown[i] = long(s.particle.size());
      s.particle.push_back(i);
    }
  const long n = long(s.particle.size());

  // Pass 1: entries per row (diagonal + dynamic neighbours); pass 2 fills the rows in place.
  std::vector<int> outer(std::size_t(n) + 1, 0);
  std::vector<std::size_t> pairs(std::size_t(n), 0);
#pragma omp parallel for num_threads(nt) schedule(dynamic, 256)
  for (long r = 0; r < n; ++r) {
    int count = 1;
    std::size_t all = 0;
    cells.forEachNeighbour(s.particle[std::size_t(r)], [&](std::size_t j, const Vec3&, double) {
      ++all;
      if (dynamic[j]) ++count;
    });
    outer[std::size_t(r) + 1] = count;
    pairs[std::size_t(r)] = all;
  }
  for (long r = 0; r < n; ++r) outer[std::size_t(r) + 1] += outer[std::size_t(r)];
  for (std::size_t c : pairs) s.interactions += c;

  s.A.resize(n, n);
  s.A.resizeNonZeros(outer.back());
  std::copy(outer.begin(), outer.end(), s.A.outerIndexPtr());
  int* inner = s.A.innerIndexPtr();
  double* value = s.A.valuePtr();
  s.b.setZero(n);
#pragma omp parallel num_threads(nt)
  {
    std::vector<std::pair<int, double>> row;
#pragma omp for schedule(dynamic, 256)
    for (long r = 0; r < n; ++r) {
      const std::size_t i = s.particle[std::size_t(r)];
      const double Di = D_e * p.diffusivity[i];
      double diag = 0.0, rhs = 0.0;
      row.clear();
      cells.forEachNeighbour(i, [&](std::size_t j, const Vec3&, double dist) {
        const double Dj = D_e * p.diffusivity[j];
        const double w = p.volume[j] * pairDiffusivity(Di, Dj) * kernel.F(dist);
        diag -= w;
        if (dynamic[j])
          row.emplace_back(int(s.unknown[j]), w);
        else
          rhs += w * held[j];
      });
      row.emplace_back(int(r), diag);
      std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      int k = outer[std::size_t(r)];
      for (const auto& [col, w] : row) {
        inner[k] = col;
        value[k++] = w;
      }
      s.b[r] = rhs;
    }
  }
  return s;
}

}  // namespace poresph::detail
