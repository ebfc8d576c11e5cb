#pragma once
// A tilted laminate of plates: parallel solid slabs with normal n = (0, cos A, sin A), tan A = q / p
// (p, q whole numbers, so that the unit cube is one period: a shift by e_y or e_z moves n . x by
// p or q slab periods Lambda = 1 / sqrt(p^2 + q^2)), solid thickness f Lambda, a slab centred at
// c0 = (1/2, 1/2, 1/2) + offset Lambda n. Invariant along x, so its cell is 1 x N x N sites. Exact
// pore-space tortuosity along axis a of a column with periodic sides, 1 / d_p,aa with
// d_p = I - n n^T: tau_xx = 1, tau_zz = 1 / cos^2 A = (p^2 + q^2) / p^2.
// laminateCell solves the cell (cell_problem.hpp) with the staircase (a site is fluid when its
// centre is) or the sub-voxel treatment of mkmedium --subvoxel on (V = phi dx^3, pair apertures
// from geom::cuboidUnionBoxVolume on the slabs as plates). Used by plate_laminate and
// tests/geom/test_plate_laminate.cpp.
//
//   PlateLaminate lam{1, 1, 0.5, 0.13};                      // 45 deg, half solid
//   double tau = laminateCell(lam, 32, true, 2).tau;         // about 2
#include <algorithm>
#include <cmath>
#include <vector>

#include "cell_problem.hpp"
#include "poresph/geom/cuboid_union_volume.hpp"
#include "poresph/geom/plate_medium.hpp"
#include "poresph/geom/subvoxel.hpp"

namespace cell_problem {

struct PlateLaminate {
  int p = 1, q = 1;
  double solid_fraction = 0.5;
  double offset = 0.0;  ///< slab centre shift along n [periods]
  double angleDeg() const { return std::atan2(double(q), double(p)) * 180.0 / 3.14159265358979323846; }
  double period() const { return 1.0 / std::sqrt(double(p * p + q * q)); }
  poresph::Vec3 normal() const { return {0.0, p * period(), q * period()}; }
  /// The exact pore-space tortuosity along axis a (1 / d_p,aa).
  double exactTau(int a) const { return 1.0 / (1.0 - normal()[std::size_t(a)] * normal()[std::size_t(a)]); }
  /// The slabs reaching into [-1/2, 3/2]^3, as plates wide enough to be infinite there.
  std::vector<poresph::geom::Cuboid> slabs() const {
    std::vector<poresph::geom::Cuboid> out;
    const poresph::Vec3 n = normal();
    const int reach = p + q + 2;
    for (int m = -reach; m <= reach; ++m) {
      const double shift = (offset + m) * period();
      out.push_back(poresph::geom::orientedPlate({0.5, 0.5 + shift * n[1], 0.5 + shift * n[2]}, 100.0, 100.0,
                                                 solid_fraction * period(), angleDeg(), 0.0, 0.0));
    }
    return out;
  }
  bool solidAt(const poresph::Vec3& x) const {
    const poresph::Vec3 n = normal();
    const double d = n[1] * (x[1] - 0.5) + n[2] * (x[2] - 0.5) - offset * period();
    return std::abs(std::remainder(d, period())) <= 0.5 * solid_fraction * period();
  }
};

/// The laminate's cell at N sites per unit length (1 x N x N sites), solved along axis.
inline CellResult laminateCell(const PlateLaminate& lam, int N, bool subvoxel, int axis) {
  const double dx = 1.0 / N, cell = dx * dx * dx;
  const std::vector<poresph::geom::Cuboid> slabs = lam.slabs();
  std::vector<const poresph::geom::Cuboid*> all;
  for (const auto& s : slabs) all.push_back(&s);
  auto fluid = [&](const poresph::Vec3& lo) {
    return 1.0 - poresph::geom::cuboidUnionBoxVolume(all, lo, {lo[0] + dx, lo[1] + dx, lo[2] + dx}) / cell;
  };
  std::vector<double> phi(std::size_t(N) * std::size_t(N));
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < N; ++j)
      phi[std::size_t(j + N * k)] = subvoxel ? fluid({0.0, j * dx, k * dx})
                                             : (lam.solidAt({0.5 * dx, (j + 0.5) * dx, (k + 0.5) * dx}) ? 0.0 : 1.0);
  return solveCell(3, {1, N, N}, phi, subvoxel ? poresph::geom::kSubvoxelFloor : 0.5, axis,
                   [&](std::size_t si, std::size_t sj, const std::array<int, 3>& s, const std::array<int, 3>& o) {
                     if (!subvoxel) return phi[si] * phi[sj];
                     poresph::Vec3 lo{0, 0, 0};
                     for (int e = 0; e < 3; ++e) lo[e] = (o[e] == 0 ? s[e] : std::min(s[e], s[e] + o[e]) + 0.5) * dx;
                     return fluid(lo);
                   });
}

}  // namespace cell_problem
