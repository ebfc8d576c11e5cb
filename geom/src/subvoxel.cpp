// Sub-voxel fluid fractions and pair apertures of circles, spheres and plates; see subvoxel.hpp.
#include "poresph/geom/subvoxel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <numeric>
#include <string>

#include "poresph/geom/cut_cell.hpp"
#include "poresph/geom/cuboid_union_volume.hpp"
#include "poresph/pair_aperture.hpp"

#include "periodic_images.hpp"

namespace poresph::geom {
namespace {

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

/// Half-extents of a body's axis-aligned bounding box, and whether it may reach into the box
/// [lo, hi] (conservative: true may be a miss, false never is).
Vec3 boundingExtent(const Sphere& b) { return {b.radius, b.radius, b.radius}; }
Vec3 boundingExtent(const Cuboid& c) { return detail::boundingHalfExtents(c); }
bool mayTouch(int dim, const Sphere& b, const Vec3& lo, const Vec3& hi) {
  double d2 = 0.0;
  for (int a = 0; a < dim; ++a) {
    const double d = std::max({lo[a] - b.centre[a], 0.0, b.centre[a] - hi[a]});
    d2 += d * d;
  }
  return d2 < b.radius * b.radius;
}
bool mayTouch(int, const Cuboid& c, const Vec3& lo, const Vec3& hi) { return cuboidMayTouchBox(c, lo, hi); }

/// For every site of the column, the bodies that may reach into [s - dx/2, s + 3 dx/2] along
/// every axis: the cell and all its pair boxes. Compressed rows: the bodies of site k are
/// list[first[k] .. first[k + 1]).
template <class Body>
struct BodiesNear {
  std::vector<std::uint32_t> first, list;
  BodiesNear(const SolidMask& m, int dim, const std::vector<Body>& bodies) {
    first.assign(m.sites() + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::uint32_t> fill;
      if (pass == 1) {
        for (std::size_t k = 0; k < m.sites(); ++k) first[k + 1] += first[k];
        list.resize(first[m.sites()]);
        fill.assign(first.begin(), first.end() - 1);
      }
      for (std::size_t b = 0; b < bodies.size(); ++b) {
        const Vec3 ext = boundingExtent(bodies[b]);
        std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
        for (int a = 0; a < dim; ++a) {
          const double u0 = (bodies[b].centre[a] - ext[a] - m.origin[a]) / m.dx;
          const double u1 = (bodies[b].centre[a] + ext[a] - m.origin[a]) / m.dx;
          lo[a] = int(std::max(0.0, std::floor(u0) - 2.0));
          hi[a] = int(std::min(double(m.dims[a] - 1), std::floor(u1) + 2.0));
        }
        for (int k = lo[2]; k <= hi[2]; ++k)
          for (int j = lo[1]; j <= hi[1]; ++j)
            for (int i = lo[0]; i <= hi[0]; ++i) {
              const std::array<int, 3> s{i, j, k};
              Vec3 rlo{0, 0, 0}, rhi{0, 0, 0};
              for (int a = 0; a < dim; ++a) rlo[a] = m.origin[a] + (s[a] - 0.5) * m.dx, rhi[a] = rlo[a] + 2.0 * m.dx;
              if (!mayTouch(dim, bodies[b], rlo, rhi)) continue;
              const std::size_t site = m.index(i, j, k);
              if (pass == 0) ++first[site + 1];
              else list[fill[site]++] = std::uint32_t(b);
            }
      }
    }
  }
  /// The bodies near site s (a site of the column).
  void of(const SolidMask& m, const std::array<int, 3>& s, const std::vector<Body>& bodies,
          std::vector<const Body*>& out) const {
    out.clear();
    const std::size_t k = m.index(s[0], s[1], s[2]);
    for (std::uint32_t e = first[k]; e < first[k + 1]; ++e) out.push_back(&bodies[list[e]]);
  }
};

/// Solid of the bodies in [lo, hi]: spheres (circles) summed, each cut exactly (an overlap counts
/// twice), plates as their union.
double solidIn(int dim, const std::vector<const Sphere*>& bodies, const Vec3& lo, const Vec3& hi) {
  double v = 0.0;
  for (const Sphere* b : bodies)
    v += dim == 2 ? circleBoxArea(b->centre, b->radius, lo, hi) : sphereBoxVolume(b->centre, b->radius, lo, hi);
  return v;
}
double solidIn(int, const std::vector<const Cuboid*>& plates, const Vec3& lo, const Vec3& hi) {
  return cuboidUnionBoxVolume(plates, lo, hi);
}

/// Fluid fraction of every cell, on the OpenMP threads.
template <class Body>
std::vector<double> fluidFractions(const SolidMask& m, int dim, const std::vector<Body>& bodies) {
  const BodiesNear<Body> near(m, dim, bodies);
  std::vector<double> phi(m.sites(), 1.0);
  const double cell = std::pow(m.dx, dim);
  // Exceptions must not leave an OpenMP region: the first one is kept and rethrown.
  std::string failure;
#pragma omp parallel
  {
    std::vector<const Body*> cands;
#pragma omp for schedule(dynamic, 256)
    for (long k = 0; k < long(m.sites()); ++k) {
      if (near.first[std::size_t(k)] == near.first[std::size_t(k) + 1]) continue;
      const std::array<int, 3> s{int(k % m.dims[0]), int((k / m.dims[0]) % m.dims[1]), int(k / (long(m.dims[0]) * m.dims[1]))};
      near.of(m, s, bodies, cands);
      Vec3 lo{0, 0, 0}, hi{0, 0, 0};
      for (int a = 0; a < dim; ++a) lo[a] = m.origin[a] + s[a] * m.dx, hi[a] = lo[a] + m.dx;
      try {
        phi[std::size_t(k)] = std::clamp(1.0 - solidIn(dim, cands, lo, hi) / cell, 0.0, 1.0);
      } catch (const std::exception& e) {
#pragma omp critical(subvoxel_failure)
        if (failure.empty()) failure = e.what();
      }
    }
  }
  if (!failure.empty()) throw std::invalid_argument(failure);
  return phi;
}

/// Every particle's pair apertures from the bodies, on the OpenMP threads.
template <class Body>
void pairApertures(ParticleSet& p, const SolidMask& m, const std::vector<double>& phi, const std::vector<Body>& bodies,
                   const PeriodicAxes& periodic) {
  const int dim = p.dim, axis = p.axis;
  const double cell = std::pow(m.dx, dim);
  const SiteIndex index(p, m, phi, periodic);
  const BodiesNear<Body> near(m, dim, bodies);
  const int slots = apertureSlots(dim);
  p.aperture.assign(p.size() * std::size_t(slots), 1.0f);
  std::string failure;
#pragma omp parallel
  {
    std::vector<const Body*> cands;
#pragma omp for schedule(dynamic, 256)
    for (long li = 0; li < long(p.size()); ++li) {
      const std::size_t i = std::size_t(li);
      const std::array<int, 3> s = index.siteOf(i);
      if (index.particleAt(s) != std::int64_t(i) || s[axis] < -1 || s[axis] >= m.dims[axis]) continue;
      std::array<int, 3> own = s;  // the inlet layer's boxes lie within the first slice's reach
      own[axis] = std::max(own[axis], 0);
      near.of(m, own, bodies, cands);
      if (cands.empty()) continue;
      for (int slot = 0; slot < slots; ++slot) {
        const std::array<int, 3> o = apertureOffset(dim, slot);
        if (index.particleAt({s[0] + o[0], s[1] + o[1], s[2] + o[2]}) < 0) continue;  // no such pair
        Vec3 lo, hi;
        if (!pairBox(m, dim, axis, periodic[std::size_t(axis)], s, o, lo, hi)) continue;
        try {
          const double solid = solidIn(dim, cands, lo, hi) / cell;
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

}  // namespace

std::vector<double> cellFluidFractions(const SolidMask& m, int dim, const std::vector<Sphere>& bodies,
                                       const PeriodicAxes& periodic) {
  return fluidFractions(m, dim, withImages(m, dim, bodies, periodic));
}

SolidMask cutCellMask(const SolidMask& m, const std::vector<double>& phi, double floor) {
  if (phi.size() != m.sites()) throw std::invalid_argument("subvoxel: fluid fractions do not match the lattice");
  SolidMask cut = m;
  for (std::size_t s = 0; s < m.sites(); ++s) cut.solid[s] = phi[s] < floor ? 1 : 0;
  return cut;
}

void applySubvoxel(ParticleSet& p, const SolidMask& m, const std::vector<double>& phi, const std::vector<Sphere>& bodies,
                   const PeriodicAxes& periodic) {
  if (phi.size() != m.sites()) throw std::invalid_argument("subvoxel: fluid fractions do not match the lattice");
  pairApertures(p, m, phi, withImages(m, p.dim, bodies, periodic), periodic);
}

std::vector<double> cellFluidFractions(const SolidMask& m, const std::vector<Cuboid>& plates, const PeriodicAxes& periodic) {
  return fluidFractions(m, 3, withImages(m, plates, periodic));
}

void applySubvoxel(ParticleSet& p, const SolidMask& m, const std::vector<double>& phi, const std::vector<Cuboid>& plates,
                   const PeriodicAxes& periodic) {
  if (phi.size() != m.sites()) throw std::invalid_argument("subvoxel: fluid fractions do not match the lattice");
  if (p.dim != 3 || p.axis != 2) throw std::invalid_argument("subvoxel: plate media are 3-D with the gradient along z");
  pairApertures(p, m, phi, withImages(m, plates, periodic), periodic);
}

SealedCutCells removeSealedCutCells(ParticleSet& p, const SolidMask& m, const std::vector<double>& phi,
                                    const PeriodicAxes& periodic) {
  if (phi.size() != m.sites()) throw std::invalid_argument("subvoxel: fluid fractions do not match the lattice");
  const int slots = apertureSlots(p.dim);
  if (p.aperture.size() != p.size() * std::size_t(slots))
    throw std::invalid_argument("subvoxel: the particle set carries no pair apertures");
  const SiteIndex index(p, m, phi, periodic);
  // Components of the graph of pairs with fluid in their box.
  std::vector<std::size_t> parent(p.size());
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::array<int, 3> s = index.siteOf(i);
    if (index.particleAt(s) != std::int64_t(i)) continue;
    for (int slot = 0; slot < slots; ++slot) {
      if (!(p.aperture[i * std::size_t(slots) + std::size_t(slot)] > 0.0f)) continue;
      const std::array<int, 3> o = apertureOffset(p.dim, slot);
      const std::int64_t j = index.particleAt({s[0] + o[0], s[1] + o[1], s[2] + o[2]});
      if (j < 0) continue;
      const std::size_t a = find(i), b = find(std::size_t(j));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<char> reaches(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] != Kind::Fluid) reaches[find(i)] = 1;
  SealedCutCells out;
  std::vector<char> counted(p.size(), 0);
  ParticleSet kept = p.frame();
  kept.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t root = find(i);
    if (p.kind[i] == Kind::Fluid && !reaches[root]) {
      ++out.particles;
      out.volume += p.volume[i];
      if (!counted[root]) counted[root] = 1, ++out.components;
      continue;
    }
    kept.add(p.position[i], p.volume[i], p.diffusivity[i], p.kind[i]);
    kept.aperture.insert(kept.aperture.end(), p.aperture.begin() + long(i * std::size_t(slots)),
                         p.aperture.begin() + long((i + 1) * std::size_t(slots)));
  }
  if (out.particles > 0) p = std::move(kept);
  return out;
}

}  // namespace poresph::geom
