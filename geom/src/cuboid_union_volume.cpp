// Volume of a union of cuboids inside an axis-aligned box; see cuboid_union_volume.hpp.
#include "poresph/geom/cuboid_union_volume.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace poresph::geom {
namespace {

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// One face of a convex polyhedron: its plane n . x = d (n the outward unit normal) and its
/// vertices in cyclic order.
struct Face {
  Vec3 n;
  double d;
  std::vector<Vec3> v;
};
using Polyhedron = std::vector<Face>;

/// A halfspace n . x <= d.
struct Halfspace {
  Vec3 n;
  double d;
};

/// Distances below this (the box scaled to unit size) count as on the plane.
constexpr double kOnPlane = 1e-12;
/// Terms of smaller volume (box volume 1 at most) are dropped with all their supersets.
constexpr double kNegligible = 1e-14;

/// The box [0, w] as a polyhedron.
Polyhedron boxPolyhedron(const Vec3& w) {
  const Vec3 c[8] = {{0, 0, 0},       {w[0], 0, 0},       {w[0], w[1], 0},       {0, w[1], 0},
                     {0, 0, w[2]},    {w[0], 0, w[2]},    {w[0], w[1], w[2]},    {0, w[1], w[2]}};
  return {{{-1, 0, 0}, 0.0, {c[0], c[3], c[7], c[4]}}, {{1, 0, 0}, w[0], {c[1], c[2], c[6], c[5]}},
          {{0, -1, 0}, 0.0, {c[0], c[1], c[5], c[4]}}, {{0, 1, 0}, w[1], {c[3], c[2], c[6], c[7]}},
          {{0, 0, -1}, 0.0, {c[0], c[1], c[2], c[3]}}, {{0, 0, 1}, w[2], {c[4], c[5], c[6], c[7]}}};
}

/// The part of p with h.n . x <= h.d (Sutherland-Hodgman on every face, the cut closed by a new
/// face). Returns p itself when no vertex lies beyond the plane, an empty polyhedron when none
/// lies strictly inside.
Polyhedron clip(const Polyhedron& p, const Halfspace& h) {
  bool outside = false, inside = false;
  for (const Face& f : p)
    for (const Vec3& x : f.v) {
      const double s = dot(h.n, x) - h.d;
      outside = outside || s > kOnPlane;
      inside = inside || s < -kOnPlane;
    }
  if (!outside) return p;
  if (!inside) return {};
  Polyhedron out;
  out.reserve(p.size() + 1);
  std::vector<Vec3> cap;
  for (const Face& f : p) {
    Face g{f.n, f.d, {}};
    const std::size_t n = f.v.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& a = f.v[i];
      const Vec3& b = f.v[(i + 1) % n];
      const double sa = dot(h.n, a) - h.d, sb = dot(h.n, b) - h.d;
      if (sa <= kOnPlane) {
        g.v.push_back(a);
        if (sa >= -kOnPlane) cap.push_back(a);
      }
      if ((sa < -kOnPlane && sb > kOnPlane) || (sa > kOnPlane && sb < -kOnPlane)) {
        const double t = sa / (sa - sb);
        const Vec3 x{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
        g.v.push_back(x);
        cap.push_back(x);
      }
    }
    if (g.v.size() >= 3) out.push_back(std::move(g));
  }
  if (cap.size() >= 3) {
    // The cap is convex: its points in angular order about their centroid (duplicates, from the
    // two faces sharing a cut edge, add nothing to an area).
    Vec3 c{0, 0, 0};
    for (const Vec3& x : cap)
      for (int e = 0; e < 3; ++e) c[e] += x[e] / double(cap.size());
    Vec3 u{0, 0, 0};
    double far = -1.0;
    for (const Vec3& x : cap) {
      const Vec3 r{x[0] - c[0], x[1] - c[1], x[2] - c[2]};
      if (dot(r, r) > far) far = dot(r, r), u = r;
    }
    const Vec3 w = cross(h.n, u);
    std::vector<std::pair<double, Vec3>> ordered;
    ordered.reserve(cap.size());
    for (const Vec3& x : cap) {
      const Vec3 r{x[0] - c[0], x[1] - c[1], x[2] - c[2]};
      ordered.emplace_back(std::atan2(dot(r, w), dot(r, u)), x);
    }
    std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    Face g{h.n, h.d, {}};
    for (const auto& o : ordered) g.v.push_back(o.second);
    out.push_back(std::move(g));
  }
  return out;
}

/// Volume of a convex polyhedron: (1/3) sum over faces of d_f A_f (the divergence theorem).
double volume(const Polyhedron& p) {
  double v = 0.0;
  for (const Face& f : p) {
    Vec3 area{0, 0, 0};  // twice the vector area
    for (std::size_t i = 0; i < f.v.size(); ++i) {
      const Vec3 t = cross(f.v[i], f.v[(i + 1) % f.v.size()]);
      for (int e = 0; e < 3; ++e) area[e] += t[e];
    }
    v += f.d * 0.5 * std::abs(dot(f.n, area));
  }
  return v / 3.0;
}

/// The six halfspaces of a cuboid, in the box's frame (origin lo, lengths divided by scale).
std::array<Halfspace, 6> halfspaces(const Cuboid& c, const Vec3& lo, double scale) {
  std::array<Halfspace, 6> h;
  const Vec3 r{c.centre[0] - lo[0], c.centre[1] - lo[1], c.centre[2] - lo[2]};
  for (int a = 0; a < 3; ++a) {
    const Vec3& n = c.axis[std::size_t(a)];
    const double m = dot(n, r) / scale, half = c.half[std::size_t(a)] / scale;
    h[std::size_t(2 * a)] = {n, m + half};
    h[std::size_t(2 * a + 1)] = {{-n[0], -n[1], -n[2]}, half - m};
  }
  return h;
}

bool boxInside(const Cuboid& c, const Vec3& lo, const Vec3& hi) {
  for (int k = 0; k < 8; ++k) {
    const Vec3 x{(k & 1 ? hi[0] : lo[0]) - c.centre[0], (k & 2 ? hi[1] : lo[1]) - c.centre[1],
                 (k & 4 ? hi[2] : lo[2]) - c.centre[2]};
    for (int a = 0; a < 3; ++a)
      if (std::abs(dot(c.axis[std::size_t(a)], x)) > c.half[std::size_t(a)]) return false;
  }
  return true;
}

/// Adds sign * |p cut by cuboid j| for every j >= first, and recurses on each non-empty cut:
/// the inclusion-exclusion sum over the subsets that start past the cuboids already in p.
double inclusionExclusion(const Polyhedron& p, const std::vector<std::array<Halfspace, 6>>& cuts, std::size_t first,
                          double sign) {
  double sum = 0.0;
  for (std::size_t j = first; j < cuts.size(); ++j) {
    Polyhedron q = p;
    for (const Halfspace& h : cuts[j]) {
      q = clip(q, h);
      if (q.empty()) break;
    }
    if (q.empty()) continue;
    const double v = volume(q);
    if (v <= kNegligible) continue;
    sum += sign * v + inclusionExclusion(q, cuts, j + 1, -sign);
  }
  return sum;
}

}  // namespace

bool cuboidMayTouchBox(const Cuboid& c, const Vec3& lo, const Vec3& hi) {
  const Vec3 bc{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  const Vec3 bh{0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1]), 0.5 * (hi[2] - lo[2])};
  const Vec3 r{c.centre[0] - bc[0], c.centre[1] - bc[1], c.centre[2] - bc[2]};
  for (int e = 0; e < 3; ++e) {  // the box's axes
    double reach = bh[std::size_t(e)];
    for (int a = 0; a < 3; ++a) reach += c.half[std::size_t(a)] * std::abs(c.axis[std::size_t(a)][std::size_t(e)]);
    if (std::abs(r[std::size_t(e)]) > reach) return false;
  }
  for (int a = 0; a < 3; ++a) {  // the cuboid's axes
    const Vec3& n = c.axis[std::size_t(a)];
    const double reach = c.half[std::size_t(a)] + bh[0] * std::abs(n[0]) + bh[1] * std::abs(n[1]) + bh[2] * std::abs(n[2]);
    if (std::abs(dot(n, r)) > reach) return false;
  }
  return true;
}

double cuboidUnionBoxVolume(const std::vector<const Cuboid*>& cuboids, const Vec3& lo, const Vec3& hi) {
  const Vec3 w{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  if (!(w[0] > 0.0 && w[1] > 0.0 && w[2] > 0.0)) return 0.0;
  const double box = w[0] * w[1] * w[2];
  const double scale = std::max({w[0], w[1], w[2]});
  std::vector<std::array<Halfspace, 6>> cuts;
  for (const Cuboid* c : cuboids) {
    if (!cuboidMayTouchBox(*c, lo, hi)) continue;
    if (boxInside(*c, lo, hi)) return box;
    cuts.push_back(halfspaces(*c, lo, scale));
  }
  if (cuts.empty()) return 0.0;
  if (cuts.size() > std::size_t(kMaxCuboidsPerBox))
    throw std::invalid_argument("plates: " + std::to_string(cuts.size()) + " plates cut one lattice cell (at most " +
                                std::to_string(kMaxCuboidsPerBox) + " for the sub-voxel volumes): use a finer dx");
  const double v = inclusionExclusion(boxPolyhedron({w[0] / scale, w[1] / scale, w[2] / scale}), cuts, 0, 1.0);
  return std::clamp(v * scale * scale * scale, 0.0, box);
}

}  // namespace poresph::geom
