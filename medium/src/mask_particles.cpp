// Particle set from a solid/pore lattice (see mask_particles.hpp).
#include "poresph/mask_particles.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace poresph {

SolidMask openMask(const std::array<int, 3>& dims, double dx) {
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1) throw std::invalid_argument("openMask: dims must be >= 1");
  if (!std::isfinite(dx) || dx <= 0.0) throw std::invalid_argument("openMask: dx must be finite and > 0");
  SolidMask m;
  m.dims = dims;
  m.dx = dx;
  m.solid.assign(m.sites(), 0);
  return m;
}

ParticleSet particlesFromMask(const SolidMask& mask, int dim, int axis, int layers) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("particlesFromMask: dim must be 2 or 3");
  if (axis < 0 || axis >= dim) throw std::invalid_argument("particlesFromMask: axis must be in 0.." + std::to_string(dim - 1));
  if (layers < 1) throw std::invalid_argument("particlesFromMask: layers must be >= 1");
  if (dim == 2 && mask.dims[2] != 1) throw std::invalid_argument("particlesFromMask: a 2-D mask has dims[2] = 1");
  if (mask.solid.size() != mask.sites()) throw std::invalid_argument("particlesFromMask: solid does not match dims");
  if (!std::isfinite(mask.dx) || mask.dx <= 0.0) throw std::invalid_argument("particlesFromMask: dx must be > 0");

  const double dx = mask.dx;
  ParticleSet p;
  p.dim = dim;
  p.axis = axis;
  p.dx = dx;
  p.lo = mask.origin;
  p.hi = mask.origin;
  for (int a = 0; a < dim; ++a) p.hi[a] = mask.origin[a] + mask.dims[a] * dx;
  if (dim == 2) p.lo[2] = p.hi[2] = 0.0;
  const double volume = std::pow(dx, dim);

  auto centre = [&](int i, int j, int k) {
    Vec3 x{mask.origin[0] + (i + 0.5) * dx, mask.origin[1] + (j + 0.5) * dx, mask.origin[2] + (k + 0.5) * dx};
    if (dim == 2) x[2] = 0.0;
    return x;
  };
  std::size_t pore = 0;
  for (auto s : mask.solid) pore += s == 0;
  std::size_t cross = mask.sites() / std::size_t(mask.dims[axis]);
  p.reserve(pore + 2 * std::size_t(layers) * cross);

  for (int k = 0; k < mask.dims[2]; ++k)
    for (int j = 0; j < mask.dims[1]; ++j)
      for (int i = 0; i < mask.dims[0]; ++i)
        if (!mask.solid[mask.index(i, j, k)]) p.add(centre(i, j, k), volume, 1.0, Kind::Fluid);

  // Boundary layers: every lateral site of the first/last slice, shifted out by (l + 1) dx.
  const int n_axis = mask.dims[axis];
  for (int k = 0; k < mask.dims[2]; ++k)
    for (int j = 0; j < mask.dims[1]; ++j)
      for (int i = 0; i < mask.dims[0]; ++i) {
        const int idx[3] = {i, j, k};
        if (idx[axis] != 0) continue;
        for (int l = 0; l < layers; ++l) {
          Vec3 in = centre(i, j, k), out = centre(i, j, k);
          in[axis] -= (l + 1) * dx;
          out[axis] += (n_axis - 1 + l + 1) * dx;
          p.add(in, volume, 1.0, Kind::Inlet);
          p.add(out, volume, 1.0, Kind::Outlet);
        }
      }
  return p;
}

}  // namespace poresph
