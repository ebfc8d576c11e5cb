// subvoxel_cell: the periodic unit cell of an in-line array (one circle or sphere centred in a
// cube of side pitch, every face periodic), solved as the homogenisation cell problem on the SPH
// lattice operator (h = dx, 27-point) with the pair conductance of each boundary treatment:
//   staircase    G = V^2 2F for sites whose centre is fluid (today's media)
//   volume       V_i = phi_i dx^d, D = 1:        G = V_i V_j 2F
//   volume_D     V_i = phi_i dx^d, D_i = phi_i:  G = V_i V_j 4 D_i D_j / (D_i + D_j) F
//   volume_invD  V_i = phi_i dx^d, D_i = 1/phi_i
//   pairbox      V_i = phi_i dx^d, G = dx^2d 2F c_ij, c_ij the fluid fraction of the dx^d box
//                spanning the two sites (from centre to centre along the axes where they differ,
//                the cell's width along the others)
// sigma = D_eff / D_open (D_open the same operator's with no solid), tau = n / sigma,
// n = sum V / cell. The experiment of docs/RESULTS.md section 5.2.
//
//   subvoxel_cell --dim 2 --porosity 0.6509 --cells 15,30,60
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>

#include "poresph/geom/cut_cell.hpp"
#include "poresph/geom/inline_array.hpp"
#include "poresph/kernel.hpp"

namespace {
using poresph::Vec3;

struct Cell {
  int dim, N;
  double dx, r, p;
  Vec3 c;
  /// Fluid fraction of the box lo + [0, dx]^dim, the body and its periodic images subtracted.
  double fluid(const Vec3& lo) const {
    const Vec3 hi{lo[0] + dx, lo[1] + dx, lo[2] + dx};
    double solid = 0.0;
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b)
        for (int e = (dim == 3 ? -1 : 0); e <= (dim == 3 ? 1 : 0); ++e) {
          const Vec3 ci{c[0] + a * p, c[1] + b * p, c[2] + e * p};
          solid += dim == 2 ? poresph::geom::circleBoxArea(ci, r, lo, hi) : poresph::geom::sphereBoxVolume(ci, r, lo, hi);
        }
    return std::max(0.0, 1.0 - solid / std::pow(dx, dim));
  }
  bool centreSolid(const Vec3& x) const {
    double d2 = 0;
    for (int a = 0; a < dim; ++a) {
      double d = std::remainder(x[a] - c[a], p);
      d2 += d * d;
    }
    return d2 <= r * r;
  }
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"periodic-cell sub-voxel boundary treatments"};
  int dim = 2;
  double n = 0.6509, floor_phi = 1e-12;
  std::vector<int> cells{15, 30, 60};
  std::vector<std::string> treatments{"staircase", "volume", "volume_D", "volume_invD", "pairbox"};
  app.add_option("--dim", dim);
  app.add_option("--porosity", n);
  app.add_option("--cells", cells, "sites per pitch")->delimiter(',');
  app.add_option("--treatment", treatments)->delimiter(',');
  app.add_option("--floor", floor_phi);
  CLI11_PARSE(app, argc, argv);
  const double p = 1.0, r = poresph::geom::inlineRadiusForPorosity(dim, p, n);
  std::printf("dim,treatment,porosity,sites_per_pitch,r_over_dx,n_model,sigma,tau,pmm_tau,error_pct,cg_iterations,unknowns,seconds\n");
  for (const std::string& t : treatments)
    for (int N : cells) {
      const auto t0 = std::chrono::steady_clock::now();
      const double dx = p / N;
      Cell cell{dim, N, dx, r, p, {0.5 * p, 0.5 * p, dim == 3 ? 0.5 * p : 0.0}};
      const int nz = dim == 3 ? N : 1;
      const std::size_t sites = std::size_t(N) * N * nz;
      std::vector<double> phi(sites);
      auto at = [&](int i, int j, int k) { return std::size_t(((i + N) % N) + N * (((j + N) % N) + N * ((k + nz) % nz))); };
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < N; ++j)
          for (int i = 0; i < N; ++i) {
            const Vec3 x{(i + 0.5) * dx, (j + 0.5) * dx, dim == 3 ? (k + 0.5) * dx : 0.0};
            phi[at(i, j, k)] = t == "staircase" ? (cell.centreSolid(x) ? 0.0 : 1.0) : cell.fluid({i * dx, j * dx, k * dx});
          }
      std::vector<long> unknown(sites, -1);
      long nu = 0;
      double vsum = 0.0;
      for (std::size_t s = 0; s < sites; ++s)
        if (phi[s] > floor_phi) unknown[s] = nu++, vsum += phi[s];
      const poresph::CubicSpline kernel(dim, dx);
      std::vector<Eigen::Triplet<double>> trip;
      Eigen::VectorXd f = Eigen::VectorXd::Zero(nu);
      struct Pair {
        long a, b;
        double g, dz;
      };
      std::vector<Pair> pairs;
      double open = 0.0;  // sum over ordered pairs of G_open dz^2, G in units of dx^2d
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < N; ++j)
          for (int i = 0; i < N; ++i)
            for (int c = -1; c <= (dim == 3 ? 1 : 0); ++c)
              for (int b = -1; b <= 1; ++b)
                for (int a = -1; a <= 1; ++a) {
                  if (dim == 2 && c != -1) continue;
                  const int o[3] = {a, b, dim == 3 ? c : 0};
                  if (o[0] == 0 && o[1] == 0 && o[2] == 0) continue;
                  const double rr = dx * std::sqrt(double(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]));
                  const double F = kernel.F(rr), dz = o[dim - 1] * dx;
                  open += 2.0 * F * dz * dz;
                  const std::size_t si = at(i, j, k), sj = at(i + o[0], j + o[1], k + o[2]);
                  const long ui = unknown[si], uj = unknown[sj];
                  if (ui < 0 || uj < 0) continue;
                  const double pi = phi[si], pj = phi[sj];
                  double g = 0.0;
                  if (t == "staircase" || t == "volume") g = pi * pj * 2.0 * F;
                  else if (t == "volume_D") g = pi * pj * 4.0 * pi * pj / (pi + pj) * F;
                  else if (t == "volume_invD") g = pi * pj * 4.0 / (pi + pj) * F;
                  else if (t == "pairbox") {
                    const int ij[3] = {i, j, k};
                    Vec3 lo{0, 0, 0};
                    for (int e = 0; e < dim; ++e) lo[e] = (o[e] == 0 ? ij[e] : std::min(ij[e], ij[e] + o[e]) + 0.5) * dx;
                    g = cell.fluid(lo) * 2.0 * F;
                  } else {
                    std::fprintf(stderr, "treatment: unknown %s\n", t.c_str());
                    return 2;
                  }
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
      Eigen::VectorXd chi = cg.solve(f);
      // D_eff: sum over ordered pairs of G dz (dz + chi_j - chi_i) against the open sum.
      double eff = 0.0;
      for (const Pair& q : pairs) eff += q.g * q.dz * (q.dz + chi[q.b] - chi[q.a]);
      // Sign: K chi = f with K = sum G (e_i - e_j) means chi_i - chi_j ~ -(x_i - x_j): chi = -x + ...
      const double sigma = eff / open;
      const double nm = vsum / double(sites), tau = nm / sigma;
      const double ref = dim == 2 ? poresph::geom::squareArrayTortuosity(n) : 0.0;
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%d,%s,%.4f,%d,%.2f,%.5f,%.5f,%.5f,%.5f,%.3f,%ld,%ld,%.2f\n", dim, t.c_str(), n, N, r / dx, nm, sigma,
                  tau, ref, ref > 0 ? 100 * (tau / ref - 1) : 0.0, long(cg.iterations()), nu, secs);
      std::fflush(stdout);
    }
}
