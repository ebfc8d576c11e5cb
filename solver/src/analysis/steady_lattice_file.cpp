// solveSteadyFromLatticeFile: the file's sites as the lattice operator's box (fluid sites the
// unknowns, the implied layers held), then solveSteady's solve and flux (steady_flux.hpp).
#include "poresph/steady_lattice_file.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "analysis/steady_flux.hpp"
#include "common/parallel.hpp"
#include "discretisation/lattice_detect.hpp"
#include "discretisation/lattice_operator.hpp"
#include "poresph/steady_tau.hpp"

namespace poresph {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
std::string axisName(int a) { return std::string(1, "xyz"[a]); }

/// The operator's box and site states: what detectLattice and LatticeOperator make of the
/// particle set readMedium gives for this file (the column's sites and the boundary layers along
/// the axis, one padding site on every side), from its fluid sites alone.
struct SiteBoxOperator {
  detail::LatticeGrid grid;
  std::vector<std::uint8_t> state;
  std::vector<std::int64_t> outlet;
};

SiteBoxOperator siteBox(const LatticeLayout& l, const LatticeBoxSites& sites, const SteadySettings& s) {
  const ParticleSet& f = l.frame;
  const int axis = f.axis, layers = l.boundary_layers;
  SiteBoxOperator out;
  detail::LatticeGrid& g = out.grid;
  g.wrap = s.wrap;
  g.mirror = s.mirror;
  std::array<long, 3> shift{0, 0, 0};  // box coordinate of lattice site 0
  for (int a = 0; a < f.dim; ++a) {
    const long extra = a == axis ? layers : 0;
    g.dims[std::size_t(a)] = long(l.dims[std::size_t(a)]) + 2 * extra + 2;
    shift[std::size_t(a)] = extra + 1;
  }
  g.volume = std::pow(f.dx, f.dim);  // as readMedium gives every particle
  g.diffusivity = 1.0;
  g.w = detail::latticePairWeights(f.dim, f.dx, s.h_factor * f.dx, g.volume, s.D_e * g.diffusivity);
  out.state.assign(g.sites(), 0);
  // Only the column's sites and, along the axis, its layers hold anything: the box of them, in
  // site order (so the outlet sites ascend).
  std::array<long, 3> lo{0, 0, 0}, hi{1, 1, 1};
  for (int a = 0; a < f.dim; ++a) {
    const long extra = a == axis ? layers : 0;
    lo[std::size_t(a)] = shift[std::size_t(a)] - extra;
    hi[std::size_t(a)] = shift[std::size_t(a)] + long(l.dims[std::size_t(a)]) + extra;
  }
  const long nx = g.dims[0], ny = g.dims[1], n = long(l.dims[std::size_t(axis)]);
  for (long z = lo[2]; z < hi[2]; ++z)
    for (long y = lo[1]; y < hi[1]; ++y)
      for (long x = lo[0]; x < hi[0]; ++x) {
        const std::array<long, 3> c{x - shift[0], y - shift[1], z - shift[2]};
        const long along = c[std::size_t(axis)];
        const long s_box = x + nx * (y + ny * z);
        if (along < 0) {
          out.state[std::size_t(s_box)] = detail::LatticeOperator::kInlet;
        } else if (along >= n) {
          out.state[std::size_t(s_box)] = detail::LatticeOperator::kParticle;
          out.outlet.push_back(s_box);
        } else if (sites.fluid(int(c[0]), int(c[1]), int(c[2]))) {
          out.state[std::size_t(s_box)] = detail::LatticeOperator::kParticle | detail::LatticeOperator::kUnknown;
        }
      }
  return out;
}

}  // namespace

std::string latticeFileSteadyRefusal(const LatticeLayout& l, const SteadySettings& s) {
  const ParticleSet& p = l.frame;
  if (s.h_factor > 1.0 + 1e-12)
    return "a steady solve from the lattice file's sites takes h <= dx (h_factor " + std::to_string(s.h_factor) + ")";
  if (s.general_path) return "a steady solve from the lattice file's sites runs the lattice operator, not the general one";
  if (!l.info.flood_filled)
    return l.path + ": not flood-filled (closed pores may remain, which only a flood fill of the whole medium finds)";
  for (int a = 0; a < 3; ++a) {
    const std::size_t u = std::size_t(a);
    if ((s.wrap[u] || s.mirror[u]) && (a == p.axis || a >= p.dim))
      return "a steady solve from the lattice file's sites wraps or mirrors lateral axes only, not " + axisName(a);
    if (s.wrap[u] && s.mirror[u]) return "axis " + axisName(a) + " cannot be both wrapped and mirrored";
    if (a != p.axis && a < p.dim && p.periodic[u] && !s.wrap[u])
      return l.path + " is periodic along " + axisName(a) +
             " and its flood fill wrapped there: walls or mirror planes there may close pores, which only a flood "
             "fill of the whole medium finds";
  }
  // The fill's connectivity: sites joined when r < 2 h_fill. A smaller h here could split a pore.
  const nlohmann::json params = nlohmann::json::parse(l.info.generator_params, nullptr, false);
  if (params.is_object() && params.contains("h_factor") && params["h_factor"].is_number() &&
      params["h_factor"].get<double>() > s.h_factor * (1.0 + 1e-12))
    return l.path + " was flood-filled at h_factor " + std::to_string(params["h_factor"].get<double>()) +
           ", above this solve's " + std::to_string(s.h_factor) + ": pores joined there may be split here";
  return "";
}

LatticeFileSteady solveSteadyFromLatticeFile(const std::string& path, const SteadySettings& s) {
  validateSteadySettings(s);
  return solveSteadyFromLatticeFile(readLatticeLayout(path), s);
}

LatticeFileSteady solveSteadyFromLatticeFile(const LatticeLayout& layout, const SteadySettings& s) {
  const auto start = Clock::now();
  validateSteadySettings(s);
  LatticeFileSteady out;
  out.layout = layout;
  const LatticeLayout& l = out.layout;
  if (const std::string why = latticeFileSteadyRefusal(l, s); !why.empty()) throw std::invalid_argument(why);
  const ParticleSet& f = l.frame;
  SteadyResult& r = out.steady;
  r.lattice_path = true;

  // The open porosity as solveSteady sums it: every fluid site is open (the fill kept only those),
  // each adds its volume in turn.
  const double volume = std::pow(f.dx, f.dim);
  double open_volume = 0.0;
  for (std::int64_t i = 0; i < l.fluid_site_count; ++i) open_volume += volume;
  r.porosity_open = open_volume / f.columnVolume();
  r.flux_open = openColumnFluxLinear(f, s.D_e, s.h_factor * f.dx, s.wrap, s.mirror);

  SiteBoxOperator box;
  {
    const LatticeBoxSites sites = readLatticeBox(l, SiteBox{{0, 0, 0}, l.dims}, 0);
    checkPartitionCounts(l, std::int64_t(sites.box_fluid_sites), std::int64_t(sites.box_solid_sites));
    out.voxels_read = sites.voxels_read;
    box = siteBox(l, sites, s);
  }
  r.connectivity_seconds = since(start);
  if (l.fluid_site_count > 0) {
    const std::size_t particles = std::size_t(l.fluid_site_count) + box.outlet.size() * 2;  // the inlet's as many
    const int threads = detail::threadsFor(particles, detail::resolveThreads(s.threads));
    const auto t_op = Clock::now();
    const detail::LatticeOperator op(box.grid, std::move(box.state), std::move(box.outlet), f.dx, threads);
    const double op_seconds = since(t_op);
    detail::FluxSolve flux = detail::solveFlux(op, s);
    flux.setup_seconds += op_seconds;
    detail::takeFlux(flux, f.columnVolume() / f.length(), f.axis, f.dim, r);
  }
  r.tau = steadyTau(r.porosity_open, r.flux_open, r.flux);
  r.wall_seconds = since(start);
  return out;
}

}  // namespace poresph
