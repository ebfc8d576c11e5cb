// Sub-voxel fluid fractions and pair apertures of circles, spheres and plates; see subvoxel.hpp.
#include "poresph/geom/subvoxel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "poresph/geom/cut_cell.hpp"
#include "poresph/geom/cuboid_union_volume.hpp"
#include "poresph/pair_aperture.hpp"

#include "periodic_images.hpp"

namespace poresph::geom {
namespace {

/// Volume (area in 2-D) of body b inside the box [lo, hi].
double solidIn(int dim, const Sphere& b, const Vec3& lo, const Vec3& hi) {
  return dim == 2 ? circleBoxArea(b.centre, b.radius, lo, hi) : sphereBoxVolume(b.centre, b.radius, lo, hi);
}

/// The bodies and, along the periodic axes, their images within two cells of the column (a pair
/// box reaches half a cell past a face, sitesNear one cell beyond a body).
std::vector<Sphere> withImages(const SolidMask& m, int dim, const std::vector<Sphere>& bodies,
                               const PeriodicAxes& periodic) {
  std::vector<Sphere> all;
  for (const Sphere& b : bodies)
    detail::forEachImage(m, dim, b.centre, {b.radius, b.radius, b.radius}, periodic, 2.0 * m.dx, [&](const Vec3& c) {
      all.push_back({c, b.radius});
      return 1;
    });
  return all;
}
std::vector<Cuboid> withImages(const SolidMask& m, const std::vector<Cuboid>& plates, const PeriodicAxes& periodic) {
  std::vector<Cuboid> all;
  for (const Cuboid& c : plates)
    detail::forEachImage(m, 3, c.centre, detail::boundingHalfExtents(c), periodic, 2.0 * m.dx, [&](const Vec3& centre) {
      all.push_back(c);
      all.back().centre = centre;
      return 1;
    });
  return all;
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

/// The particles of a set on the lattice of mask: the column's sites plus the innermost boundary
/// layer at each end (the only ones whose pair boxes reach into the column). Site indices wrap
/// along the periodic axes other than the gradient axis (whose ends hold the boundary layers).
class SiteIndex {
 public:
  /// Sets every fluid particle's volume to phi dx^dim; throws std::invalid_argument when a fluid
  /// particle is not on a site of the column.
  SiteIndex(ParticleSet& p, const SolidMask& m, const std::vector<double>& phi, const PeriodicAxes& periodic)
      : axis_(p.axis), wrap_(periodic) {
    wrap_[std::size_t(axis_)] = false;
    const int dim = p.dim;
    const double cell = std::pow(m.dx, dim);
    ext_ = {m.dims[0], m.dims[1], m.dims[2]};
    ext_[std::size_t(axis_)] += 2;
    at_.assign(std::size_t(ext_[0] * ext_[1] * ext_[2]), -1);
    site_.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      std::array<int, 3> s{0, 0, 0};
      for (int a = 0; a < dim; ++a) s[a] = int(std::floor((p.position[i][a] - m.origin[a]) / m.dx));
      site_[i] = s;
      if (p.kind[i] == Kind::Fluid) {
        if (dense(s) < 0 || s[axis_] < 0 || s[axis_] >= m.dims[axis_])
          throw std::invalid_argument("subvoxel: fluid particle " + std::to_string(i) + " is not on a site of the lattice");
        p.volume[i] = phi[m.index(s[0], s[1], s[2])] * cell;
      }
      const long d = dense(s);
      if (d >= 0) at_[std::size_t(d)] = std::int64_t(i);
    }
  }
  /// The particle on site s, or -1.
  std::int64_t particleAt(const std::array<int, 3>& s) const {
    const long d = dense(s);
    return d < 0 ? -1 : at_[std::size_t(d)];
  }
  const std::array<int, 3>& siteOf(std::size_t i) const { return site_[i]; }

 private:
  long dense(const std::array<int, 3>& s) const {
    std::array<long, 3> t{s[0], s[1], s[2]};
    t[std::size_t(axis_)] += 1;
    for (std::size_t a = 0; a < 3; ++a) {
      if (wrap_[a]) t[a] = ((t[a] % ext_[a]) + ext_[a]) % ext_[a];
      if (t[a] < 0 || t[a] >= ext_[a]) return -1L;
    }
    return t[0] + ext_[0] * (t[1] + ext_[1] * t[2]);
  }
  int axis_;
  PeriodicAxes wrap_;
  std::array<long, 3> ext_{};
  std::vector<std::int64_t> at_;
  std::vector<std::array<int, 3>> site_;
};

/// The box between site s and site s + o: centre to centre where they differ, the cell
/// elsewhere, clipped along the gradient axis to the column (solid lies in it only) unless the
/// geometry is periodic along it (the box then meets the images beyond the end). False when
/// nothing of it is in the column.
bool pairBox(const SolidMask& m, int dim, int axis, bool periodic_axis, const std::array<int, 3>& s,
             const std::array<int, 3>& o, Vec3& lo, Vec3& hi) {
  lo = {0, 0, 0};
  hi = {0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    lo[a] = m.origin[a] + (o[a] == 0 ? s[a] : std::min(s[a], s[a] + o[a]) + 0.5) * m.dx;
    hi[a] = lo[a] + m.dx;
  }
  if (periodic_axis) return true;
  lo[axis] = std::max(lo[axis], m.origin[axis]);
  hi[axis] = std::min(hi[axis], m.origin[axis] + m.dims[axis] * m.dx);
  return lo[axis] < hi[axis];
}

/// For every site of the column, the plates that may reach into [s - dx/2, s + 3 dx/2] along
/// every axis: the cell and all its pair boxes (cuboidMayTouchBox). Compressed rows: the plates
/// of site k are list[first[k] .. first[k + 1]).
struct PlatesNear {
  std::vector<std::uint32_t> first, list;
  PlatesNear(const SolidMask& m, const std::vector<Cuboid>& plates) {
    first.assign(m.sites() + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::uint32_t> fill;
      if (pass == 1) {
        for (std::size_t k = 0; k < m.sites(); ++k) first[k + 1] += first[k];
        list.resize(first[m.sites()]);
        fill.assign(first.begin(), first.end() - 1);
      }
      for (std::size_t b = 0; b < plates.size(); ++b) {
        const Cuboid& c = plates[b];
        std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
        for (int a = 0; a < 3; ++a) {
          const double ext = detail::boundingHalfExtents(c)[std::size_t(a)];
          const double u0 = (c.centre[a] - ext - m.origin[a]) / m.dx, u1 = (c.centre[a] + ext - m.origin[a]) / m.dx;
          lo[a] = int(std::max(0.0, std::floor(u0) - 2.0));
          hi[a] = int(std::min(double(m.dims[a] - 1), std::floor(u1) + 2.0));
        }
        for (int k = lo[2]; k <= hi[2]; ++k)
          for (int j = lo[1]; j <= hi[1]; ++j)
            for (int i = lo[0]; i <= hi[0]; ++i) {
              const std::array<int, 3> s{i, j, k};
              Vec3 rlo{0, 0, 0}, rhi{0, 0, 0};
              for (int a = 0; a < 3; ++a) rlo[a] = m.origin[a] + (s[a] - 0.5) * m.dx, rhi[a] = rlo[a] + 2.0 * m.dx;
              if (!cuboidMayTouchBox(c, rlo, rhi)) continue;
              const std::size_t site = m.index(i, j, k);
              if (pass == 0) ++first[site + 1];
              else list[fill[site]++] = std::uint32_t(b);
            }
      }
    }
  }
  /// The plates near site s (a site of the column).
  void of(const SolidMask& m, const std::array<int, 3>& s, const std::vector<Cuboid>& plates,
          std::vector<const Cuboid*>& out) const {
    out.clear();
    const std::size_t k = m.index(s[0], s[1], s[2]);
    for (std::uint32_t e = first[k]; e < first[k + 1]; ++e) out.push_back(&plates[list[e]]);
  }
};

}  // namespace

std::vector<double> cellFluidFractions(const SolidMask& m, int dim, const std::vector<Sphere>& given,
                                       const PeriodicAxes& periodic) {
  const std::vector<Sphere> bodies = withImages(m, dim, given, periodic);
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

void applySubvoxel(ParticleSet& p, const SolidMask& m, const std::vector<double>& phi, const std::vector<Sphere>& given,
                   const PeriodicAxes& periodic) {
  if (phi.size() != m.sites()) throw std::invalid_argument("subvoxel: fluid fractions do not match the lattice");
  const int dim = p.dim, axis = p.axis;
  const double cell = std::pow(m.dx, dim);
  const std::vector<Sphere> bodies = withImages(m, dim, given, periodic);
  const SiteIndex index(p, m, phi, periodic);
  const int slots = apertureSlots(dim);
  p.aperture.assign(p.size() * std::size_t(slots), 1.0f);
  std::vector<double> solid(p.size() * std::size_t(slots), 0.0);
  std::array<int, 3> first{0, 0, 0}, last{m.dims[0] - 1, m.dims[1] - 1, m.dims[2] - 1};
  first[std::size_t(axis)] = -1;
  last[std::size_t(axis)] = m.dims[axis];
  for (const Sphere& b : bodies)
    sitesNear(m, dim, b, first, last, [&](const std::array<int, 3>& s) {
      const std::int64_t at = index.particleAt(s);
      if (at < 0) return;
      const std::size_t i = std::size_t(at);
      for (int slot = 0; slot < slots; ++slot) {
        const std::array<int, 3> o = apertureOffset(dim, slot);
        if (index.particleAt({s[0] + o[0], s[1] + o[1], s[2] + o[2]}) < 0) continue;  // no such pair
        Vec3 lo, hi;
        if (!pairBox(m, dim, axis, periodic[std::size_t(axis)], s, o, lo, hi)) continue;
        solid[i * std::size_t(slots) + std::size_t(slot)] += solidIn(dim, b, lo, hi) / cell;
      }
    });
  for (std::size_t k = 0; k < solid.size(); ++k) p.aperture[k] = float(std::clamp(1.0 - solid[k], 0.0, 1.0));
}

std::vector<double> cellFluidFractions(const SolidMask& m, const std::vector<Cuboid>& given, const PeriodicAxes& periodic) {
  const std::vector<Cuboid> plates = withImages(m, given, periodic);
  const PlatesNear near(m, plates);
  std::vector<double> phi(m.sites(), 1.0);
  const double cell = m.dx * m.dx * m.dx;
#pragma omp parallel
  {
    std::vector<const Cuboid*> cands;
#pragma omp for schedule(dynamic, 256)
    for (long k = 0; k < long(m.sites()); ++k) {
      if (near.first[std::size_t(k)] == near.first[std::size_t(k) + 1]) continue;
      const std::array<int, 3> s{int(k % m.dims[0]), int((k / m.dims[0]) % m.dims[1]), int(k / (long(m.dims[0]) * m.dims[1]))};
      near.of(m, s, plates, cands);
      Vec3 lo{0, 0, 0}, hi{0, 0, 0};
      for (int a = 0; a < 3; ++a) lo[a] = m.origin[a] + s[a] * m.dx, hi[a] = lo[a] + m.dx;
      phi[std::size_t(k)] = std::clamp(1.0 - cuboidUnionBoxVolume(cands, lo, hi) / cell, 0.0, 1.0);
    }
  }
  return phi;
}

void applySubvoxel(ParticleSet& p, const SolidMask& m, const std::vector<double>& phi, const std::vector<Cuboid>& given,
                   const PeriodicAxes& periodic) {
  if (phi.size() != m.sites()) throw std::invalid_argument("subvoxel: fluid fractions do not match the lattice");
  if (p.dim != 3 || p.axis != 2) throw std::invalid_argument("subvoxel: plate media are 3-D with the gradient along z");
  const double cell = m.dx * m.dx * m.dx;
  const std::vector<Cuboid> plates = withImages(m, given, periodic);
  const SiteIndex index(p, m, phi, periodic);
  const PlatesNear near(m, plates);
  const int slots = apertureSlots(3);
  p.aperture.assign(p.size() * std::size_t(slots), 1.0f);
  // Exceptions must not leave an OpenMP region: the first one is kept and rethrown.
  std::string failure;
#pragma omp parallel
  {
    std::vector<const Cuboid*> cands;
#pragma omp for schedule(dynamic, 256)
    for (long li = 0; li < long(p.size()); ++li) {
      const std::size_t i = std::size_t(li);
      std::array<int, 3> s = index.siteOf(i);
      if (index.particleAt(s) != std::int64_t(i) || s[2] < -1 || s[2] >= m.dims[2]) continue;
      std::array<int, 3> own = s;  // the boundary layer's boxes lie within the first site's reach
      own[2] = std::max(own[2], 0);
      near.of(m, own, plates, cands);
      if (cands.empty()) continue;
      for (int slot = 0; slot < slots; ++slot) {
        const std::array<int, 3> o = apertureOffset(3, slot);
        if (index.particleAt({s[0] + o[0], s[1] + o[1], s[2] + o[2]}) < 0) continue;  // no such pair
        Vec3 lo, hi;
        if (!pairBox(m, 3, 2, periodic[2], s, o, lo, hi)) continue;
        try {
          const double solid = cuboidUnionBoxVolume(cands, lo, hi) / cell;
          p.aperture[i * std::size_t(slots) + std::size_t(slot)] = float(std::clamp(1.0 - solid, 0.0, 1.0));
        } catch (const std::exception& e) {
#pragma omp critical(subvoxel_failure)
          if (failure.empty()) failure = e.what();
        }
      }
    }
  }
  if (!failure.empty()) throw std::invalid_argument(failure);
}

}  // namespace poresph::geom
