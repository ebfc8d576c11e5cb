#pragma once
// Test helper: a lattice column of METHOD.md section 4 built in code. Site (i, j, k) has its centre
// at ((i + 1/2) dx, (j + 1/2) dx, (k + 1/2) dx); `layers` boundary layers lie beyond each end of the
// gradient axis (inlet below 0, outlet above L). `solid(i, j, k)` drops a fluid site,
// `diffusivity(i, j, k)` sets D / D_e of any site (boundary sites have the index beyond the end).
#include <array>
#include <cmath>
#include <functional>

#include "poresph/particle_set.hpp"

namespace poresph::test {

using SiteFn = std::function<bool(int, int, int)>;
using DiffFn = std::function<double(int, int, int)>;

inline ParticleSet latticeColumn(int dim, std::array<int, 3> n, double dx, int axis, SiteFn solid = {},
                                 DiffFn diffusivity = {}, int layers = 3) {
  ParticleSet p;
  p.dim = dim;
  p.axis = axis;
  p.dx = dx;
  if (dim == 2) n[2] = 1;
  for (int a = 0; a < dim; ++a) p.hi[a] = n[a] * dx;
  std::array<int, 3> lo{0, 0, 0}, hi = n;
  lo[axis] = -layers;
  hi[axis] = n[axis] + layers;
  const double v = std::pow(dx, dim);
  for (int k = lo[2]; k < hi[2]; ++k)
    for (int j = lo[1]; j < hi[1]; ++j)
      for (int i = lo[0]; i < hi[0]; ++i) {
        const std::array<int, 3> idx{i, j, k};
        const int along = idx[axis];
        const Kind kind = along < 0 ? Kind::Inlet : along >= n[axis] ? Kind::Outlet : Kind::Fluid;
        if (kind == Kind::Fluid && solid && solid(i, j, k)) continue;
        Vec3 x{(i + 0.5) * dx, (j + 0.5) * dx, dim == 3 ? (k + 0.5) * dx : 0.0};
        p.add(x, v, diffusivity ? diffusivity(i, j, k) : 1.0, kind);
      }
  return p;
}

}  // namespace poresph::test
