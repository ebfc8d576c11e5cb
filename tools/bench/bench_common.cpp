// The porous test column shared by the bench modes.
#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bench_common.hpp"

namespace bench {

std::vector<char> porousMask(int nx, int ny, int nz, double porosity, unsigned long seed) {
  std::vector<char> solid(std::size_t(nx) * ny * nz, 0);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  std::size_t n_solid = 0;
  while (double(n_solid) < (1.0 - porosity) * double(solid.size())) {
    const double cx = gsl_rng_uniform(rng) * nx, cy = gsl_rng_uniform(rng) * ny, cz = gsl_rng_uniform(rng) * nz;
    const double r = 2.5 + 3.75 * gsl_rng_uniform(rng);
    for (int k = std::max(0, int(cz - r)); k < std::min(nz, int(cz + r) + 1); ++k)
      for (int j = std::max(0, int(cy - r)); j < std::min(ny, int(cy + r) + 1); ++j)
        for (int i = std::max(0, int(cx - r)); i < std::min(nx, int(cx + r) + 1); ++i) {
          const double d2 = std::pow(i + 0.5 - cx, 2) + std::pow(j + 0.5 - cy, 2) + std::pow(k + 0.5 - cz, 2);
          char& s = solid[std::size_t(i) + std::size_t(nx) * (j + std::size_t(ny) * k)];
          if (d2 < r * r && !s) {
            s = 1;
            ++n_solid;
          }
        }
  }
  gsl_rng_free(rng);
  return solid;
}

poresph::ParticleSet porousColumn(int nx, int ny, int nz, double porosity, unsigned long seed) {
  const double dx = 2e-4;
  const std::vector<char> solid = porousMask(nx, ny, nz, porosity, seed);
  poresph::ParticleSet p;
  p.dim = 3;
  p.axis = 2;
  p.dx = dx;
  p.hi = {nx * dx, ny * dx, nz * dx};
  const double v = dx * dx * dx;
  for (int k = -3; k < nz + 3; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const bool fluid = k >= 0 && k < nz;
        if (fluid && solid[std::size_t(i) + std::size_t(nx) * (j + std::size_t(ny) * k)]) continue;
        const poresph::Kind kind = k < 0 ? poresph::Kind::Inlet : k >= nz ? poresph::Kind::Outlet : poresph::Kind::Fluid;
        p.add({(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx}, v, 1.0, kind);
      }
  return p;
}

}  // namespace bench
