// Sub-voxel fluid fractions and pair apertures of circles and spheres; see subvoxel.hpp.
#include "poresph/geom/subvoxel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "poresph/geom/cut_cell.hpp"
#include "poresph/pair_aperture.hpp"

namespace poresph::geom {
namespace {

/// Volume (area in 2-D) of body b inside the box [lo, hi].
double solidIn(int dim, const Sphere& b, const Vec3& lo, const Vec3& hi) {
  return dim == 2 ? circleBoxArea(b.centre, b.radius, lo, hi) : sphereBoxVolume(b.centre, b.radius, lo, hi);
}

/// Calls f(site index triple) for every site within one site of body b's bounding box, the
/// range along each axis clamped to [first[a], last[a]].
template <class F>
void sitesNear(const SolidMask& m, int dim, const Sphere& b, const std::array<int, 3>& first,
               const std::array<int, 3>& last, F&& f) {
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    const double u0 = (b.centre[a] - b.radius - m.origin[a]) / m.dx, u1 = (b.centre[a] + b.radius - m.origin[a]) / m.dx;
    lo[a] = int(std::max(double(first[a]), std::floor(u0) - 1.0));
    hi[a] = int(std::min(double(last[a]), std::floor(u1) + 1.0));
  }
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) f(std::array<int, 3>{i, j, k});
}

}  // namespace

std::vector<double> cellFluidFractions(const SolidMask& m, int dim, const std::vector<Sphere>& bodies) {
  std::vector<double> phi(m.sites(), 1.0);
  const double cell = std::pow(m.dx, dim);
  const std::array<int, 3> first{0, 0, 0}, last{m.dims[0] - 1, m.dims[1] - 1, m.dims[2] - 1};
  for (const Sphere& b : bodies)
    sitesNear(m, dim, b, first, last, [&](const std::array<int, 3>& s) {
      Vec3 lo{0, 0, 0}, hi{0, 0, 0};
      for (int a = 0; a < dim; ++a) lo[a] = m.origin[a] + s[a] * m.dx, hi[a] = lo[a] + m.dx;
      phi[m.index(s[0], s[1], s[2])] -= solidIn(dim, b, lo, hi) / cell;
    });
  for (double& f : phi) f = std::clamp(f, 0.0, 1.0);
  return phi;
}

SolidMask cutCellMask(const SolidMask& m, const std::vector<double>& phi, double floor) {
  if (phi.size() != m.sites()) throw std::invalid_argument("subvoxel: fluid fractions do not match the lattice");
  SolidMask cut = m;
  for (std::size_t s = 0; s < m.sites(); ++s) cut.solid[s] = phi[s] < floor ? 1 : 0;
  return cut;
}

void applySubvoxel(ParticleSet& p, const SolidMask& m, const std::vector<double>& phi, const std::vector<Sphere>& bodies) {
  if (phi.size() != m.sites()) throw std::invalid_argument("subvoxel: fluid fractions do not match the lattice");
  const int dim = p.dim, axis = p.axis;
  const double dx = m.dx, cell = std::pow(dx, dim);
  // Sites of the column plus the innermost boundary layer at each end (the only ones whose pair
  // boxes reach into the column): index -> particle.
  std::array<long, 3> ext{m.dims[0], m.dims[1], m.dims[2]};
  ext[std::size_t(axis)] += 2;
  auto dense = [&](const std::array<int, 3>& s) {
    std::array<long, 3> t{s[0], s[1], s[2]};
    t[std::size_t(axis)] += 1;
    for (std::size_t a = 0; a < 3; ++a)
      if (t[a] < 0 || t[a] >= ext[a]) return -1L;
    return t[0] + ext[0] * (t[1] + ext[1] * t[2]);
  };
  std::vector<std::int64_t> at(std::size_t(ext[0] * ext[1] * ext[2]), -1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::array<int, 3> s{0, 0, 0};
    for (int a = 0; a < dim; ++a) s[a] = int(std::floor((p.position[i][a] - m.origin[a]) / dx));
    if (p.kind[i] == Kind::Fluid) {
      if (dense(s) < 0 || s[axis] < 0 || s[axis] >= m.dims[axis])
        throw std::invalid_argument("subvoxel: fluid particle " + std::to_string(i) + " is not on a site of the lattice");
      p.volume[i] = phi[m.index(s[0], s[1], s[2])] * cell;
    }
    const long d = dense(s);
    if (d >= 0) at[std::size_t(d)] = std::int64_t(i);
  }
  const int slots = apertureSlots(dim);
  p.aperture.assign(p.size() * std::size_t(slots), 1.0f);
  std::vector<double> solid(p.size() * std::size_t(slots), 0.0);
  std::array<int, 3> first{0, 0, 0}, last{m.dims[0] - 1, m.dims[1] - 1, m.dims[2] - 1};
  first[std::size_t(axis)] = -1;
  last[std::size_t(axis)] = m.dims[axis];
  const double L = m.origin[axis] + m.dims[axis] * dx;
  for (const Sphere& b : bodies)
    sitesNear(m, dim, b, first, last, [&](const std::array<int, 3>& s) {
      const long ds = dense(s);
      if (ds < 0 || at[std::size_t(ds)] < 0) return;
      const std::size_t i = std::size_t(at[std::size_t(ds)]);
      for (int slot = 0; slot < slots; ++slot) {
        const std::array<int, 3> o = apertureOffset(dim, slot);
        const std::array<int, 3> t{s[0] + o[0], s[1] + o[1], s[2] + o[2]};
        const long dt = dense(t);
        if (dt < 0 || at[std::size_t(dt)] < 0) continue;  // no such pair
        // The box between the two sites: centre to centre where they differ, the cell elsewhere;
        // solid lies in the column only.
        Vec3 lo{0, 0, 0}, hi{0, 0, 0};
        for (int a = 0; a < dim; ++a) {
          lo[a] = m.origin[a] + (o[a] == 0 ? s[a] : std::min(s[a], t[a]) + 0.5) * dx;
          hi[a] = lo[a] + dx;
        }
        lo[axis] = std::max(lo[axis], m.origin[axis]);
        hi[axis] = std::min(hi[axis], L);
        if (!(lo[axis] < hi[axis])) continue;
        solid[i * std::size_t(slots) + std::size_t(slot)] += solidIn(dim, b, lo, hi) / cell;
      }
    });
  for (std::size_t k = 0; k < solid.size(); ++k) p.aperture[k] = float(std::clamp(1.0 - solid[k], 0.0, 1.0));
}

}  // namespace poresph::geom
