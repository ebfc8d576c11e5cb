// Exact solid volumes of sphere sets in boxes: slab caps, circle-rectangle areas, lenses.
#include "dem_volume.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "poresph/geom/sphere_pack.hpp"

namespace poresph::geom::dem {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Volume of the part of a sphere of radius r below height h measured from its bottom (0 <= h <= 2r).
double capBelow(double r, double h) {
  h = std::clamp(h, 0.0, 2.0 * r);
  return kPi * h * h * (3.0 * r - h) / 3.0;
}

// Antiderivative of sqrt(rho^2 - x^2).
double halfChordIntegral(double rho, double x) {
  x = std::clamp(x, -rho, rho);
  return 0.5 * (x * std::sqrt(std::max(0.0, rho * rho - x * x)) + rho * rho * std::asin(x / rho));
}

// Area of the disc of radius rho centred at the origin inside [x0, x1] x [y0, y1], exactly: split
// x where the chord's ends cross y0 or y1; on each piece the top is y1 or +s(x), the bottom y0 or
// -s(x), s = sqrt(rho^2 - x^2), both integrable in closed form.
double discRectangleArea(double rho, double x0, double x1, double y0, double y1) {
  const double a = std::max(x0, -rho), b = std::min(x1, rho);
  if (rho <= 0 || a >= b || y0 >= y1) return 0.0;
  std::vector<double> cut{a, b};
  for (double y : {y0, y1})
    if (std::abs(y) < rho) {
      const double t = std::sqrt(rho * rho - y * y);
      for (double c : {-t, t})
        if (c > a && c < b) cut.push_back(c);
    }
  std::sort(cut.begin(), cut.end());
  double area = 0;
  for (std::size_t k = 0; k + 1 < cut.size(); ++k) {
    const double p = cut[k], q = cut[k + 1], m = 0.5 * (p + q);
    const double s = std::sqrt(std::max(0.0, rho * rho - m * m));
    const bool top_is_y1 = y1 < s, bottom_is_y0 = y0 > -s;
    const double top = top_is_y1 ? y1 : s, bottom = bottom_is_y0 ? y0 : -s;
    if (top <= bottom) continue;
    const double chord = halfChordIntegral(rho, q) - halfChordIntegral(rho, p);
    area += (top_is_y1 ? y1 * (q - p) : chord) - (bottom_is_y0 ? y0 * (q - p) : -chord);
  }
  return area;
}

struct SliceArgs {
  const Sphere* s;
  const Vec3* lo;
  const Vec3* hi;
};

double sliceArea(double z, void* params) {
  const auto* a = static_cast<const SliceArgs*>(params);
  const Sphere& s = *a->s;
  const double dz = z - s.centre[2];
  const double rho = std::sqrt(std::max(0.0, s.radius * s.radius - dz * dz));
  return discRectangleArea(rho, (*a->lo)[0] - s.centre[0], (*a->hi)[0] - s.centre[0], (*a->lo)[1] - s.centre[1],
                           (*a->hi)[1] - s.centre[1]);
}
}  // namespace

double sphereSlabVolume(double zc, double r, double z0, double z1) {
  return capBelow(r, z1 - (zc - r)) - capBelow(r, z0 - (zc - r));
}

double sphereBoxVolume(const Sphere& s, const Vec3& lo, const Vec3& hi) {
  const double r = s.radius;
  const double z0 = std::max(lo[2], s.centre[2] - r), z1 = std::min(hi[2], s.centre[2] + r);
  if (z0 >= z1) return 0.0;
  const bool inside_xy = s.centre[0] - r >= lo[0] && s.centre[0] + r <= hi[0] && s.centre[1] - r >= lo[1] &&
                         s.centre[1] + r <= hi[1];
  if (inside_xy) return sphereSlabVolume(s.centre[2], r, z0, z1);
  if (s.centre[0] + r <= lo[0] || s.centre[0] - r >= hi[0] || s.centre[1] + r <= lo[1] || s.centre[1] - r >= hi[1])
    return 0.0;
  SliceArgs args{&s, &lo, &hi};
  gsl_function fn{&sliceArea, &args};
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(200);
  double value = 0, err = 0;
  gsl_error_handler_t* old = gsl_set_error_handler_off();  // a tolerance miss is not fatal here
  gsl_integration_qags(&fn, z0, z1, 1e-16 * r * r * r, 1e-11, 200, ws, &value, &err);
  gsl_set_error_handler(old);
  gsl_integration_workspace_free(ws);
  return value;
}

double lensVolume(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  const double rs = std::min(r1, r2);
  if (d <= std::abs(r1 - r2)) return 4.0 / 3.0 * kPi * rs * rs * rs;
  const double h = r1 + r2 - d;
  return kPi * h * h * (d * d + 2.0 * d * (r1 + r2) - 3.0 * (r1 - r2) * (r1 - r2)) / (12.0 * d);
}

double solidVolumePeriodicSlab(const std::vector<Sphere>& spheres, double box_x, double box_y, double z0, double z1) {
  double v = 0;
  for (const Sphere& s : spheres) v += sphereSlabVolume(s.centre[2], s.radius, z0, z1);
  // Lenses, counted twice above. All pairs: a few calls per packing, ~1e6 cheap tests at the
  // paper's size, and no ordering to get wrong across the wrap.
  for (std::size_t i = 0; i < spheres.size(); ++i)
    for (std::size_t j = i + 1; j < spheres.size(); ++j) {
      const Sphere &a = spheres[i], &b = spheres[j];
      double d[3] = {b.centre[0] - a.centre[0], b.centre[1] - a.centre[1], b.centre[2] - a.centre[2]};
      d[0] -= box_x * std::round(d[0] / box_x);
      d[1] -= box_y * std::round(d[1] / box_y);
      const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], rs = a.radius + b.radius;
      if (d2 >= rs * rs || d2 == 0) continue;
      const double t = (d2 + a.radius * a.radius - b.radius * b.radius) / (2.0 * d2);
      const double zc = a.centre[2] + t * d[2];
      if (zc >= z0 && zc <= z1) v -= lensVolume(a.radius, b.radius, std::sqrt(d2));
    }
  return v;
}

}  // namespace poresph::geom::dem

namespace poresph::geom {

double solidVolumeInBox(const std::vector<Sphere>& spheres, const Vec3& lo, const Vec3& hi) {
  double v = 0;
  double rmax = 0;
  for (const auto& s : spheres) {
    v += dem::sphereBoxVolume(s, lo, hi);
    rmax = std::max(rmax, s.radius);
  }
  // Lenses (counted twice above), attributed to the box when the centre of their base disc is inside.
  std::vector<std::size_t> order(spheres.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return spheres[a].centre[0] < spheres[b].centre[0] || (spheres[a].centre[0] == spheres[b].centre[0] && a < b);
  });
  for (std::size_t p = 0; p < order.size(); ++p) {
    const Sphere& a = spheres[order[p]];
    for (std::size_t q = p + 1; q < order.size(); ++q) {
      const Sphere& b = spheres[order[q]];
      if (b.centre[0] - a.centre[0] >= a.radius + rmax) break;
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (b.centre[k] - a.centre[k]) * (b.centre[k] - a.centre[k]);
      const double d = std::sqrt(d2);
      if (d >= a.radius + b.radius || d == 0) continue;
      const double t = (d2 + a.radius * a.radius - b.radius * b.radius) / (2.0 * d2);
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        const double c = a.centre[k] + t * (b.centre[k] - a.centre[k]);
        inside = inside && c >= lo[k] && c <= hi[k];
      }
      if (inside) v -= dem::lensVolume(a.radius, b.radius, d);
    }
  }
  return v;
}

}  // namespace poresph::geom
