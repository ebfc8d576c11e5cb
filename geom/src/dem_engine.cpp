// The soft-sphere DEM engine: contact law, walls, neighbour list, integrator (docs/DEM.md).
#include "dem_engine.hpp"

#include <algorithm>
#include <cmath>

namespace poresph::geom::dem {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

Engine::Engine(const std::vector<V3>& centre, const std::vector<double>& radius, double density,
               const Params& p)
    : p_(p), x_(centre), r_(radius) {
  const std::size_t n = r_.size();
  v_.assign(n, V3::Zero());
  w_.assign(n, V3::Zero());
  f_.assign(n, V3::Zero());
  t_.assign(n, V3::Zero());
  m_.resize(n);
  inertia_.resize(n);
  gn_wall_.resize(n);
  gt_wall_.resize(n);
  wall_xi_.assign(n, {});
  for (auto& s : wall_xi_) s.fill(V3::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    m_[i] = density * 4.0 / 3.0 * kPi * r_[i] * r_[i] * r_[i];
    inertia_[i] = 0.4 * m_[i] * r_[i] * r_[i];
    // A wall has infinite mass: the effective mass of a sphere-wall contact is the sphere's.
    gn_wall_[i] = 2.0 * p_.zeta * std::sqrt(m_[i] * p_.kn);
    gt_wall_[i] = 2.0 * p_.zeta * std::sqrt(m_[i] * p_.kt);
  }
  rebuild();
}

V3 Engine::separation(const V3& a, const V3& b) const {
  V3 d = b - a;
  if (p_.periodic_sides) {
    d.x() -= p_.box_x * std::round(d.x() / p_.box_x);
    d.y() -= p_.box_y * std::round(d.y() / p_.box_y);
  }
  return d;
}

void Engine::wallOverlaps(std::size_t i, double (&delta)[kWalls]) const {
  const V3& x = x_[i];
  const double r = r_[i];
  const bool walls = !p_.periodic_sides;
  delta[0] = walls ? r - x.x() : -1.0;
  delta[1] = walls ? x.x() + r - p_.box_x : -1.0;
  delta[2] = walls ? r - x.y() : -1.0;
  delta[3] = walls ? x.y() + r - p_.box_y : -1.0;
  delta[4] = r - x.z();
  delta[5] = plate_on ? x.z() + r - plate_z : -1.0;
}

// Verlet list of all pairs closer than r_i + r_j + skin, found through a cell list of cell size
// >= 2 r_max + skin, sorted by (i, j). Tangential springs carry over from the old list by a merge.
// With periodic sides the neighbour cells wrap; on a box of fewer than three cells a cell can be
// its own neighbour twice, hence the de-duplication.
void Engine::rebuild() {
  const int n = static_cast<int>(r_.size());
  const double rmax = *std::max_element(r_.begin(), r_.end());
  const double c = 2.0 * rmax + p_.skin;
  double zlo = x_[0].z(), zhi = x_[0].z();
  for (const auto& x : x_) {
    zlo = std::min(zlo, x.z());
    zhi = std::max(zhi, x.z());
  }
  const int nx = std::max(1, static_cast<int>(p_.box_x / c));
  const int ny = std::max(1, static_cast<int>(p_.box_y / c));
  const int nz = static_cast<int>((zhi - zlo) / c) + 1;
  const double hx = p_.box_x / nx, hy = p_.box_y / ny;
  auto cellOf = [&](const V3& x, int& ix, int& iy, int& iz) {
    ix = std::clamp(static_cast<int>(std::floor(x.x() / hx)), 0, nx - 1);
    iy = std::clamp(static_cast<int>(std::floor(x.y() / hy)), 0, ny - 1);
    iz = std::clamp(static_cast<int>(std::floor((x.z() - zlo) / c)), 0, nz - 1);
  };
  std::vector<int> head(static_cast<std::size_t>(nx) * ny * nz, -1), next(n, -1);
  for (int i = n - 1; i >= 0; --i) {
    int ix, iy, iz;
    cellOf(x_[i], ix, iy, iz);
    const std::size_t cell = (static_cast<std::size_t>(iz) * ny + iy) * nx + ix;
    next[i] = head[cell];
    head[cell] = i;
  }

  // The cells next to index c along an axis of m cells, each once.
  auto neighbours = [&](int c, int m, std::vector<int>& out) {
    out.clear();
    if (!p_.periodic_sides) {
      for (int k = std::max(0, c - 1); k <= std::min(m - 1, c + 1); ++k) out.push_back(k);
      return;
    }
    for (int k = c - 1; k <= c + 1; ++k) out.push_back((k % m + m) % m);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  };
  std::vector<Pair> fresh;
  fresh.reserve(pairs_.size() + 16);
  std::vector<int> found, cx, cy;
  for (int i = 0; i < n; ++i) {
    int ix, iy, iz;
    cellOf(x_[i], ix, iy, iz);
    neighbours(ix, nx, cx);
    neighbours(iy, ny, cy);
    found.clear();
    for (int kz = std::max(0, iz - 1); kz <= std::min(nz - 1, iz + 1); ++kz)
      for (int ky : cy)
        for (int kx : cx)
          for (int j = head[(static_cast<std::size_t>(kz) * ny + ky) * nx + kx]; j >= 0; j = next[j]) {
            if (j <= i) continue;
            const double cut = r_[i] + r_[j] + p_.skin;
            if (separation(x_[i], x_[j]).squaredNorm() < cut * cut) found.push_back(j);
          }
    std::sort(found.begin(), found.end());
    for (int j : found) {
      const double meff = m_[i] * m_[j] / (m_[i] + m_[j]);
      fresh.push_back({i, j, 2.0 * p_.zeta * std::sqrt(meff * p_.kn), 2.0 * p_.zeta * std::sqrt(meff * p_.kt),
                       V3::Zero()});
    }
  }
  // Carry the contact history over: both lists are sorted by (i, j).
  std::size_t o = 0;
  for (auto& q : fresh) {
    while (o < pairs_.size() && (pairs_[o].i < q.i || (pairs_[o].i == q.i && pairs_[o].j < q.j))) ++o;
    if (o < pairs_.size() && pairs_[o].i == q.i && pairs_[o].j == q.j) q.xi = pairs_[o].xi;
  }
  pairs_.swap(fresh);
  x_built_ = x_;
}

V3 Engine::contactForce(const V3& n, double delta, const V3& vrel, double gn, double gt, double mu, V3& xi,
                        double& fn) const {
  const double vn = vrel.dot(n);  // > 0: approaching
  fn = std::max(0.0, p_.kn * delta + gn * vn);  // no attraction
  const V3 vt = vrel - vn * n;
  // Keep the spring in the current tangent plane (rotate it with the contact, same length).
  const double len = xi.norm();
  xi -= xi.dot(n) * n;
  const double len2 = xi.norm();
  if (len2 > 0) xi *= len / len2;
  xi += vt * p_.dt;
  V3 ft = -p_.kt * xi - gt * vt;
  const double ftn = ft.norm(), limit = mu * fn;
  if (ftn > limit) {  // Coulomb slip: cap the force, shorten the spring to match it
    ft *= (ftn > 0 ? limit / ftn : 0.0);
    xi = -(ft + gt * vt) / p_.kt;
  }
  return -fn * n + ft;
}

void Engine::pairForces() {
  for (auto& q : pairs_) {
    const V3 d = separation(x_[q.i], x_[q.j]);
    const double rs = r_[q.i] + r_[q.j];
    const double d2 = d.squaredNorm();
    if (d2 >= rs * rs) {
      q.xi.setZero();
      continue;
    }
    const double dist = std::sqrt(d2);
    const V3 n = d / dist;
    const V3 vrel = v_[q.i] - v_[q.j] + (r_[q.i] * w_[q.i] + r_[q.j] * w_[q.j]).cross(n);
    double fn;
    const V3 F = contactForce(n, rs - dist, vrel, q.gn, q.gt, p_.mu, q.xi, fn);
    const V3 ft = F + fn * n;
    f_[q.i] += F;
    f_[q.j] -= F;
    t_[q.i] += r_[q.i] * n.cross(ft);
    t_[q.j] += r_[q.j] * n.cross(ft);
  }
}

void Engine::wallForces() {
  plate_force_ = 0;
  const std::size_t n = r_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double r = r_[i];
    // Overlap with each wall; the unit normal points from the centre into the wall.
    double delta[kWalls];
    wallOverlaps(i, delta);
    static const V3 normal[kWalls] = {V3(-1, 0, 0), V3(1, 0, 0), V3(0, -1, 0),
                                      V3(0, 1, 0),  V3(0, 0, -1), V3(0, 0, 1)};
    for (int k = 0; k < kWalls; ++k) {
      if (delta[k] <= 0) {
        wall_xi_[i][k].setZero();
        continue;
      }
      V3 vrel = v_[i] + r * w_[i].cross(normal[k]);
      if (k == 5) vrel.z() -= plate_v;
      double fn;
      const V3 F = contactForce(normal[k], delta[k], vrel, gn_wall_[i], gt_wall_[i], p_.mu_wall, wall_xi_[i][k], fn);
      f_[i] += F;
      t_[i] += r * normal[k].cross(F + fn * normal[k]);
      if (k == 5) plate_force_ += fn;
    }
  }
}

void Engine::step() {
  double moved2 = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) moved2 = std::max(moved2, separation(x_built_[i], x_[i]).squaredNorm());
  if (4.0 * moved2 > p_.skin * p_.skin) rebuild();  // some sphere moved more than skin / 2

  for (std::size_t i = 0; i < x_.size(); ++i) {
    f_[i] = V3(0, 0, -m_[i] * p_.gravity);
    t_[i].setZero();
  }
  pairForces();
  wallForces();
  const double dt = p_.dt;
  if (p_.local_damping > 0) {
    // Each component of the unbalanced force and moment loses local_damping of its magnitude,
    // opposing the motion: damps quasi-static motion without a viscous drag on free flight ratios.
    const double a = p_.local_damping;
    for (std::size_t i = 0; i < x_.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        if (v_[i][c] != 0) f_[i][c] -= a * std::abs(f_[i][c]) * (v_[i][c] > 0 ? 1.0 : -1.0);
        if (w_[i][c] != 0) t_[i][c] -= a * std::abs(t_[i][c]) * (w_[i][c] > 0 ? 1.0 : -1.0);
      }
  }
  for (std::size_t i = 0; i < x_.size(); ++i) {
    v_[i] += f_[i] * (dt / m_[i]);
    w_[i] += t_[i] * (dt / inertia_[i]);
    x_[i] += v_[i] * dt;
    if (p_.periodic_sides) {  // back into [0, box): the cell list and the voxeliser expect it
      x_[i].x() -= p_.box_x * std::floor(x_[i].x() / p_.box_x);
      x_[i].y() -= p_.box_y * std::floor(x_[i].y() / p_.box_y);
    }
  }
  if (plate_on) plate_z += plate_v * dt;
  time_ += dt;
  ++steps_;
}

double Engine::kineticEnergy() const {
  double e = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) e += 0.5 * m_[i] * v_[i].squaredNorm();
  return e;
}

double Engine::energyScale() const {
  double e = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) e += m_[i] * p_.gravity * r_[i];
  return e;
}

double Engine::maxTop() const {
  double top = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) top = std::max(top, x_[i].z() + r_[i]);
  return top;
}

ContactStats Engine::contactStats() const {
  ContactStats s;
  double sum = 0;
  auto add = [&](double rel) {
    sum += rel;
    s.max_overlap = std::max(s.max_overlap, rel);
  };
  for (const auto& q : pairs_) {
    const double rs = r_[q.i] + r_[q.j];
    const double dist = separation(x_[q.i], x_[q.j]).norm();
    if (dist >= rs) continue;
    ++s.sphere_contacts;
    add((rs - dist) / std::min(r_[q.i], r_[q.j]));
  }
  for (std::size_t i = 0; i < x_.size(); ++i) {
    double delta[kWalls];
    wallOverlaps(i, delta);
    for (double d : delta)
      if (d > 0) {
        ++s.wall_contacts;
        add(d / r_[i]);
      }
  }
  const long total = s.sphere_contacts + s.wall_contacts;
  s.mean_overlap = total > 0 ? sum / total : 0.0;
  s.coordination = x_.empty() ? 0.0 : 2.0 * s.sphere_contacts / static_cast<double>(x_.size());
  return s;
}

}  // namespace poresph::geom::dem
