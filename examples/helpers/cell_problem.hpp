#pragma once
// The homogenisation cell problem of a periodic cell of n[0] x n[1] (x n[2]) lattice sites (every
// face periodic; a medium invariant along an axis needs one site there)
// on the SPH lattice operator (h = dx, the 3^dim - 1 neighbours, cubic-spline F): one unknown per
// site with a volume fraction above `floor`, pair conductance G_ij = m_ij 2 F(r_ij) dx^2dim, the
// treatment's multiplier m_ij given by the caller (staircase and volume: phi_i phi_j; sub-voxel
// pair apertures: the fluid fraction of the box between the sites). sigma = D_eff / D_open along
// `axis`, D_open the same operator's with m = 1 everywhere; the porosity n = mean phi, tau = n / sigma.
// Shared by subvoxel_cell (in-line arrays) and the plate laminate study and test.
//
//   CellResult r = solveCell(3, {24, 24, 24}, phi, 1e-12, 2,
//                            [&](std::size_t si, std::size_t sj, const std::array<int, 3>& s, const std::array<int, 3>& o) {
//                              return phi[si] * phi[sj]; });
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "poresph/kernel.hpp"

namespace cell_problem {

struct CellResult {
  double sigma = 0.0, porosity = 0.0, tau = 0.0;
  long iterations = 0, unknowns = 0;
};

/// phi: the sites' volume fractions, x fastest (n[2] ignored in 2-D). multiplier(si, sj, s, o): m_ij for
/// site s (index si) and its neighbour at offset o (index sj, wrapped); called for both orders.
template <class Multiplier>
CellResult solveCell(int dim, const std::array<int, 3>& n, const std::vector<double>& phi, double floor, int axis,
                     Multiplier&& multiplier) {
  const int nx = n[0], ny = n[1], nz = dim == 3 ? n[2] : 1;
  const std::size_t sites = std::size_t(nx) * std::size_t(ny) * std::size_t(nz);
  auto at = [&](int i, int j, int k) { return std::size_t(((i + nx) % nx) + nx * (((j + ny) % ny) + ny * ((k + nz) % nz))); };
  std::vector<long> unknown(sites, -1);
  long nu = 0;
  double vsum = 0.0;
  for (std::size_t s = 0; s < sites; ++s)
    if (phi[s] > floor) unknown[s] = nu++, vsum += phi[s];
  const double dx = 1.0;  // sigma is a ratio: the cell's size drops out
  const poresph::CubicSpline kernel(dim, dx);
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(nu);
  struct Pair {
    long a, b;
    double g, dz;
  };
  std::vector<Pair> pairs;
  double open = 0.0;  // sum over ordered pairs of G_open dz^2
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (int c = (dim == 3 ? -1 : 0); c <= (dim == 3 ? 1 : 0); ++c)
          for (int b = -1; b <= 1; ++b)
            for (int a = -1; a <= 1; ++a) {
              const std::array<int, 3> o{a, b, c};
              if (a == 0 && b == 0 && c == 0) continue;
              const double rr = dx * std::sqrt(double(a * a + b * b + c * c));
              const double F = kernel.F(rr), dz = o[std::size_t(axis)] * dx;
              open += 2.0 * F * dz * dz;
              const std::size_t si = at(i, j, k), sj = at(i + a, j + b, k + c);
              const long ui = unknown[si], uj = unknown[sj];
              if (ui < 0 || uj < 0) continue;
              const double g = multiplier(si, sj, std::array<int, 3>{i, j, k}, o) * 2.0 * F;
              trip.emplace_back(ui, uj, -g);
              trip.emplace_back(ui, ui, g);
              f[ui] += g * dz;
              pairs.push_back({ui, uj, g, dz});
            }
  Eigen::SparseMatrix<double> K(nu, nu);
  K.setFromTriplets(trip.begin(), trip.end());
  // The constant is K's null space: f sums to zero, CG stays in its complement.
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(1e-11);
  cg.setMaxIterations(100000);
  cg.compute(K);
  const Eigen::VectorXd chi = cg.solve(f);
  // D_eff: sum over ordered pairs of G dz (dz + chi_j - chi_i) against the open sum
  // (K chi = f with K = sum G (e_i - e_j) makes chi = -x + periodic).
  double eff = 0.0;
  for (const Pair& q : pairs) eff += q.g * q.dz * (q.dz + chi[q.b] - chi[q.a]);
  CellResult r;
  r.sigma = eff / open;
  r.porosity = vsum / double(sites);
  r.tau = r.porosity / r.sigma;
  r.iterations = long(cg.iterations());
  r.unknowns = nu;
  return r;
}

}  // namespace cell_problem
