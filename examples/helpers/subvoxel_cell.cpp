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

#include "poresph/geom/cut_cell.hpp"
#include "poresph/geom/inline_array.hpp"
#include "cell_problem.hpp"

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
      if (t != "staircase" && t != "volume" && t != "volume_D" && t != "volume_invD" && t != "pairbox") {
        std::fprintf(stderr, "treatment: unknown %s\n", t.c_str());
        return 2;
      }
      const cell_problem::CellResult res = cell_problem::solveCell(
          dim, {N, N, N}, phi, floor_phi, dim - 1,
          [&](std::size_t si, std::size_t sj, const std::array<int, 3>& ijk, const std::array<int, 3>& o) {
            const double pi = phi[si], pj = phi[sj];
            if (t == "staircase" || t == "volume") return pi * pj;
            if (t == "volume_D") return pi * pj * 2.0 * pi * pj / (pi + pj);
            if (t == "volume_invD") return pi * pj * 2.0 / (pi + pj);
            Vec3 lo{0, 0, 0};
            for (int e = 0; e < dim; ++e) lo[e] = (o[e] == 0 ? ijk[e] : std::min(ijk[e], ijk[e] + o[e]) + 0.5) * dx;
            return cell.fluid(lo);
          });
      const double sigma = res.sigma, nm = res.porosity, tau = res.tau;
      const double ref = dim == 2 ? poresph::geom::squareArrayTortuosity(n) : 0.0;
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%d,%s,%.4f,%d,%.2f,%.5f,%.5f,%.5f,%.5f,%.3f,%ld,%ld,%.2f\n", dim, t.c_str(), n, N, r / dx, nm, sigma,
                  tau, ref, ref > 0 ? 100 * (tau / ref - 1) : 0.0, res.iterations, res.unknowns, secs);
      std::fflush(stdout);
    }
}
