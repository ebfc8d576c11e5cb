// sphdiff: diffusive tortuosity of a medium.vdb by pore-scale SPH (docs/SPHDIFF.md).
// A thin layer over poresph::analyse(): flags -> settings, medium file -> report, CSVs, VTK.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <optional>
#include <iostream>
#include <stdexcept>
#include <string>

#include "engine.hpp"
#include "options.hpp"
#include "outputs.hpp"
#include "poresph/lattice_box.hpp"
#include "poresph/medium_file.hpp"
#include "poresph/output_file.hpp"
#include "poresph/version.hpp"
#include "prepare_analysis.hpp"
#include "runtime_tuning.hpp"
#include "distinct_paths.hpp"
#include "typed_values.hpp"

namespace poresph::sphdiff {
int runN1Check(const Options& o);  // n1_check.cpp

namespace {
namespace fs = std::filesystem;

std::string oneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

int fail(int status, const std::string& message) {
  if (leadProcess())  // under mpirun, one line from rank 0; every rank exits with the status
    std::fprintf(stderr, "sphdiff: error: %s\n", oneLine(message).c_str());
  return status;
}

// The exit status and one line for the exception being handled: bad input or a failure.
int failOnCurrentException() {
  try {
    throw;
  } catch (const std::invalid_argument& e) {
    return fail(kBadInput, e.what());
  } catch (const MediumError& e) {
    return fail(kBadInput, e.what());
  } catch (const std::exception& e) {
    return fail(kFailure, e.what());
  }
}

std::string joinCommandLine(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a.find_first_of(" \t\"'") != std::string::npos) a = "'" + a + "'";
    s += (i ? " " : "") + a;
  }
  return s;
}

// Progress on stderr: one rewritten line, only on a terminal.
void installProgress(Options& o) {
  if (o.quiet || !isatty(STDERR_FILENO)) return;
  o.analysis.transient.progress = [](const TransientProgress& p) {
    const double left = p.step > 0 ? p.elapsed_seconds * double(p.total_steps - p.step) / double(p.step) : 0.0;
    std::fprintf(stderr, "\rsphdiff: step %ld/%ld  T_v = %.4f  %.0f s elapsed, ~%.0f s left   ", p.step,
                 p.total_steps, p.tv, p.elapsed_seconds, left);
    if (p.step == p.total_steps) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
}

const char* lateralName(const DiscretisationSettings& s) {
  return s.wrapsAny() ? "periodic" : s.imagesAny() ? "mirror (no-flux symmetry planes)" : "walls (no flux)";
}

void printTensor(const TensorResult& t) {
  std::printf("  tensor (periodic cell, %d CG solves): principal tau", t.dim);
  for (int k = 0; k < t.dim; ++k) std::printf(" %.5g", t.principal_tau[std::size_t(k)]);
  std::printf(" at");
  for (int k = 0; k < t.dim; ++k) std::printf(" %.1f", t.axis_angle_deg[std::size_t(k)]);
  std::printf(" deg from the gradient axis\n");
}

void printSummary(const Options& o, const Medium& m, const AnalysisResult& r) {
  if (o.quiet) {
    if (r.connected) std::printf("tau = %.6g\n", r.tau);
    else std::printf("tau = inf\n");
    return;
  }
  const ParticleSet& p = m.particles;
  std::printf("sphdiff %s: %s\n", kVersion, o.medium.c_str());
  std::printf("  %d-D, gradient along %c, L = %.4g mm, dx = %.4g mm, %zu particles (%zu fluid, %zu boundary)\n", p.dim,
              "xyz"[p.axis], p.length() * 1e3, p.dx * 1e3, r.n_particles, r.n_fluid, r.n_boundary);
  std::printf("  porosity %.4f (file), open %.4f; closed fluid particles excluded: %zu\n", m.info.porosity,
              r.porosity_open, r.n_fluid_closed);
  std::printf("  lateral faces: %s%s\n", lateralName(o.analysis.transient),
              o.lateral_seamed ? " (the file's geometry is not periodic: wrapped with a seam)" : "");
  if (r.tensor) printTensor(*r.tensor);
  if (!r.connected) {
    std::printf("  no open path from inlet to outlet: tau is infinite\n  report: %s\ntau = inf\n", o.report.c_str());
    return;
  }
  if (o.analysis.transient_estimate) {
    std::printf("  transient: %s, %ld steps of dt = %.4g s (beta %.4g), %zu output times, %.1f s\n",
                integratorName(r.transient.integrator), r.transient.steps, r.transient.dt, r.transient.beta,
                r.series.size(), r.transient.wall_seconds);
    std::printf("  chosen T_v = %.4g, R^2 = %.5f, dtau/dTv = %.3g (%s)\n", r.tv_chosen, r.r2,
                r.rule.slopes[r.chosen], r.basis.c_str());
  } else {
    std::printf("  steady state: tau_ss = %.5g, %d CG iterations, %.2f s (%s)\n", r.steady->tau, r.steady->iterations,
                r.steady->wall_seconds, r.basis.c_str());
  }
  if (r.steady && r.steady_relative_difference)
    std::printf("  steady state: tau_ss = %.5g, transient - steady = %+.2f %%\n", r.steady->tau,
                100.0 * *r.steady_relative_difference);
  std::printf("  D_p = %.4g m^2/s, D_eff,total = %.4g m^2/s, formation factor F = %.4g\n", r.d_p, r.d_eff_total,
              r.formation_factor);
  std::printf("  report: %s\ntau = %.6g\n", o.report.c_str(), r.tau);
}

// The summary on stdout and the exit status, once the report is written.
int finish(const Options& o, const Medium& m, const AnalysisResult& r) {
  printSummary(o, m, r);
  if (!r.connected) {
    std::fprintf(stderr, "sphdiff: %s: no open path from inlet to outlet, tau is infinite (report: %s)\n",
                 o.medium.c_str(), o.report.c_str());
    return kNotConnected;
  }
  return kOk;
}

SteadySettings steadySettings(const AnalysisSettings& s) {
  SteadySettings ss;
  static_cast<DiscretisationSettings&>(ss) = s.transient;
  ss.tolerance = s.steady_tolerance;
  ss.exclude_closed = true;
  return ss;
}

// The tensor's settings as analyse() sets them.
TensorSettings tensorSettings(const AnalysisSettings& s) {
  TensorSettings ts;
  static_cast<DiscretisationSettings&>(ts) = s.transient;
  ts.tolerance = s.steady_tolerance;
  return ts;
}

// The medium's layout when its steady solve (and --tensor) runs from the file's sites, without a
// particle set: --steady-only on a schema-3 lattice file the engine's solves from sites take (with
// the lateral conditions set from it; with petsc each rank reads its box alone); nothing when the
// medium is to be read whole.
std::optional<LatticeLayout> byBox(Options& o, const Engine& engine) {
  if (o.analysis.transient_estimate) return std::nullopt;
  std::optional<LatticeLayout> layout;
  try {
    layout = readLatticeLayout(o.medium);
  } catch (const MediumError&) {
    return std::nullopt;  // a point list, an older schema, or a fault readMedium names
  }
  prepareBoxAnalysis(o, *layout);
  if (!engine.boxRefusal(*layout, steadySettings(o.analysis)).empty()) return std::nullopt;
  if (o.analysis.tensor && !engine.tensorBoxRefusal(*layout, tensorSettings(o.analysis)).empty()) return std::nullopt;
  return layout;
}

// The innermost held planes and one fluid site: all that slabFrame reads of a lattice medium.
ParticleSet heldPlanes(const LatticeLayout& l) {
  ParticleSet p = l.frame;
  const int a = p.axis;
  const double v = std::pow(p.dx, p.dim);
  Vec3 centre{0, 0, 0};
  for (int b = 0; b < p.dim; ++b) centre[std::size_t(b)] = 0.5 * (p.lo[std::size_t(b)] + p.hi[std::size_t(b)]);
  Vec3 in = centre, out = centre;
  in[std::size_t(a)] = p.lo[std::size_t(a)] - 0.5 * p.dx;
  out[std::size_t(a)] = p.hi[std::size_t(a)] + 0.5 * p.dx;
  p.add(in, v, 1.0, Kind::Inlet);
  p.add(centre, v, 1.0, Kind::Fluid);
  p.add(out, v, 1.0, Kind::Outlet);
  return p;
}

int runByBox(Options& o, const Engine& engine, const LatticeLayout& l) {
  const AnalysisSettings& s = o.analysis;
  std::optional<BoxTensor> tensor;  // first, as analyse() runs it
  if (s.tensor) tensor = engine.tensorByBox(o.medium, tensorSettings(s));
  const BoxSteady box = engine.steadyByBox(l, steadySettings(s));
  engine.requireOptionsUsed();
  if (!engine.writes()) return box.steady.connected ? kOk : kNotConnected;
  Medium m;
  m.info = l.info;
  m.particles = heldPlanes(l);
  AnalysisResult r;
  const std::size_t cross = l.sites() / std::size_t(l.dims[std::size_t(l.frame.axis)]);
  r.n_fluid = r.n_fluid_open = std::size_t(l.fluid_site_count);
  r.n_boundary = 2 * std::size_t(l.boundary_layers) * cross;
  r.n_particles = r.n_fluid + r.n_boundary;
  r.porosity_fluid = r.porosity_open = box.steady.porosity_open;
  if (box.steady.connected) r.slab = slabFrame(m.particles, s.slab_faces, s.free_diffusivity, s.transient.h_factor);
  reportSteadyOnly(r, box.steady, s.transient.D_e);
  r.wall_seconds = box.steady.wall_seconds;
  if (tensor) r.tensor = tensor->tensor, r.wall_seconds += tensor->tensor.wall_seconds;
  const OutputPaths paths = outputPaths(o);
  nlohmann::json report = buildReport(o, m, r, paths);
  report["input"] = box.input;
  if (tensor) report["input"]["tensor"] = tensor->input;
  report["engine"] = engine.report();
  poresph::writeFileAtomically(o.report, report.dump(2) + "\n");
  return finish(o, m, r);
}

int runMedium(Options& o, const Engine& engine) {
  // Everything that can be refused is refused before the run, so bad input writes nothing.
  {
    const OutputPaths paths = outputPaths(o);
    poresph::cli::NamedPaths out{{o.report, "--report"}};
    if (o.analysis.transient_estimate) {
      out.emplace_back(paths.series_csv, "--csv-prefix");
      out.emplace_back(paths.profiles_csv, "--csv-prefix");
    }
    for (const std::string& v : paths.snapshots) out.emplace_back(v, "--snapshot-tv");
    poresph::cli::refuseClobbering({{o.medium, "the medium"}}, out);
    for (const auto& [path, what] : out) poresph::cli::checkWritable(path, what);
  }
  AnalysisSettings& s = o.analysis;
  if (std::optional<LatticeLayout> layout = byBox(o, engine)) return runByBox(o, engine, *layout);
  const Medium m = readMedium(o.medium);
  prepareAnalysis(o, m);
  if (o.snapshot_format == "npy" && !s.transient.snapshot_tv.empty()) requireLatticeFluid(m.particles);
  s.solver = engine.solver();

  const AnalysisResult r = analyse(m.particles, s);
  engine.requireOptionsUsed();
  if (!engine.writes()) return r.connected ? kOk : kNotConnected;
  const OutputPaths paths = outputPaths(o);
  // A report from an earlier run must not survive beside this run's files if writing them fails.
  // Only a regular file is removed, through a symlink: the link and a device node stay.
  const poresph::OutputTarget old_report = poresph::resolveOutput(o.report);
  std::error_code no_report;
  if (old_report.via_temp) std::filesystem::remove(old_report.path, no_report);
  if (r.connected && s.transient_estimate) {
    poresph::writeFileAtomically(paths.series_csv, seriesCsv(r));
    poresph::writeFileAtomically(paths.profiles_csv, profilesCsv(r, s.fit.terms));
    for (std::size_t k = 0; k < paths.snapshots.size(); ++k)
      poresph::writeFileAtomically(paths.snapshots[k], o.snapshot_format == "npy"
                                                           ? snapshotNpy(m.particles, r, k)
                                                           : snapshotVtk(m.particles, r, k, s.transient.snapshot_tv[k]));
  }
  nlohmann::json report = buildReport(o, m, r, paths);
  report["engine"] = engine.report();
  poresph::writeFileAtomically(o.report, report.dump(2) + "\n");
  return finish(o, m, r);
}

}  // namespace
}  // namespace poresph::sphdiff

int main(int argc, char** argv) {
  using namespace poresph::sphdiff;
  poresph::cli::tuneRuntime(argv);
  poresph::removeTempFilesOnSignal();  // a signal leaves no half-written temporary
  Options o;
  o.command_line = joinCommandLine(argc, argv);
  poresph::AnalysisSettings& s = o.analysis;
  std::string tv_list, tv_range, snapshot_list;

  CLI::App app{"sphdiff: diffusive tortuosity of a medium.vdb by pore-scale SPH (docs/SPHDIFF.md)"};
  app.set_version_flag("--version", std::string(poresph::kVersion));
  app.add_option("medium", o.medium, "medium file (.vdb, docs/MEDIUM_FORMAT.md)");
  app.add_option("--De", s.transient.D_e, "free-solution diffusivity D_e [m^2/s]")->capture_default_str();
  app.add_option("--h-factor", s.transient.h_factor, "smoothing length h / dx")->capture_default_str();
  app.add_option("--beta", s.transient.beta, "time-step factor, dt = beta h^2 / D_max (default 0.125 3-D, 0.1 2-D)");
  app.add_flag("--force-beta", s.transient.force_beta, "allow beta >= 0.15 (unstable)");
  std::string integrator = "heun";
  app.add_option("--integrator", integrator, "time integrator: heun (explicit), bdf2 or cn (implicit, docs/SPHDIFF.md)")
      ->check(CLI::IsMember({"heun", "bdf2", "cn"}))
      ->capture_default_str();
  auto* dt = app.add_option("--dt", s.transient.dt, "implicit step [s] (default: from --steps-per-tv)");
  app.add_option("--dt-factor", s.transient.dt_factor, "implicit step / Heun's step beta h^2 / D_max")->excludes(dt);
  app.add_option("--steps-per-tv", s.transient.steps_per_tv, "implicit steps per unit T_v (dt = L^2 / (D_e N))")
      ->capture_default_str()
      ->excludes(dt);
  app.add_option("--cg-tolerance", s.transient.cg_tolerance, "implicit: CG relative residual per step")
      ->capture_default_str();
  auto* tv = app.add_option("--tv", tv_list, "output times T_v, comma list (default 0.02:0.6:0.02)");
  app.add_option("--tv-range", tv_range, "output times START:STOP:STEP")->excludes(tv);
  app.add_option("--terms", s.fit.terms, "series terms of eq. 12")->capture_default_str();
  std::string slab_faces = "held";
  app.add_option("--slab-faces", slab_faces,
                 "eq. 12's C = 0 faces: held (on the innermost boundary planes) or column (at x = 0 and L)")
      ->check(CLI::IsMember({"held", "column"}))
      ->capture_default_str();
  std::string free_diffusivity = "operator";
  app.add_option("--free-diffusivity", free_diffusivity,
                 "eq. 12's free diffusivity: operator (M D_e, the kernel's lattice moment) or nominal (D_e)")
      ->check(CLI::IsMember({"operator", "nominal"}))
      ->capture_default_str();
  double tau_at = 0.0;
  app.add_option("--tau-at", tau_at, "report tau at this T_v (added to the output times) instead of the rule's choice");
  app.add_option("--rule-max-slope", s.rule.max_slope, "tau rule: |dtau/dTv| below this")->capture_default_str();
  app.add_option("--rule-min-r2", s.rule.min_r2, "tau rule: R^2 above this")->capture_default_str();
  app.add_option("--rule-window", s.rule.window, "tau rule: consecutive output times that must satisfy it")
      ->capture_default_str();
  bool no_steady = false, steady_only = false;
  app.add_flag("--no-steady", no_steady, "skip the steady-state estimate");
  app.add_flag("--steady-only", steady_only, "only the steady-state estimate, no transient (it is then the reported tau)");
  app.add_flag("--profile-closed", s.transient.profile_closed,
               "average closed pores (held at C_0) into the profiles, as the paper did");
  app.add_option("--lateral", o.lateral,
                 "lateral faces: walls (no flux), periodic (wrapped) or mirror (no-flux symmetry planes); default: "
                 "periodic where the medium file says its geometry is, else walls")
      ->check(CLI::IsMember({"walls", "periodic", "mirror"}));
  app.add_flag("--tensor", s.tensor,
               "also compute the effective diffusivity tensor (a medium periodic along every axis: mkmedium "
               "--periodic all)");
  app.add_option("--threads", s.transient.threads, "threads (0 = all cores)")->capture_default_str();
  app.add_option("--engine", o.engine,
                 "steady and tensor solves: builtin (one process: refused under mpirun with more than one rank), "
                 "or petsc (MPI ranks, mpirun -np N sphdiff ... --steady-only; a build with -DPORESPH_WITH_PETSC=ON)")
      ->capture_default_str();
  app.add_option("--petsc-options", o.petsc_options,
                 "--engine petsc: PETSc options, e.g. '-pc_type gamg -ksp_rtol 1e-12' (also PETSC_OPTIONS)");
  app.add_flag("--float-state", s.transient.single_precision,
               "Heun on the lattice path: float state (about 1.8x faster, tau moves by a few 1e-5)");
  app.add_option("--report", o.report, "JSON report (default report.json beside the medium)");
  app.add_option("--csv-prefix", o.prefix, "path prefix of the CSV/VTK files (default: the report path without .json)");
  app.add_option("--snapshot-tv", snapshot_list, "T_v list at which to write particle C as legacy VTK");
  app.add_option("--snapshot-format", o.snapshot_format,
                 "vtk (every particle, legacy VTK) or npy (the lattice field, NaN off the fluid, [x, y, z])")
      ->check(CLI::IsMember({"vtk", "npy"}))
      ->capture_default_str();
  app.add_flag("--quiet", o.quiet, "no progress; print only the final tau line");
  app.add_flag("--n1-check", o.n1_check, "run the paper's n = 1 control column built in code instead of a medium");
  app.add_option("--dim", o.n1_dim, "dimension of the --n1-check column (2 or 3)")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    return fail(kBadInput, poresph::cli::parseErrorLine(app, e));
  }

  try {
    poresph::cli::refuseSilentDefaults(app, {"--beta", "--dt", "--dt-factor", "--tau-at"});
    s.steady = !no_steady;
    s.transient_estimate = !steady_only;
    if (steady_only && no_steady) throw std::invalid_argument("--steady-only and --no-steady leave nothing to compute");
    if (steady_only)
      for (const char* flag : {"--beta", "--force-beta", "--integrator", "--dt", "--dt-factor",
                               "--steps-per-tv", "--cg-tolerance", "--tv", "--tv-range", "--terms", "--slab-faces",
                               "--free-diffusivity", "--tau-at", "--rule-max-slope", "--rule-min-r2", "--rule-window",
                               "--profile-closed", "--float-state", "--snapshot-tv", "--snapshot-format", "--csv-prefix"})
        if (app.count(flag) > 0)
          throw std::invalid_argument(std::string(flag) + " is for the transient; --steady-only runs none");
    s.slab_faces = slab_faces == "column" ? poresph::SlabFaces::ColumnFaces : poresph::SlabFaces::HeldPlanes;
    s.free_diffusivity =
        free_diffusivity == "nominal" ? poresph::FreeDiffusivity::Nominal : poresph::FreeDiffusivity::Operator;
    s.transient.integrator = integrator == "bdf2" ? poresph::Integrator::BDF2
                             : integrator == "cn" ? poresph::Integrator::CrankNicolson
                                                  : poresph::Integrator::Heun;
    if (integrator == "heun")
      for (const char* flag : {"--dt", "--dt-factor", "--steps-per-tv", "--cg-tolerance"})
        if (app.count(flag) > 0)
          throw std::invalid_argument(std::string(flag) + " is for --integrator bdf2 or cn; Heun's step is set by --beta");
    s.transient.output_tv = !tv_list.empty()    ? parseList(tv_list, "--tv")
                            : !tv_range.empty() ? parseRange(tv_range, "--tv-range")
                                                : poresph::tvRange(0.02, 0.6, 0.02);
    if (app.count("--snapshot-format") > 0 && snapshot_list.empty())
      throw std::invalid_argument("--snapshot-format applies with --snapshot-tv");
    if (!snapshot_list.empty())
      s.transient.snapshot_tv = mergeSnapshots(s.transient.output_tv, parseList(snapshot_list, "--snapshot-tv"));
    if (tau_at != 0.0) s.tau_at = mergeSnapshots(s.transient.output_tv, {tau_at}).front();
    if (s.transient.threads < 0) throw std::invalid_argument("--threads must be >= 0");
    installProgress(o);
    if (o.engine == "builtin" && jobSize() > 1)
      throw std::invalid_argument("--engine builtin runs in one process, not on each of " + std::to_string(jobSize()) +
                                  " MPI ranks: run sphdiff without mpirun, or with --engine petsc --steady-only");
    if (app.count("--engine") > 0 && o.n1_check)
      throw std::invalid_argument("--engine applies to a medium file, not to --n1-check");
    if (o.engine == "petsc" && s.transient_estimate)
      throw std::invalid_argument("--engine petsc runs the steady solve (and --tensor) only: add --steady-only");
    if (o.n1_check) {
      if (o.n1_dim != 2 && o.n1_dim != 3) throw std::invalid_argument("--dim must be 2 or 3");
      if (!o.lateral.empty() || s.tensor)
        throw std::invalid_argument("--lateral and --tensor apply to a medium file, not to --n1-check");
      return runN1Check(o);
    }
    if (o.medium.empty()) throw std::invalid_argument("no medium file given (usage: sphdiff medium.vdb [options])");
    if (o.report.empty()) o.report = (std::filesystem::path(o.medium).parent_path() / "report.json").string();
    if (o.prefix.empty()) {
      // The CSVs go beside the report, which a device or FIFO (--report /dev/stdout) has not.
      const bool writes_csv = s.transient_estimate || !s.transient.snapshot_tv.empty();
      if (writes_csv && !poresph::resolveOutput(o.report).via_temp)
        throw std::invalid_argument("--report " + o.report +
                                    " is not a regular file, so the CSV files have no place beside it: give --csv-prefix");
      std::filesystem::path r(o.report);
      o.prefix = (r.extension() == ".json" ? r.parent_path() / r.stem() : r).string();
    }
    const Engine engine(o.engine, o.petsc_options);
    s.transient.threads = engine.threads(s.transient.threads);
    try {
      return runMedium(o, engine);
    } catch (const std::exception&) {
      // Rank 0's line goes out before the engine ends MPI: a rank that has finalised and exited
      // makes mpirun kill the others, which could take rank 0 before it printed.
      return failOnCurrentException();
    }
  } catch (const std::exception&) {
    return failOnCurrentException();
  }
}
