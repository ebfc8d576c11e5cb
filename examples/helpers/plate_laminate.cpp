// plate_laminate: the tilted plate laminate of plate_laminate.hpp (parallel slabs, normal at
// atan(q / p) from the horizontal, one period per unit cube) solved as a periodic cell with the
// staircase and the sub-voxel treatment of mkmedium --subvoxel on, at several sites per unit
// length, against the exact tau_xx = 1 and tau_zz = (p^2 + q^2) / p^2. One CSV row per tilt,
// treatment and resolution, with the observed order between successive resolutions. The study of
// docs/RESULTS.md section 5.2 (plates) and docs/GEOMETRY.md.
//
//   plate_laminate --tilt 1:1,2:1 --sites 8,16,32,64
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "plate_laminate.hpp"
#include "poresph/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"plate_laminate: staircase against sub-voxel plates on a tilted laminate with an exact tau"};
  app.set_version_flag("--version", std::string(poresph::kVersion));
  std::vector<std::string> tilts{"1:1", "2:1"};
  std::vector<int> sites{8, 16, 32, 64};
  double solid = 0.5, offset = 0.13;
  app.add_option("--tilt", tilts, "p:q, normal (0, p, q): tan A = q / p")->delimiter(',')->capture_default_str();
  app.add_option("--sites", sites, "lattice sites per unit length (the cell is 1 x N x N)")->delimiter(',')->capture_default_str();
  app.add_option("--solid", solid, "solid fraction of a period")->check(CLI::Range(0.05, 0.95))->capture_default_str();
  app.add_option("--offset", offset, "slab centre shift along the normal [periods]")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::printf("# plate_laminate %s --solid %g --offset %g\n", poresph::kVersion, solid, offset);
  std::printf("p,q,angle_deg,treatment,axis,sites_per_period,thickness_over_dx,porosity,tau,exact,error_pct,order,cg_iterations,seconds\n");
  for (const std::string& t : tilts) {
    cell_problem::PlateLaminate lam;
    if (std::sscanf(t.c_str(), "%d:%d", &lam.p, &lam.q) != 2 || lam.p < 1 || lam.q < 0) {
      std::fprintf(stderr, "plate_laminate: --tilt: '%s' is not p:q with p >= 1, q >= 0\n", t.c_str());
      return 2;
    }
    lam.solid_fraction = solid;
    lam.offset = offset;
    for (const bool subvoxel : {false, true})
      for (const int axis : {0, 2}) {
        double previous = 0.0;
        int previous_n = 0;
        for (const int n : sites) {
          const auto t0 = std::chrono::steady_clock::now();
          const cell_problem::CellResult r = cell_problem::laminateCell(lam, n, subvoxel, axis);
          const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const double exact = lam.exactTau(axis), err = r.tau - exact;
          char order[32] = "";
          if (previous_n > 0 && err != 0.0 && previous != 0.0)
            std::snprintf(order, sizeof order, "%.2f", std::log(std::abs(previous / err)) / std::log(double(n) / previous_n));
          std::printf("%d,%d,%.3f,%s,%c,%d,%.2f,%.5f,%.6f,%.6f,%.4f,%s,%ld,%.2f\n", lam.p, lam.q, lam.angleDeg(),
                      subvoxel ? "subvoxel" : "staircase", "xyz"[axis], n, solid * lam.period() * n, r.porosity, r.tau,
                      exact, 100.0 * err / exact, order, r.iterations, secs);
          std::fflush(stdout);
          previous = err;
          previous_n = n;
        }
      }
  }
}
