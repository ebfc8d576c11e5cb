// Particle emission and medium metadata; see emit_particles.hpp.
#include "poresph/geom/emit_particles.hpp"

#include <stdexcept>
#include <string>

#include "poresph/version.hpp"

namespace poresph::geom {
namespace {

void check(const SolidMask& m, const FloodFill& f, const EmitSettings& s) {
  if (s.dim != 2 && s.dim != 3) throw std::invalid_argument("dim: must be 2 or 3, got " + std::to_string(s.dim));
  if (s.axis < 0 || s.axis >= s.dim) throw std::invalid_argument("axis: must lie in [0, dim)");
  if (s.boundary_layers < 1) throw std::invalid_argument("boundary-layers: must be >= 1");
  if (m.solid.size() != m.sites() || f.reach.size() != m.sites())
    throw std::invalid_argument("flood fill: does not belong to this mask");
}

}  // namespace

ParticleSet emitParticles(const SolidMask& m, const FloodFill& f, const EmitSettings& s) {
  check(m, f, s);
  ParticleSet p;
  p.dim = s.dim;
  p.axis = s.axis;
  p.dx = m.dx;
  for (int a = 0; a < 3; ++a) {
    p.lo[a] = a < s.dim ? m.origin[a] : 0.0;
    p.hi[a] = a < s.dim ? m.origin[a] + m.dims[a] * m.dx : 0.0;
  }
  double vol = 1.0;
  for (int a = 0; a < s.dim; ++a) vol *= m.dx;

  const std::size_t fluid = s.keep_closed ? f.pore_sites : f.open_sites;
  std::size_t section = 1;  // sites in one slice normal to the axis
  for (int a = 0; a < s.dim; ++a)
    if (a != s.axis) section *= std::size_t(m.dims[a]);
  p.reserve(fluid + 2 * std::size_t(s.boundary_layers) * section);

  auto centre = [&](int i, int j, int k) {
    Vec3 x{m.origin[0] + (i + 0.5) * m.dx, m.origin[1] + (j + 0.5) * m.dx, m.origin[2] + (k + 0.5) * m.dx};
    if (s.dim == 2) x[2] = 0.0;
    return x;
  };
  for (int k = 0; k < m.dims[2]; ++k)
    for (int j = 0; j < m.dims[1]; ++j)
      for (int i = 0; i < m.dims[0]; ++i) {
        const std::size_t idx = m.index(i, j, k);
        if (m.solid[idx] || !(s.keep_closed || f.open(idx))) continue;
        p.add(centre(i, j, k), vol, 1.0, Kind::Fluid);
      }

  // Boundary layers: every lateral site of slices -1..-layers and N..N+layers-1 along the axis.
  const int N = m.dims[s.axis];
  for (int side = 0; side < 2; ++side)
    for (int layer = 0; layer < s.boundary_layers; ++layer) {
      const int slice = side == 0 ? -1 - layer : N + layer;
      int lo[3] = {0, 0, 0}, hi[3] = {m.dims[0], m.dims[1], m.dims[2]};
      lo[s.axis] = slice;
      hi[s.axis] = slice + 1;
      for (int k = lo[2]; k < hi[2]; ++k)
        for (int j = lo[1]; j < hi[1]; ++j)
          for (int i = lo[0]; i < hi[0]; ++i)
            p.add(centre(i, j, k), vol, 1.0, side == 0 ? Kind::Inlet : Kind::Outlet);
    }
  return p;
}

MediumInfo describeMedium(const SolidMask& m, const FloodFill& f, bool keep_closed) {
  MediumInfo info;
  const double sites = double(m.sites());
  info.porosity = sites > 0 ? double(f.pore_sites) / sites : 0.0;
  info.porosity_open = sites > 0 ? double(f.open_sites) / sites : 0.0;
  info.closed_pore_fraction = f.pore_sites ? double(f.closed_sites) / double(f.pore_sites) : 0.0;
  info.closed_pore_count = std::int64_t(f.closed_components);
  info.flood_filled = !keep_closed;
  info.generator = "poresph::geom";
  info.generator_version = kVersion;
  info.generator_params = "{}";
  info.seed = 0;
  return info;
}

Medium makeMedium(const SolidMask& m, const FloodFill& f, const EmitSettings& s) {
  Medium out;
  out.particles = emitParticles(m, f, s);
  out.info = describeMedium(m, f, s.keep_closed);
  out.solid = m;
  return out;
}

}  // namespace poresph::geom
