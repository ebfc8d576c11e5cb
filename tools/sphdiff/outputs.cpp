// sphdiff's report, CSV and VTK writers (see outputs.hpp and docs/SPHDIFF.md).
#include "outputs.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "poresph/npy.hpp"
#include "poresph/output_file.hpp"
#include "poresph/slab_solution.hpp"
#include "poresph/version.hpp"
#include "runtime_tuning.hpp"

namespace poresph::sphdiff {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Non-finite numbers become JSON null (JSON has no inf/NaN); docs/SPHDIFF.md says where.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string g(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

std::string hostName() {
  char b[256] = {0};
  if (gethostname(b, sizeof b - 1) != 0) return "";
  return b;
}

std::string tvTag(double tv) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", tv);
  return b;
}

}  // namespace

OutputPaths outputPaths(const Options& o) {
  OutputPaths p;
  p.series_csv = o.prefix + "_series.csv";
  p.profiles_csv = o.prefix + "_profiles.csv";
  for (double tv : o.analysis.transient.snapshot_tv)
    p.snapshots.push_back(o.prefix + "_C_tv" + tvTag(tv) + "." + o.snapshot_format);
  return p;
}

const char* integratorName(Integrator integrator) {
  return integrator == Integrator::BDF2 ? "bdf2" : integrator == Integrator::CrankNicolson ? "cn" : "heun";
}

namespace {

// dim x dim rows of a 3 x 3 array (+inf as null).
json matrix(const Matrix3& a, int dim) {
  json rows = json::array();
  for (int b = 0; b < dim; ++b) {
    json row = json::array();
    for (int c = 0; c < dim; ++c) row.push_back(num(a[std::size_t(b)][std::size_t(c)]));
    rows.push_back(row);
  }
  return rows;
}

json vector(const std::array<double, 3>& v, int dim) {
  json out = json::array();
  for (int k = 0; k < dim; ++k) out.push_back(num(v[std::size_t(k)]));
  return out;
}

json tensorJson(const TensorResult& t) {
  json iterations = json::array();
  for (int k = 0; k < t.dim; ++k) iterations.push_back(t.iterations[std::size_t(k)]);
  return {{"d_p", matrix(t.d_p, t.dim)},
          {"tau", matrix(t.tau, t.dim)},
          {"principal_tau", vector(t.principal_tau, t.dim)},
          {"principal_axes", matrix(t.principal_axes, t.dim)},
          {"axis_angle_deg", vector(t.axis_angle_deg, t.dim)},
          {"symmetry_defect", num(t.symmetry_defect)},
          {"open_sided_tau", vector(t.open_sided_tau, t.dim)},
          {"confined_tau", vector(t.confined_tau, t.dim)},
          {"porosity", t.porosity},
          {"free_diffusivity", t.free_diffusivity},
          {"seamed", t.seamed},
          {"cg_iterations", iterations},
          {"lattice_path", t.lattice_path},
          {"wall_seconds", t.wall_seconds}};
}

// "xz", or "" for none.
std::string axesName(const std::array<bool, 3>& axes) {
  std::string t;
  for (int a = 0; a < 3; ++a)
    if (axes[std::size_t(a)]) t += "xyz"[a];
  return t;
}

}  // namespace

json buildReport(const Options& o, const Medium& m, const AnalysisResult& r, const OutputPaths& paths) {
  const TransientSettings& t = o.analysis.transient;
  const ParticleSet& p = m.particles;
  const bool fitted = r.connected && o.analysis.transient_estimate;  // a transient ran and was fitted
  json j;
  j["report_schema_version"] = 1;
  j["poresph_version"] = kVersion;
  j["command_line"] = o.command_line;
  j["date"] = utcNow();
  j["host"] = hostName();
  j["huge_pages"] = poresph::cli::hugePagesInUse();
  j["omp_wait_policy"] = poresph::cli::ompWaitPolicy();

  json params;
  try {
    params = json::parse(m.info.generator_params);
  } catch (const json::exception&) {
    params = m.info.generator_params;  // not JSON: kept verbatim
  }
  j["medium"] = {{"path", o.medium},
                 {"schema_version", m.info.schema_version},
                 {"dimension", p.dim},
                 {"gradient_axis", p.axis},
                 {"dx", p.dx},
                 {"column_length", p.length()},
                 {"column_lo", {p.lo[0], p.lo[1], p.lo[2]}},
                 {"column_hi", {p.hi[0], p.hi[1], p.hi[2]}},
                 {"porosity", m.info.porosity},
                 {"porosity_open", m.info.porosity_open},
                 {"closed_pore_fraction", m.info.closed_pore_fraction},
                 {"closed_pore_count", m.info.closed_pore_count},
                 {"flood_filled", m.info.flood_filled},
                 {"periodic_axes", axesName(p.periodic)},
                 {"generator", m.info.generator},
                 {"generator_version", m.info.generator_version},
                 {"generator_params", params},
                 {"seed", m.info.seed}};
  j["settings"] = {{"D_e", t.D_e},
                   {"h_factor", t.h_factor},
                   {"beta", fitted ? r.transient.beta : (t.beta == 0.0 ? defaultBeta(p.dim) : t.beta)},
                   {"force_beta", t.force_beta},
                   {"integrator", integratorName(t.integrator)},
                   {"dt", t.dt != 0.0 ? json(t.dt) : json(nullptr)},
                   {"dt_factor", t.dt_factor != 0.0 ? json(t.dt_factor) : json(nullptr)},
                   {"steps_per_tv", t.steps_per_tv},
                   {"cg_tolerance", t.cg_tolerance},
                   {"output_tv", t.output_tv},
                   {"snapshot_tv", t.snapshot_tv},
                   {"snapshot_format", o.snapshot_format},
                   {"terms", o.analysis.fit.terms},
                   {"slab_faces", o.analysis.slab_faces == SlabFaces::ColumnFaces ? "column" : "held"},
                   {"free_diffusivity", o.analysis.free_diffusivity == FreeDiffusivity::Nominal ? "nominal" : "operator"},
                   {"tau_at", o.analysis.tau_at != 0.0 ? json(o.analysis.tau_at) : json(nullptr)},
                   {"steady", o.analysis.steady},
                   {"steady_only", !o.analysis.transient_estimate},
                   {"profile_closed", t.profile_closed},
                   {"float_state", t.single_precision},
                   {"lateral", t.wrapsAny() ? "periodic" : t.imagesAny() ? "mirror" : "walls"},
                   {"lateral_seamed", o.lateral_seamed},
                   {"tensor", o.analysis.tensor},
                   {"threads", t.threads},
                   {"rule", {{"max_slope", o.analysis.rule.max_slope},
                             {"min_r2", o.analysis.rule.min_r2},
                             {"window", o.analysis.rule.window}}}};

  // The fitted slab: faces at X = start and start + length (units of L), free diffusivity in
  // units of D_e (docs/SPHDIFF.md).
  j["slab"] = {{"start_X", r.slab.start},
               {"length_X", r.slab.length},
               {"length", r.slab.length * p.length()},
               {"free_diffusivity_ratio", r.slab.diffusivity}};
  j["connected"] = r.connected;
  j["tau"] = num(r.tau);
  json estimates = json::array();
  if (o.analysis.transient_estimate) estimates.push_back("transient");
  if (o.analysis.steady) estimates.push_back("steady");
  if (o.analysis.tensor) estimates.push_back("tensor");
  j["estimates"] = estimates;
  j["r2"] = fitted ? num(r.r2) : json(nullptr);
  j["tv_chosen"] = fitted ? num(r.tv_chosen) : json(nullptr);
  j["tau_basis"] = r.basis;
  j["tau_rule"] = {{"met", r.rule.met},
                   {"basis", r.rule.basis},
                   {"tv", fitted ? num(r.rule.tv) : json(nullptr)},
                   {"tau", fitted ? num(r.rule.tau) : json(nullptr)},
                   {"r2", fitted ? num(r.rule.r2) : json(nullptr)},
                   {"dtau_dtv", fitted ? num(r.rule.slope) : json(nullptr)}};
  j["tau_steady"] = r.steady ? num(r.steady->tau) : json(nullptr);
  j["steady_relative_difference"] = r.steady_relative_difference ? num(*r.steady_relative_difference) : json(nullptr);
  if (r.steady)
    j["steady"] = {{"connected", r.steady->connected},   {"flux", r.steady->flux},
                   {"flux_open", r.steady->flux_open},   {"porosity_open", r.steady->porosity_open},
                   {"iterations", r.steady->iterations}, {"residual", r.steady->residual},
                   {"lattice_path", r.steady->lattice_path}, {"wall_seconds", r.steady->wall_seconds},
                   {"phase_seconds",
                    {{"discretisation", r.steady->connectivity_seconds}, {"setup", r.steady->setup_seconds},
                     {"solve", r.steady->solve_seconds}, {"flux", r.steady->flux_seconds}}},
                   {"flux_direction", vector(r.steady->flux_direction, p.dim)}};
  else
    j["steady"] = nullptr;

  j["porosity"] = m.info.porosity;
  j["porosity_open"] = r.porosity_open;
  j["porosity_fluid"] = r.porosity_fluid;
  j["d_e"] = t.D_e;
  j["d_p"] = r.d_p;
  j["d_eff_total"] = r.d_eff_total;
  j["formation_factor"] = num(r.formation_factor);
  j["n_particles"] = r.n_particles;
  j["n_fluid"] = r.n_fluid;
  j["n_fluid_open"] = r.n_fluid_open;
  j["n_fluid_closed"] = r.n_fluid_closed;
  j["n_boundary"] = r.n_boundary;

  json series = json::array();
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    const TimePoint& tp = r.series[i];
    series.push_back({{"tv", tp.profile.tv},
                      {"tau", num(tp.fit.tau)},
                      {"r2", num(tp.fit.r2)},
                      {"dtau_dtv", num(r.rule.slopes[i])},
                      {"rule_holds", bool(r.rule.holds[i])},
                      {"tau_stderr", num(tp.fit.tau_stderr)},
                      {"fit_converged", tp.fit.converged},
                      {"d_p", tp.d_p},
                      {"d_eff_total", tp.d_eff_total}});
  }
  j["series"] = series;
  if (fitted)
    j["transient"] = {{"dt", r.transient.dt},
                      {"beta", r.transient.beta},
                      {"integrator", integratorName(r.transient.integrator)},
                      {"lattice_path", r.transient.lattice_path},
                      {"dt_explicit", r.transient.dt_explicit},
                      {"linear_solves", r.transient.linear_solves},
                      {"cg_iterations", r.transient.cg_iterations},
                      {"h", r.transient.h},
                      {"steps", r.transient.steps},
                      {"n_interactions", r.transient.n_interactions},
                      {"wall_seconds", r.transient.wall_seconds}};
  else
    j["transient"] = nullptr;
  j["outputs"] = {{"series_csv", fitted ? json(paths.series_csv) : json(nullptr)},
                  {"profiles_csv", fitted ? json(paths.profiles_csv) : json(nullptr)},
                  {"snapshots", fitted ? json(paths.snapshots) : json::array()}};
  j["tensor"] = r.tensor ? tensorJson(*r.tensor) : json(nullptr);
  j["input"] = {{"read", "whole"}};  // the medium as one particle set; a run that read it per rank says so instead
  j["wall_seconds"] = r.wall_seconds;
  return j;
}

std::string seriesCsv(const AnalysisResult& r) {
  std::ostringstream s;
  s << "tv,tau,r2,dtau_dtv,rule_holds,tau_stderr,d_p,d_eff_total\n";
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    const TimePoint& tp = r.series[i];
    s << g(tp.profile.tv) << ',' << g(tp.fit.tau) << ',' << g(tp.fit.r2) << ',' << g(r.rule.slopes[i]) << ','
      << (r.rule.holds[i] ? 1 : 0) << ',' << g(tp.fit.tau_stderr) << ',' << g(tp.d_p) << ',' << g(tp.d_eff_total)
      << '\n';
  }
  return s.str();
}

std::string profilesCsv(const AnalysisResult& r, int terms) {
  std::ostringstream s;
  s << "tv,X,C,C_fit,C_free,count\n";
  for (const TimePoint& tp : r.series) {
    const Profile& p = tp.profile;
    for (std::size_t i = 0; i < p.X.size(); ++i)
      s << g(p.tv) << ',' << g(p.X[i]) << ',' << g(p.C[i]) << ','
        << g(slabConcentration(r.slab, p.X[i], p.tv, tp.fit.tau, terms)) << ','
        << g(slabConcentration(r.slab, p.X[i], p.tv, 1.0, terms))
        << ',' << p.count[i] << '\n';
  }
  return s.str();
}

std::string snapshotVtk(const ParticleSet& p, const AnalysisResult& r, std::size_t snapshot, double tv) {
  const std::vector<double>& c = r.transient.snapshots.at(snapshot);
  const std::size_t n = p.size();
  std::ostringstream s;
  s << "# vtk DataFile Version 3.0\n"
    << "poresph sphdiff: C/C_0 at T_v = " << tv << "\nASCII\nDATASET POLYDATA\n"
    << "POINTS " << n << " double\n";
  for (const Vec3& x : p.position) s << g(x[0]) << ' ' << g(x[1]) << ' ' << g(x[2]) << '\n';
  s << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) s << "1 " << i << '\n';
  s << "POINT_DATA " << n << "\nSCALARS C double 1\nLOOKUP_TABLE default\n";
  for (double v : c) s << g(v) << '\n';
  s << "SCALARS kind int 1\nLOOKUP_TABLE default\n";
  for (Kind k : p.kind) s << int(k) << '\n';
  s << "SCALARS open int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) s << (r.transient.open.empty() ? 0 : int(r.transient.open[i])) << '\n';
  s << "SCALARS D double 1\nLOOKUP_TABLE default\n";
  for (double d : p.diffusivity) s << g(d) << '\n';
  return s.str();
}

namespace {
// The column's lattice: sites per axis, and the site of a position (false when off the lattice).
std::array<long, 3> latticeDims(const ParticleSet& p) {
  std::array<long, 3> n{1, 1, 1};
  for (int a = 0; a < p.dim; ++a) n[std::size_t(a)] = std::lround((p.hi[a] - p.lo[a]) / p.dx);
  return n;
}

bool siteOf(const ParticleSet& p, const Vec3& x, const std::array<long, 3>& n, std::size_t& site) {
  std::array<long, 3> k{0, 0, 0};
  for (int a = 0; a < p.dim; ++a) {
    const double u = (x[a] - p.lo[a]) / p.dx - 0.5;
    k[std::size_t(a)] = std::lround(u);
    if (std::abs(u - double(k[std::size_t(a)])) > 1e-6 || k[std::size_t(a)] < 0 || k[std::size_t(a)] >= n[std::size_t(a)])
      return false;
  }
  site = std::size_t(k[0] + n[0] * (k[1] + n[1] * k[2]));
  return true;
}
}  // namespace

void requireLatticeFluid(const ParticleSet& p) {
  const std::array<long, 3> n = latticeDims(p);
  std::size_t site = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::Fluid && !siteOf(p, p.position[i], n, site))
      throw std::invalid_argument("--snapshot-format npy: fluid particle " + std::to_string(i) +
                                  " is not on a site of the column's dx lattice (use vtk)");
}

std::string snapshotNpy(const ParticleSet& p, const AnalysisResult& r, std::size_t snapshot) {
  const std::vector<double>& c = r.transient.snapshots.at(snapshot);
  const std::array<long, 3> n = latticeDims(p);
  std::vector<double> field(std::size_t(n[0] * n[1] * n[2]), std::numeric_limits<double>::quiet_NaN());
  std::size_t site = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::Fluid && siteOf(p, p.position[i], n, site)) field[site] = c[i];
  std::vector<long> shape{n[0], n[1]};
  if (p.dim == 3) shape.push_back(n[2]);
  return npyHeader("<f8", shape, true) +
         std::string(reinterpret_cast<const char*>(field.data()), field.size() * sizeof(double));
}

}  // namespace poresph::sphdiff
