// sphdiff --n1-check: the paper's n = 1 control (section 1.4, Fig. 3) built in code and compared
// with eq. 11. 2-D: the paper's 120 x 120 sites at dx = 0.1 mm (14,400 fluid particles). 3-D: the
// 60 x 60 x 88 column at dx = 0.2 mm. Eq. 11 is placed on the same slab as the fit (--slab-faces),
// so "held" compares with the slab whose C = 0 faces are the innermost boundary planes.
// The check passes when every fitted tau at T_v >= 0.05 is within 1.5 % of 1 (issue 2).
// With --csv-prefix P it also writes P_profiles.csv and P_series.csv (sphdiff's own formats).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "distinct_paths.hpp"
#include "options.hpp"
#include "outputs.hpp"
#include "poresph/output_file.hpp"
#include "poresph/analysis.hpp"
#include "poresph/mask_particles.hpp"
#include "poresph/slab_solution.hpp"

namespace poresph::sphdiff {

namespace {
constexpr double kCheckFromTv = 0.05;
constexpr double kTolerance = 0.015;
}  // namespace

int runN1Check(const Options& o) {
  const bool two = o.n1_dim == 2;
  const SolidMask mask = two ? openMask({120, 120, 1}, 1e-4) : openMask({60, 60, 88}, 2e-4);
  const ParticleSet p = particlesFromMask(mask, o.n1_dim, two ? 1 : 2);
  AnalysisSettings s = o.analysis;
  s.transient.output_tv = {0.005, 0.05, 0.1};
  s.transient.snapshot_tv.clear();
  s.steady = false;
  if (!o.prefix.empty()) poresph::cli::checkWritable(o.prefix + "_profiles.csv", "--csv-prefix");
  const AnalysisResult r = analyse(p, s);

  const int terms = s.fit.terms;
  auto eq11 = [&](double X, double tv) { return slabConcentration(r.slab, X, tv, 1.0, terms); };
  if (!o.quiet) {
    std::printf("sphdiff --n1-check: %d-D column with no solid, %zu fluid particles, L = %.4g mm, dx = %.4g mm, "
                "eq. 11 on a slab of %.4g mm (--slab-faces %s)\n",
                o.n1_dim, r.n_fluid, p.length() * 1e3, p.dx * 1e3, r.slab.length * p.length() * 1e3,
                s.slab_faces == SlabFaces::ColumnFaces ? "column" : "held");
    std::printf("%8s", "X");
    for (const TimePoint& tp : r.series) std::printf("  SPH(%.3f) eq11(%.3f)", tp.profile.tv, tp.profile.tv);
    std::printf("\n");
    const std::size_t n = r.series.front().profile.X.size(), every = std::max<std::size_t>(1, n / 24);
    for (std::size_t i = 0; i < n; i += every) {
      std::printf("%8.4f", r.series.front().profile.X[i]);
      for (const TimePoint& tp : r.series)
        std::printf("  %10.5f %10.5f", tp.profile.C[i], eq11(tp.profile.X[i], tp.profile.tv));
      std::printf("\n");
    }
  }
  bool pass = true;
  for (const TimePoint& tp : r.series) {
    double worst = 0.0;
    for (std::size_t i = 0; i < tp.profile.X.size(); ++i)
      worst = std::max(worst, std::abs(tp.profile.C[i] - eq11(tp.profile.X[i], tp.profile.tv)));
    if (tp.profile.tv >= kCheckFromTv - 1e-12) pass = pass && std::abs(tp.fit.tau - 1.0) <= kTolerance;
    if (!o.quiet)
      std::printf("T_v = %.3f: max |C_SPH - C_eq11| = %.4f, fitted tau = %.5f, R^2 = %.6f\n", tp.profile.tv, worst,
                  tp.fit.tau, tp.fit.r2);
  }
  if (!o.prefix.empty()) {
    poresph::writeFileAtomically(o.prefix + "_series.csv", seriesCsv(r));
    poresph::writeFileAtomically(o.prefix + "_profiles.csv", profilesCsv(r, terms));
  }
  if (!o.quiet)
    std::printf("check (|tau - 1| <= %.1f %% at every T_v >= %.2f): %s\n", 100 * kTolerance, kCheckFromTv,
                pass ? "pass" : "FAIL");
  std::printf("tau = %.6g\n", r.series.back().fit.tau);
  return pass ? kOk : kCheckFailed;
}

}  // namespace poresph::sphdiff
