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

/// A convex polyhedron: per face its plane n . x = d (n the outward unit normal) and its
/// vertices, in cyclic order, verts[begin .. begin + count). Flat, so that clipping into a
/// reused buffer allocates nothing.
struct Polyhedron {
  struct Face {
    Vec3 n;
    double d;
    std::size_t begin, count;
  };
  std::vector<Face> faces;
  std::vector<Vec3> verts;
  void clear() { faces.clear(), verts.clear(); }
  bool empty() const { return faces.empty(); }
};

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
void boxPolyhedron(const Vec3& w, Polyhedron& p) {
  const Vec3 c[8] = {{0, 0, 0},       {w[0], 0, 0},       {w[0], w[1], 0},       {0, w[1], 0},
                     {0, 0, w[2]},    {w[0], 0, w[2]},    {w[0], w[1], w[2]},    {0, w[1], w[2]}};
  const int quad[6][4] = {{0, 3, 7, 4}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 2, 6, 7}, {0, 1, 2, 3}, {4, 5, 6, 7}};
  p.clear();
  for (int f = 0; f < 6; ++f) {
    Vec3 n{0, 0, 0};
    n[std::size_t(f / 2)] = f % 2 ? 1.0 : -1.0;
    p.faces.push_back({n, f % 2 ? w[std::size_t(f / 2)] : 0.0, p.verts.size(), 4});
    for (int k : quad[f]) p.verts.push_back(c[k]);
  }
}

/// Where p lies relative to the plane of h.
enum class Side { Inside, Outside, Cut };
Side side(const Polyhedron& p, const Halfspace& h) {
  bool outside = false, inside = false;
  for (const Vec3& x : p.verts) {
    const double s = dot(h.n, x) - h.d;
    outside = outside || s > kOnPlane;
    inside = inside || s < -kOnPlane;
  }
  return !outside ? Side::Inside : !inside ? Side::Outside : Side::Cut;
}

/// A monotone stand-in for atan2(y, x) over [0, 2 pi) (in [0, 4)): enough to sort by angle.
double pseudoAngle(double x, double y) {
  const double sum = std::abs(x) + std::abs(y);
  const double r = sum > 0.0 ? x / sum : 1.0;
  return y >= 0.0 ? 1.0 - r : 3.0 + r;
}

/// out = the part of p with h.n . x <= h.d, p being cut by the plane (Sutherland-Hodgman on
/// every face, the cut closed by a new face). `cap` is scratch.
void clip(const Polyhedron& p, const Halfspace& h, Polyhedron& out, std::vector<std::pair<double, Vec3>>& cap) {
  out.clear();
  cap.clear();
  for (const Polyhedron::Face& f : p.faces) {
    const std::size_t begin = out.verts.size();
    for (std::size_t i = 0; i < f.count; ++i) {
      const Vec3& a = p.verts[f.begin + i];
      const Vec3& b = p.verts[f.begin + (i + 1) % f.count];
      const double sa = dot(h.n, a) - h.d, sb = dot(h.n, b) - h.d;
      if (sa <= kOnPlane) {
        out.verts.push_back(a);
        if (sa >= -kOnPlane) cap.emplace_back(0.0, a);
      }
      if ((sa < -kOnPlane && sb > kOnPlane) || (sa > kOnPlane && sb < -kOnPlane)) {
        const double t = sa / (sa - sb);
        const Vec3 x{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
        out.verts.push_back(x);
        cap.emplace_back(0.0, x);
      }
    }
    const std::size_t count = out.verts.size() - begin;
    if (count >= 3) out.faces.push_back({f.n, f.d, begin, count});
    else out.verts.resize(begin);
  }
  if (cap.size() < 3) return;
  // The cap is convex: its points in angular order about their centroid (duplicates, from the
  // two faces sharing a cut edge, add nothing to an area).
  Vec3 c{0, 0, 0};
  for (const auto& x : cap)
    for (int e = 0; e < 3; ++e) c[std::size_t(e)] += x.second[std::size_t(e)] / double(cap.size());
  Vec3 u{0, 0, 0};
  double far = -1.0;
  for (const auto& x : cap) {
    const Vec3 r{x.second[0] - c[0], x.second[1] - c[1], x.second[2] - c[2]};
    if (dot(r, r) > far) far = dot(r, r), u = r;
  }
  const Vec3 w = cross(h.n, u);
  for (auto& x : cap) {
    const Vec3 r{x.second[0] - c[0], x.second[1] - c[1], x.second[2] - c[2]};
    x.first = pseudoAngle(dot(r, u), dot(r, w));
  }
  std::sort(cap.begin(), cap.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  out.faces.push_back({h.n, h.d, out.verts.size(), cap.size()});
  for (const auto& x : cap) out.verts.push_back(x.second);
}

/// Volume of a convex polyhedron: (1/3) sum over faces of d_f A_f (the divergence theorem).
double volume(const Polyhedron& p) {
  double v = 0.0;
  for (const Polyhedron::Face& f : p.faces) {
    Vec3 area{0, 0, 0};  // twice the vector area
    for (std::size_t i = 0; i < f.count; ++i) {
      const Vec3 t = cross(p.verts[f.begin + i], p.verts[f.begin + (i + 1) % f.count]);
      for (int e = 0; e < 3; ++e) area[std::size_t(e)] += t[std::size_t(e)];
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

/// Scratch polyhedra, two per depth of the inclusion-exclusion, reused from call to call (sized
/// before the recursion starts: a resize would move the polyhedra it points to).
struct Scratch {
  std::vector<std::array<Polyhedron, 2>> depth;
  std::vector<std::pair<double, Vec3>> cap;
  std::vector<std::array<Halfspace, 6>> cuts;
};

/// Adds sign * |p cut by cuboid j| for every j >= first, and recurses on each non-empty cut:
/// the inclusion-exclusion sum over the subsets that start past the cuboids already in p.
double inclusionExclusion(const Polyhedron& p, std::size_t first, double sign, std::size_t level, Scratch& s) {
  double sum = 0.0;
  for (std::size_t j = first; j < s.cuts.size(); ++j) {
    const Polyhedron* q = &p;
    int next = 0;
    bool empty = false;
    for (const Halfspace& h : s.cuts[j]) {
      const Side where = side(*q, h);
      if (where == Side::Inside) continue;
      if (where == Side::Outside) {
        empty = true;
        break;
      }
      Polyhedron& out = s.depth[level][std::size_t(next)];
      clip(*q, h, out, s.cap);
      q = &out;
      next = 1 - next;
      if (q->empty()) break;
    }
    if (empty || q->empty()) continue;
    const double v = volume(*q);
    if (v <= kNegligible) continue;
    // The recursion writes deeper levels only, so q (this level's buffer or p) stays valid.
    sum += sign * v + inclusionExclusion(*q, j + 1, -sign, level + 1, s);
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
  thread_local Scratch s;
  s.cuts.clear();
  for (const Cuboid* c : cuboids) {
    if (!cuboidMayTouchBox(*c, lo, hi)) continue;
    if (boxInside(*c, lo, hi)) return box;
    s.cuts.push_back(halfspaces(*c, lo, scale));
  }
  if (s.cuts.empty()) return 0.0;
  if (s.cuts.size() > std::size_t(kMaxCuboidsPerBox))
    throw std::invalid_argument("plates: " + std::to_string(s.cuts.size()) + " plates cut one lattice cell (at most " +
                                std::to_string(kMaxCuboidsPerBox) + " for the sub-voxel volumes): use a finer dx");
  if (s.depth.size() < s.cuts.size()) s.depth.resize(s.cuts.size());
  thread_local Polyhedron unit;
  boxPolyhedron({w[0] / scale, w[1] / scale, w[2] / scale}, unit);
  const double v = inclusionExclusion(unit, 0, 1.0, 0, s);
  return std::clamp(v * scale * scale * scale, 0.0, box);
}

}  // namespace poresph::geom
