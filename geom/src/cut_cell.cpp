// Circle-rectangle and sphere-box intersection volumes; see cut_cell.hpp.
#include "poresph/geom/cut_cell.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace poresph::geom {
namespace {
constexpr double kPi = 3.14159265358979323846;

/// Integral of sqrt(r^2 - u^2) from 0 to u, |u| <= r.
double halfChordIntegral(double u, double r) {
  const double q = std::clamp(u / r, -1.0, 1.0);
  return 0.5 * r * r * (q * std::sqrt(std::max(0.0, 1.0 - q * q)) + std::asin(q));
}

/// 2-D, the centre at the origin: area of the disc of radius r inside [x0, x1] x [y0, y1].
double centredCircleBoxArea(double r, double x0, double x1, double y0, double y1) {
  const double a = std::max(x0, -r), b = std::min(x1, r);
  if (!(a < b) || !(y0 < y1) || r <= 0.0) return 0.0;
  // Between these abscissae each of top = min(y1, s) and bottom = max(y0, -s), s = sqrt(r^2 - u^2),
  // keeps one branch, and the chord either meets [y0, y1] or does not.
  std::array<double, 6> cuts{a, b, a, a, a, a};
  int n = 2;
  for (double y : {y0, y1})
    if (std::abs(y) < r) {
      const double u = std::sqrt(r * r - y * y);
      for (double v : {-u, u})
        if (v > a && v < b) cuts[std::size_t(n++)] = v;
    }
  std::sort(cuts.begin(), cuts.begin() + n);
  double area = 0.0;
  for (int k = 0; k + 1 < n; ++k) {
    const double u0 = cuts[std::size_t(k)], u1 = cuts[std::size_t(k) + 1];
    if (!(u0 < u1)) continue;
    const double um = 0.5 * (u0 + u1), sm = std::sqrt(std::max(0.0, r * r - um * um));
    const bool top_is_circle = sm < y1, bottom_is_circle = -sm > y0;
    if (std::min(y1, sm) <= std::max(y0, -sm)) continue;  // the chord misses the strip here
    const double chord = halfChordIntegral(u1, r) - halfChordIntegral(u0, r);
    area += (top_is_circle ? chord : y1 * (u1 - u0)) - (bottom_is_circle ? -chord : y0 * (u1 - u0));
  }
  return area;
}

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on the Legendre recurrence).
struct GaussLegendre {
  static constexpr int kPoints = 24;
  std::array<double, kPoints> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < kPoints; ++i) {
      double z = std::cos(kPi * (i + 0.75) / (kPoints + 0.5)), dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;
        for (int k = 2; k <= kPoints; ++k) {
          const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = kPoints * (z * p1 - p0) / (z * z - 1.0);
        const double step = p1 / dp;
        z -= step;
        if (std::abs(step) < 1e-16) break;
      }
      x[std::size_t(i)] = z;
      w[std::size_t(i)] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};

}  // namespace

double circleBoxArea(const Vec3& c, double r, const Vec3& lo, const Vec3& hi) {
  return centredCircleBoxArea(r, lo[0] - c[0], hi[0] - c[0], lo[1] - c[1], hi[1] - c[1]);
}

double sphereBoxVolume(const Vec3& c, double r, const Vec3& lo, const Vec3& hi) {
  const double x0 = lo[0] - c[0], x1 = hi[0] - c[0], y0 = lo[1] - c[1], y1 = hi[1] - c[1];
  const double a = std::max(lo[2] - c[2], -r), b = std::min(hi[2] - c[2], r);
  if (!(a < b) || r <= 0.0 || !(x0 < r && x1 > -r && y0 < r && y1 > -r)) return 0.0;
  // Most boxes near a sphere lie wholly outside or wholly inside it (a DEM column's cut cells at
  // 0.05 mm are a few % of them): those need no quadrature.
  const double z0 = lo[2] - c[2], z1 = hi[2] - c[2];
  auto nearest = [](double l, double h) { return l > 0.0 ? l : h < 0.0 ? -h : 0.0; };
  auto farthest = [](double l, double h) { return std::max(std::abs(l), std::abs(h)); };
  const double n2 = nearest(x0, x1) * nearest(x0, x1) + nearest(y0, y1) * nearest(y0, y1) + nearest(z0, z1) * nearest(z0, z1);
  if (n2 >= r * r) return 0.0;
  const double f2 = farthest(x0, x1) * farthest(x0, x1) + farthest(y0, y1) * farthest(y0, y1) + farthest(z0, z1) * farthest(z0, z1);
  if (f2 <= r * r) return (x1 - x0) * (y1 - y0) * (z1 - z0);
  if (x0 <= -r && x1 >= r && y0 <= -r && y1 >= r)  // every slice whole: the spherical segment
    return kPi * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0);
  // The slice's area is smooth in z except where its circle (radius sqrt(r^2 - z^2)) touches an
  // edge line or passes a corner of the rectangle: split there.
  std::vector<double> cuts{a, b};
  for (double d2 : {x0 * x0, x1 * x1, y0 * y0, y1 * y1, x0 * x0 + y0 * y0, x0 * x0 + y1 * y1, x1 * x1 + y0 * y0,
                    x1 * x1 + y1 * y1})
    if (d2 < r * r) {
      const double z = std::sqrt(r * r - d2);
      for (double v : {-z, z})
        if (v > a && v < b) cuts.push_back(v);
    }
  std::sort(cuts.begin(), cuts.end());
  static const GaussLegendre gl;
  double volume = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double z0 = cuts[k], z1 = cuts[k + 1];
    if (!(z0 < z1)) continue;
    // z = mid - half cos t, t in [0, pi]: the square-root behaviour at both ends becomes smooth.
    const double mid = 0.5 * (z0 + z1), half = 0.5 * (z1 - z0);
    double sum = 0.0;
    for (int i = 0; i < GaussLegendre::kPoints; ++i) {
      const double t = 0.5 * kPi * (gl.x[std::size_t(i)] + 1.0);
      const double z = mid - half * std::cos(t);
      const double rho = std::sqrt(std::max(0.0, r * r - z * z));
      sum += gl.w[std::size_t(i)] * std::sin(t) * centredCircleBoxArea(rho, x0, x1, y0, y1);
    }
    volume += sum * half * 0.5 * kPi;
  }
  return volume;
}

}  // namespace poresph::geom
