// Particle emission and medium metadata; see emit_particles.hpp.
#include "poresph/geom/emit_particles.hpp"

#include <stdexcept>
#include <string>

#include "poresph/mask_particles.hpp"
#include "poresph/version.hpp"

namespace poresph::geom {
namespace {

// dim, axis and layers are checked by particlesFromMask.
void check(const SolidMask& m, const FloodFill& f) {
  if (m.solid.size() != m.sites() || f.reach.size() != m.sites())
    throw std::invalid_argument("flood fill: does not belong to this mask");
}

}  // namespace

ParticleSet emitParticles(const SolidMask& m, const FloodFill& f, const EmitSettings& s) {
  check(m, f);
  if (s.dim == 2 && s.periodic[2]) throw std::invalid_argument("periodic: a 2-D medium has no z axis to wrap");
  ParticleSet p;
  if (s.keep_closed) {
    p = particlesFromMask(m, s.dim, s.axis, s.boundary_layers);
  } else {
    SolidMask open_only = m;  // closed pores become solid: no particles there
    for (std::size_t site = 0; site < m.sites(); ++site)
      if (!m.solid[site] && !f.open(site)) open_only.solid[site] = 1;
    p = particlesFromMask(open_only, s.dim, s.axis, s.boundary_layers);
  }
  p.periodic = s.periodic;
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
