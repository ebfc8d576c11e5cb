// Exact voxelisation at lattice-site centres; see voxelise.hpp.
#include "poresph/geom/voxelise.hpp"

#include "periodic_images.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace poresph::geom {
namespace {

/// Index range [first, last] of sites along axis `a` whose centres lie in [lo, hi]; empty if
/// first > last.
struct IndexRange {
  int first, last;
};

IndexRange sitesWithin(const SolidMask& m, int a, double lo, double hi) {
  const double u0 = (lo - m.origin[a]) / m.dx - 0.5;
  const double u1 = (hi - m.origin[a]) / m.dx - 0.5;
  // Clamp in floating point first so that huge bodies cannot overflow int.
  const double top = m.dims[a] - 1;
  const int first = int(std::ceil(std::clamp(u0, -1.0, top + 1.0)));
  const int last = int(std::floor(std::clamp(u1, -1.0, top + 1.0)));
  return {std::max(first, 0), std::min(last, m.dims[a] - 1)};
}

double centre(const SolidMask& m, int a, int i) { return m.origin[a] + (i + 0.5) * m.dx; }

template <class Inside>
std::size_t fill(SolidMask& m, const IndexRange (&r)[3], Inside inside, std::vector<std::size_t>* changed) {
  std::size_t added = 0;
  for (int k = r[2].first; k <= r[2].last; ++k)
    for (int j = r[1].first; j <= r[1].last; ++j)
      for (int i = r[0].first; i <= r[0].last; ++i) {
        const std::size_t idx = m.index(i, j, k);
        if (m.solid[idx]) continue;
        if (!inside(centre(m, 0, i), centre(m, 1, j), centre(m, 2, k))) continue;
        m.solid[idx] = 1;
        ++added;
        if (changed) changed->push_back(idx);
      }
  return added;
}

/// The sphere (circle in 2-D) of centre `c`, clipped at the column faces.
std::size_t sphereAt(SolidMask& m, int dim, const Vec3& c, double radius, std::vector<std::size_t>* changed) {
  IndexRange r[3];
  for (int a = 0; a < 3; ++a)
    r[a] = a < dim ? sitesWithin(m, a, c[a] - radius, c[a] + radius) : IndexRange{0, 0};
  const double r2 = radius * radius;
  if (dim == 2)
    return fill(m, r, [&](double x, double y, double) {
      return (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) <= r2;
    }, changed);
  return fill(m, r, [&](double x, double y, double z) {
    return (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]) <= r2;
  }, changed);
}

/// The cuboid, clipped at the column faces; `ext`: half-extents of its axis-aligned bounding box.
std::size_t cuboidAt(SolidMask& m, const Cuboid& c, const Vec3& ext, std::vector<std::size_t>* changed) {
  IndexRange r[3];
  for (int e = 0; e < 3; ++e) r[e] = sitesWithin(m, e, c.centre[e] - ext[e], c.centre[e] + ext[e]);
  return fill(m, r, [&](double x, double y, double z) {
    const double d[3] = {x - c.centre[0], y - c.centre[1], z - c.centre[2]};
    for (int a = 0; a < 3; ++a) {
      const double s = d[0] * c.axis[a][0] + d[1] * c.axis[a][1] + d[2] * c.axis[a][2];
      if (std::abs(s) > c.half[a]) return false;
    }
    return true;
  }, changed);
}

}  // namespace

int sitesAlong(double length, double dx) {
  // Halves round up, robustly: 17.5 mm / 0.2 mm is 87.4999... in floating point and must give 88.
  return std::max(1, int(std::floor(length / dx + 0.5 + 1e-9)));
}

SolidMask makeLattice(int dim, const Vec3& size, double dx) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("dim: must be 2 or 3, got " + std::to_string(dim));
  if (!(dx > 0.0) || !std::isfinite(dx)) throw std::invalid_argument("dx: must be a positive length");
  SolidMask m;
  m.dx = dx;
  m.origin = {0, 0, 0};
  m.dims = {1, 1, 1};
  for (int a = 0; a < dim; ++a) {
    if (!(size[a] > 0.0) || !std::isfinite(size[a]))
      throw std::invalid_argument("size: every column extent must be a positive length");
    if (size[a] / dx > 1e5) throw std::invalid_argument("dx: more than 100000 sites along one axis");
    m.dims[a] = sitesAlong(size[a], dx);
  }
  m.solid.assign(m.sites(), 0);
  return m;
}

std::size_t addSphere(SolidMask& m, int dim, const Sphere& s, std::vector<std::size_t>* changed,
                      const PeriodicAxes& periodic) {
  return detail::forEachImage(m, dim, s.centre, {s.radius, s.radius, s.radius}, periodic, 0.0,
                              [&](const Vec3& c) { return sphereAt(m, dim, c, s.radius, changed); });
}

std::size_t addCuboid(SolidMask& m, const Cuboid& c, std::vector<std::size_t>* changed, const PeriodicAxes& periodic) {
  const Vec3 ext = detail::boundingHalfExtents(c);
  return detail::forEachImage(m, 3, c.centre, ext, periodic, 0.0, [&](const Vec3& centre) {
    Cuboid image = c;
    image.centre = centre;
    return cuboidAt(m, image, ext, changed);
  });
}

void addSpheres(SolidMask& m, int dim, const std::vector<Sphere>& spheres, const PeriodicAxes& periodic) {
  for (const Sphere& s : spheres) addSphere(m, dim, s, nullptr, periodic);
}

std::size_t solidCount(const SolidMask& m) {
  return std::size_t(std::count(m.solid.begin(), m.solid.end(), std::uint8_t(1)));
}

double porosity(const SolidMask& m) {
  return m.sites() ? 1.0 - double(solidCount(m)) / double(m.sites()) : 0.0;
}

std::string checkResolution(double thinnest, double dx, const std::string& what) {
  std::ostringstream s;
  s.precision(3);
  const double tol = 1.0 - 1e-9;  // "0.4mm" and 2 * "0.2mm" must compare equal
  if (thinnest < dx * tol) {
    s << "dx: " << dx * 1e3 << " mm is too coarse: the thinnest " << what << " (" << thinnest * 1e3
      << " mm) is under one lattice spacing; use dx <= " << thinnest * 1e3 / 2 << " mm";
    throw std::invalid_argument(s.str());
  }
  if (thinnest < 2.0 * dx * tol) {
    s << "warning: the thinnest " << what << " (" << thinnest * 1e3 << " mm) is under 2 dx (dx = " << dx * 1e3
      << " mm): the 26-neighbour stencil can leak through it; check convergence with a finer dx";
    return s.str();
  }
  return {};
}

}  // namespace poresph::geom
