// laminate_columns: what a column reads on an anisotropic medium whose axes are tilted from the
// column axis. A 2-D laminate (layers of relative diffusivity 1 and --contrast, normal at 45 deg,
// --periods periods across the width, --aspect L / W) run as a column between no-flux walls and
// with periodic sides: the transient tau at several T_v (BDF2) and the steady tau, against the
// tensor's open-sided 1 / d_p,yy and confined (d_p^-1)_yy. Prints a markdown table (RESULTS.md
// section "Anisotropy").
//
//   laminate_columns --periods 4 --period-sites 16 --aspect 1.5 --contrast 0.1
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "poresph/analysis.hpp"
#include "poresph/tensor.hpp"
#include "poresph/version.hpp"

namespace {

using namespace poresph;

struct Laminate {
  int periods, period_sites;
  double contrast;
  int width() const { return periods * period_sites; }
  double diffusivity(int i, int j) const {
    const double phase = (i + 0.5 + j + 0.5) / period_sites;  // normal (1, 1) / sqrt 2
    return phase - std::floor(phase) < 0.5 ? 1.0 : contrast;
  }
};

// Sites (i, j), 0 <= i < nx; j < 0 inlet and j >= ny outlet layers (D = 1), `layers` deep.
ParticleSet column(const Laminate& lam, int ny, int layers, double dx) {
  ParticleSet p;
  p.dim = 2;
  p.axis = 1;
  p.dx = dx;
  p.hi = {lam.width() * dx, ny * dx, 0.0};
  for (int j = -layers; j < ny + layers; ++j)
    for (int i = 0; i < lam.width(); ++i) {
      const Kind kind = j < 0 ? Kind::Inlet : j >= ny ? Kind::Outlet : Kind::Fluid;
      p.add({(i + 0.5) * dx, (j + 0.5) * dx, 0.0}, dx * dx, kind == Kind::Fluid ? lam.diffusivity(i, j) : 1.0, kind);
    }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  Laminate lam{4, 16, 0.1};
  double aspect = 1.5;
  CLI::App app{"laminate_columns: walls against periodic sides on a 45-degree laminate column"};
  app.set_version_flag("--version", std::string(kVersion));
  app.add_option("--periods", lam.periods, "laminate periods across the width")->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--period-sites", lam.period_sites, "lattice sites per period along x")->check(CLI::Range(4, 256))->capture_default_str();
  app.add_option("--aspect", aspect, "column length / width")->check(CLI::Range(0.25, 16.0))->capture_default_str();
  app.add_option("--contrast", lam.contrast, "relative diffusivity of the slow layers")->check(CLI::Range(1e-3, 1.0))->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const double dx = 1e-4;
  const int ny = int(std::lround(aspect * lam.width()));
  const TensorResult t = solveTensor(column(lam, lam.width(), 0, dx));
  std::printf("laminate_columns %s: --periods %d --period-sites %d --aspect %g --contrast %g (W = %d, L = %d sites)\n\n",
              kVersion, lam.periods, lam.period_sites, aspect, lam.contrast, lam.width(), ny);
  std::printf("tensor: principal tau %.4f, %.4f; open-sided 1/d_p,yy = %.4f; confined (d_p^-1)_yy = %.4f\n\n",
              t.principal_tau[0], t.principal_tau[1], t.open_sided_tau[1], t.confined_tau[1]);
  const std::vector<double> tv{0.05, 0.1, 0.2, 0.4, 0.8, 1.6};
  std::printf("| lateral faces | steady tau |");
  for (double v : tv) std::printf(" tau(T_v = %g) |", v);
  std::printf("\n|---|---|");
  for (std::size_t k = 0; k < tv.size(); ++k) std::printf("---|");
  std::printf("\n");
  const ParticleSet col = column(lam, ny, 3, dx);
  for (bool periodic : {false, true}) {
    AnalysisSettings s;
    s.transient.general_path = true;  // two diffusivities: the general operator
    s.transient.wrap = {periodic, false, false};
    s.transient.integrator = Integrator::BDF2;
    s.transient.cg_tolerance = 1e-10;
    s.transient.output_tv = tv;
    const AnalysisResult r = analyse(col, s);
    std::printf("| %s | %.4f |", periodic ? "periodic" : "walls", r.steady->tau);
    for (const TimePoint& p : r.series) std::printf(" %.4f |", p.fit.tau);
    std::printf("\n");
  }
}
