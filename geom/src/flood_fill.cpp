// Breadth-first flood fill of the pore lattice with the solver's stencil; see flood_fill.hpp.
#include "poresph/geom/flood_fill.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace poresph::geom {
namespace {

/// Index `i` along an axis of `n` sites: wrapped into [0, n) when the axis wraps, else -1 when
/// it lies outside the lattice.
int along(int i, int n, bool wraps) {
  if (i >= 0 && i < n) return i;
  if (!wraps) return -1;
  const int r = i % n;  // a stencil may reach further than n on a thin lattice
  return r < 0 ? r + n : r;
}

/// Breadth-first search from the sites already in `queue`, marking reached pore sites in `mark`
/// with `bit`. Sites enter the queue only once per bit.
void spread(const SolidMask& m, const std::vector<StencilOffset>& stencil, const std::array<bool, 3>& wraps,
            std::vector<std::uint8_t>& mark, std::uint8_t bit, std::vector<std::size_t>& queue) {
  const int nx = m.dims[0], ny = m.dims[1], nz = m.dims[2];
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t idx = queue[head];
    const int i = int(idx % nx), j = int((idx / nx) % ny), k = int(idx / (std::size_t(nx) * ny));
    for (const auto& o : stencil) {
      const int a = along(i + o.d[0], nx, wraps[0]), b = along(j + o.d[1], ny, wraps[1]),
                c = along(k + o.d[2], nz, wraps[2]);
      if (a < 0 || b < 0 || c < 0) continue;
      const std::size_t n = m.index(a, b, c);
      if (m.solid[n] || (mark[n] & bit)) continue;
      mark[n] |= bit;
      queue.push_back(n);
    }
  }
}

}  // namespace

FloodFill floodFill(const SolidMask& m, int dim, int axis, double h_factor, const std::array<bool, 3>& periodic) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("dim: must be 2 or 3, got " + std::to_string(dim));
  if (axis < 0 || axis >= dim) throw std::invalid_argument("axis: must lie in [0, dim), got " + std::to_string(axis));
  if (!(h_factor > 0.0) || h_factor > 8.0) throw std::invalid_argument("h-factor: must lie in (0, 8]");
  if (m.solid.size() != m.sites() || (dim == 2 && m.dims[2] != 1))
    throw std::invalid_argument("mask: solid vector does not match the lattice dimensions");
  if (dim == 2 && periodic[2]) throw std::invalid_argument("periodic: a 2-D lattice has no z axis to wrap");
  std::array<bool, 3> wraps = periodic;
  wraps[axis] = false;  // see flood_fill.hpp: the end faces are the reservoirs, not a seam

  const auto stencil = interactionStencil(dim, h_factor);
  const double reach2 = 4.0 * h_factor * h_factor;
  const int N = m.dims[axis];
  FloodFill f;
  f.reach.assign(m.sites(), 0);

  // Seeds: pore sites of the slices that interact with the first boundary layer.
  std::vector<std::size_t> queue;
  auto seed = [&](std::uint8_t bit, auto touches) {
    queue.clear();
    for (int k = 0; k < m.dims[2]; ++k)
      for (int j = 0; j < m.dims[1]; ++j)
        for (int i = 0; i < m.dims[0]; ++i) {
          const int slice = axis == 0 ? i : axis == 1 ? j : k;
          const std::size_t idx = m.index(i, j, k);
          if (!m.solid[idx] && touches(slice)) {
            f.reach[idx] |= bit;
            queue.push_back(idx);
          }
        }
    spread(m, stencil, wraps, f.reach, bit, queue);
  };
  seed(FloodFill::kFromInlet, [&](int s) { return double(s + 1) * (s + 1) < reach2; });
  seed(FloodFill::kFromOutlet, [&](int s) { return double(N - s) * (N - s) < reach2; });

  // Closed components: label the unreached pore space with the same stencil.
  std::vector<std::uint8_t> closed(m.sites(), 0);
  for (std::size_t idx = 0; idx < m.sites(); ++idx) {
    if (m.solid[idx]) continue;
    ++f.pore_sites;
    const std::uint8_t r = f.reach[idx];
    if (r) {
      ++f.open_sites;
      if (r == (FloodFill::kFromInlet | FloodFill::kFromOutlet)) f.spans = true;
      continue;
    }
    ++f.closed_sites;
    if (closed[idx]) continue;
    ++f.closed_components;
    closed[idx] = 1;
    queue.assign(1, idx);
    spread(m, stencil, wraps, closed, 1, queue);
  }
  return f;
}

}  // namespace poresph::geom
