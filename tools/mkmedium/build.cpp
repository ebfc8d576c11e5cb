// mkmedium: the three generators, from parsed options to a voxelised column and its parameters.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "options.hpp"
#include "poresph/geom/emit_particles.hpp"
#include "poresph/geom/inline_array.hpp"
#include "poresph/geom/memory_budget.hpp"
#include "poresph/geom/subvoxel.hpp"
#include "poresph/geom/tiff_io.hpp"
#include "poresph/geom/voxelise.hpp"
#include "poresph/version.hpp"

namespace mkmedium {
namespace {

using nlohmann::json;
namespace g = poresph::geom;

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

json range(const g::LengthRange& r) { return json{{"min", r.min}, {"max", r.max}}; }

/// Refuses, before any work, a lattice that cannot fit in memory (memory_budget.hpp).
void refuseHopelessLattice(const Options& o) {
  double sites = 1.0;
  std::string dims;
  for (double extent : o.size) {
    const double n = std::max(1.0, std::round(extent / o.dx));
    sites *= n;
    dims += (dims.empty() ? "" : " x ") + fmt("%.0f", n);
  }
  const double need = g::kBuildBytesPerSite * sites, have = g::availableMemoryBytes();
  if (have > 0.0 && need > have)
    throw std::invalid_argument("dx: the " + dims + " lattice (" + fmt("%.3g", sites) + " sites) needs at least " +
                                fmt("%.3g", need / 1e9) + " GB, more than the " + fmt("%.3g", have / 1e9) +
                                " GB free: use a coarser --dx or a smaller --size");
}

/// Fills in the mode's defaults and checks the shared options.
void complete(Options& o) {
  if (o.mode != Mode::Inline && o.mode != Mode::Image) o.dim = 3;
  if (o.dim != 2 && o.dim != 3) throw std::invalid_argument("dim: must be 2 or 3");
  if (o.dx == 0.0) o.dx = o.dim == 2 ? 0.1e-3 : 0.2e-3;
  if (!(o.dx > 0.0)) throw std::invalid_argument("dx: must be a positive length");
  if (o.size.empty()) {
    if (o.mode == Mode::Inline) o.size = o.dim == 2 ? std::vector<double>{12e-3, 12e-3}
                                                     : std::vector<double>{12e-3, 12e-3, 12e-3};
    else o.size = {12e-3, 12e-3, 17.5e-3};
  }
  if (int(o.size.size()) != o.dim)
    throw std::invalid_argument("size: give " + std::to_string(o.dim) + " comma-separated lengths for a " +
                                std::to_string(o.dim) + "-D medium");
  for (double s : o.size)
    if (!(s > 0.0)) throw std::invalid_argument("size: every column extent must be a positive length");
  if (o.porosity && !(*o.porosity > 0.0 && *o.porosity < 1.0))
    throw std::invalid_argument("porosity: must lie in (0, 1), got " + fmt("%g", *o.porosity));
  if (!(o.h_factor > 0.0 && o.h_factor <= 8.0)) throw std::invalid_argument("h-factor: must lie in (0, 8]");
  const int wrapped = o.periodic == Periodic::All ? o.dim : o.periodic == Periodic::Lateral ? o.dim - 1 : 0;
  for (int a = 0; a < 3; ++a) o.periodic_axes[a] = a < wrapped;  // the gradient axis is the last
  refuseHopelessLattice(o);
}

poresph::Vec3 vec(const std::vector<double>& v) { return {v[0], v[1], v.size() > 2 ? v[2] : 0.0}; }

void plates(Options& o, Built& b) {
  g::PlateSettings& s = o.plates;
  s.size = vec(o.size);
  s.dx = o.dx;
  s.seed = o.seed;
  s.periodic = o.periodic_axes;
  if (o.porosity) s.target_porosity = *o.porosity;
  if (o.porosity && s.count > 0) throw std::invalid_argument("count: give --count or --porosity, not both");
  g::PlateMedium m = g::makePlateMedium(s);
  if (!m.warning.empty()) b.warnings.push_back(m.warning);
  b.mask = std::move(m.mask);
  b.plates = std::move(m.plates);
  b.params["plates"] = {
      {"angle_deg", s.angle_deg},
      {"azimuth_deg", s.random_azimuth ? json("random") : json(s.azimuth_deg)},
      {"spin_deg", s.random_spin ? json("random") : json(s.spin_deg)},
      {"length", range(s.length)},
      {"width", range(s.width)},
      {"thickness", range(s.thickness)},
      {"centres", s.centres == g::CentreRegion::Dilated ? "dilated" : "column"},
      {"target_porosity", s.count > 0 ? json(nullptr) : json(s.target_porosity)},
      {"count_requested", s.count},
      {"max_count", s.max_count},
      {"plates_drawn", b.plates.size()},
      {"plates_in_column", m.plates_in_column},
      {"porosity_voxel", m.porosity}};
  std::ostringstream t;
  t << b.plates.size() << " plates drawn (" << m.plates_in_column << " reach into the column), tilt "
    << s.angle_deg << " deg, centres ";
  // Along periodic axes the centres fill exactly one period whatever --centres says.
  if (o.periodic == Periodic::All) t << "uniform in the periodic cell";
  else if (o.periodic == Periodic::Lateral && s.centres == g::CentreRegion::Dilated) t << "in the column dilated along z";
  else t << "in the " << (s.centres == g::CentreRegion::Dilated ? "dilated " : "") << "column";
  if (s.count == 0) t << "; target porosity " << s.target_porosity;
  b.summary = t.str();
}

void spheres(Options& o, Built& b) {
  g::PackSettings& s = o.pack;
  b.mask = g::makeLattice(3, vec(o.size), o.dx);
  // The DEM box and sampled column are exactly the lattice's, so that its porosity target and
  // the voxel porosity refer to the same volume.
  s.box_x = b.mask.dims[0] * o.dx;
  s.box_y = b.mask.dims[1] * o.dx;
  s.column_height = b.mask.dims[2] * o.dx;
  s.periodic_sides = o.periodic == Periodic::Lateral;  // main() refuses `all`: floor and plate stay
  s.seed = o.seed;
  if (o.porosity) s.target_porosity = *o.porosity;
  std::string auto_note;
  if (o.auto_sphere_count) {
    // The paper's 400 spheres of 1-2.5 mm hold too little solid for n = 0.45 in a 12 x 12 x 17.5 mm
    // column: without an explicit --sphere-count take the DEM's own estimate when it is larger.
    const int needed = g::spheresNeeded(s);
    if (needed > s.count) {
      auto_note = " (" + std::to_string(s.count) + " are too few for this column: count raised to the estimate)";
      s.count = needed;
    }
  }
  const std::string warn = g::checkResolution(s.d_min, o.dx, "sphere diameter");
  if (!warn.empty()) b.warnings.push_back(warn);
  // The DEM's stages are progress: for a person at a terminal, not for a log.
  const bool show_progress = !o.quiet && isatty(STDERR_FILENO);
  auto progress = [&](const std::string& m) {
    if (show_progress) std::cerr << "mkmedium: " << m << '\n';
  };
  g::PackResult r = g::packSpheres(s, progress);
  std::vector<g::Sphere> moved = r.spheres;
  for (auto& sp : moved)
    for (int a = 0; a < 3; ++a) sp.centre[a] -= r.column_lo[a];  // column lo -> lattice origin
  g::addSpheres(b.mask, 3, moved, o.periodic_axes);
  b.bodies = moved;
  const double nvox = g::porosity(b.mask);
  b.params["spheres"] = {
      {"count", s.count}, {"count_automatic", o.auto_sphere_count}, {"d_min", s.d_min}, {"d_max", s.d_max}, {"distribution", s.distribution},
      {"lognormal_sigma", s.lognormal_sigma}, {"box_x", s.box_x}, {"box_y", s.box_y},
      {"column_z0", s.column_z0}, {"column_height", s.column_height}, {"periodic_sides", s.periodic_sides},
      {"target_porosity", s.target_porosity}, {"porosity_tolerance", s.porosity_tolerance},
      {"density", s.density}, {"gravity", s.gravity}, {"normal_stiffness", r.normal_stiffness},
      {"impact_overlap", s.impact_overlap}, {"tangential_ratio", s.tangential_ratio},
      {"friction", s.friction}, {"wall_friction", s.wall_friction},
      {"compression_friction", s.compression_friction}, {"restitution", s.restitution},
      {"time_step_fraction", s.time_step_fraction}, {"time_step", r.time_step},
      {"cloud_fraction", s.cloud_fraction}, {"settle_threshold", s.settle_threshold},
      {"plate_speed", s.plate_speed}, {"max_overlap_limit", s.max_overlap_limit}, {"max_time", s.max_time},
      {"column_lo", r.column_lo}, {"column_hi", r.column_hi},
      {"offset_to_lattice", {-r.column_lo[0], -r.column_lo[1], -r.column_lo[2]}},
      {"porosity_column", r.porosity_column}, {"porosity_settled", r.porosity_settled},
      {"porosity_voxel", nvox}, {"mean_overlap", r.mean_overlap}, {"max_overlap", r.max_overlap},
      {"coordination", r.coordination}, {"kinetic_energy_ratio", r.kinetic_energy_ratio},
      {"plate_z", r.plate_z}, {"plate_pressure", r.plate_pressure}, {"steps", r.steps},
      {"dem_seconds", r.wall_seconds}};
  std::ostringstream t;
  t << s.count << " spheres" << auto_note << " packed by DEM in " << fmt("%.1f", r.wall_seconds) << " s: column porosity "
    << fmt("%.4f", r.porosity_column) << " (exact; voxelised " << fmt("%.4f", nvox) << ", target "
    << s.target_porosity << "), overlap mean " << fmt("%.2e", r.mean_overlap) << " max "
    << fmt("%.2e", r.max_overlap) << " of the radius, coordination " << fmt("%.2f", r.coordination);
  b.summary = t.str();
  b.pack = std::move(r);
}

void inlineArray(Options& o, Built& b) {
  if (o.radius && o.porosity) throw std::invalid_argument("radius: give --radius or --porosity, not both");
  if (o.radius && !(*o.radius > 0.0)) throw std::invalid_argument("radius: must be a positive length");
  const double r = o.radius ? *o.radius
                 : o.porosity ? g::inlineRadiusForPorosity(o.dim, o.pitch, *o.porosity)
                              : 1.0e-3;
  b.mask = g::makeLattice(o.dim, vec(o.size), o.dx);
  g::InlineSettings s;
  s.dim = o.dim;
  s.radius = r;
  s.pitch = o.pitch;
  s.periodic = o.periodic_axes;
  for (int a = 0; a < o.dim; ++a) s.size[a] = b.mask.dims[a] * o.dx;
  const std::string warn = g::checkResolution(2.0 * r, o.dx, o.dim == 2 ? "circle diameter" : "sphere diameter");
  if (!warn.empty()) b.warnings.push_back(warn);
  for (int a = 0; a < o.dim; ++a) {
    const double cells = s.size[a] / o.pitch;
    if (s.periodic[a] && std::abs(cells - std::round(cells)) > 1e-6)
      b.warnings.push_back("warning: periodic along " + std::string(1, "xyz"[a]) + ", the column (" +
                           fmt("%g", s.size[a] * 1e3) + " mm) is not a whole number of pitches (" +
                           fmt("%g", o.pitch * 1e3) + " mm): the wrapped array has a seam at that face");
  }
  const auto bodies = g::inlineArray(s);
  g::addSpheres(b.mask, o.dim, bodies, s.periodic);
  b.bodies = bodies;
  const double n_cont = g::inlinePorosity(o.dim, r, o.pitch);
  b.params["inline"] = {{"dim", o.dim},
                        {"radius", r},
                        {"pitch", o.pitch},
                        {"porosity_requested", o.porosity ? json(*o.porosity) : json(nullptr)},
                        {"porosity_continuum", n_cont},
                        {"bodies", bodies.size()},
                        {"porosity_voxel", g::porosity(b.mask)}};
  std::ostringstream t;
  t << bodies.size() << (o.dim == 2 ? " circles" : " spheres") << " of radius " << r * 1e3 << " mm on a "
    << o.pitch * 1e3 << " mm pitch (continuum porosity " << fmt("%.4f", n_cont) << ")";
  b.summary = t.str();
}

/// Reads --image (unless the caller gave the image itself), crops it and sets the medium's
/// dimension, column size and (no --dx) spacing from it.
poresph::geom::PoreImage readImage(Options& o, std::optional<poresph::geom::PoreImage>& given) {
  const ImageOptions& io = o.image;
  if (o.dx == 0.0 && (given || io.format != "tiff"))
    throw std::invalid_argument("dx: --image needs --dx (a .npy or raw file carries no voxel size)");
  poresph::geom::PoreImage im = given                ? std::move(*given)
                                : io.format == "tiff" ? poresph::geom::readTiff(io.path, io.rule)
                                : io.format == "npy"  ? poresph::geom::readNpy(io.path, io.rule)
                                                      : poresph::geom::readRaw(io.path, io.raw_dims, io.raw_type,
                                                                               io.big_endian, io.rule);
  if (o.dx == 0.0 && !im.dx)
    throw std::invalid_argument("dx: " + io.path + " states no voxel size (no resolution tags, or unit none without an ImageJ unit): give --dx");
  if (o.dx == 0.0) o.dx = *im.dx;  // a given --dx overrides the tags (both are recorded)
  if (io.crop) {
    if (io.crop_axes != im.dim)
      throw std::invalid_argument("crop: give " + std::to_string(im.dim) + " ranges for this " + std::to_string(im.dim) +
                                  "-D image, not " + std::to_string(io.crop_axes));
    std::array<long, 3> lo{0, 0, 0}, hi = im.dims;
    for (std::size_t a = 0; a < std::size_t(im.dim); ++a) lo[a] = (*io.crop)[a][0], hi[a] = (*io.crop)[a][1];
    im = poresph::geom::crop(im, lo, hi);
  }
  if (io.coarsen > 1) {
    im = poresph::geom::coarsen(im, io.coarsen);
    o.dx *= io.coarsen;
  }
  o.dim = im.dim;
  const int axis = io.axis < 0 ? im.dim - 1 : io.axis;
  if (axis >= im.dim) throw std::invalid_argument(std::string("axis: the image is 2-D and has no axis ") + "xyz"[axis]);
  // The column's lattice is the image's, permuted so that the gradient axis is the last.
  o.size.clear();
  for (int a = 0; a < im.dim; ++a)
    if (a != axis) o.size.push_back(double(im.dims[std::size_t(a)]) * o.dx);
  o.size.push_back(double(im.dims[std::size_t(axis)]) * o.dx);
  return im;
}

void imageColumn(const Options& o, const poresph::geom::PoreImage& im, bool dx_given, Built& b) {
  const ImageOptions& io = o.image;
  const int axis = io.axis < 0 ? im.dim - 1 : io.axis;
  b.mask = poresph::geom::columnMask(im, o.dx, axis);
  json rule = io.rule.value       ? json{{"pore_value", *io.rule.value}}
              : io.rule.threshold ? json{{"threshold", *io.rule.threshold}, {"pore", io.rule.below ? "below" : "above"}}
                                  : json{{"pore", "true (boolean image)"}};
  json crop = nullptr;
  if (io.crop) {
    crop = json::array();
    for (int a = 0; a < im.dim; ++a) crop.push_back({(*io.crop)[std::size_t(a)][0], (*io.crop)[std::size_t(a)][1]});
  }
  b.params["image"] = {{"path", io.path},
                       {"format", io.format},
                       {"raw_dims", io.format == "raw" ? json(io.raw_dims) : json(nullptr)},
                       {"raw_type", io.format == "raw" ? json(io.raw_type_name) : json(nullptr)},
                       {"raw_endian", io.format == "raw" ? json(io.big_endian ? "big" : "little") : json(nullptr)},
                       {"rule", rule},
                       {"dx_in_file", im.dx ? json(*im.dx / io.coarsen) : json(nullptr)},
                       {"coarsen", io.coarsen},
                       {"voxel_size", o.dx / io.coarsen},
                       {"dx_from", dx_given ? "--dx" : "the file's resolution tags"},
                       {"gradient_axis_of_image", std::string(1, "xyz"[axis])},
                       {"crop", crop},
                       {"voxels", {im.dims[0], im.dims[1], im.dims[2]}},
                       {"porosity_voxel", g::porosity(b.mask)}};
  std::ostringstream t;
  t << "image " << io.path << " (" << io.format << ", " << im.dims[0] << " x " << im.dims[1];
  if (im.dim == 3) t << " x " << im.dims[2];
  t << " voxels";
  if (io.coarsen > 1) t << " after coarsening by " << io.coarsen;
  t << ", gradient along its " << "xyz"[axis] << " axis)";
  b.summary = t.str();
}

}  // namespace

Built buildColumn(Options& o, std::optional<poresph::geom::PoreImage> image) {
  std::optional<poresph::geom::PoreImage> im;
  const bool dx_given = o.dx != 0.0;
  if (o.mode == Mode::Image) im = readImage(o, image);  // the image sets the dimension, column size and maybe dx
  complete(o);
  Built b;
  if (o.mode == Mode::Plates) plates(o, b);
  else if (o.mode == Mode::Spheres) spheres(o, b);
  else if (o.mode == Mode::Image) imageColumn(o, *im, dx_given, b);
  else inlineArray(o, b);

  std::vector<double> actual;
  bool differs = false;
  for (int a = 0; a < o.dim; ++a) {
    actual.push_back(b.mask.dims[a] * o.dx);
    if (std::abs(actual[a] - o.size[a]) > 1e-9 * o.size[a]) differs = true;
  }
  if (differs) {
    std::ostringstream w;
    w << "note: the column is";
    for (int a = 0; a < o.dim; ++a) w << (a ? " x " : " ") << actual[a] * 1e3;
    w << " mm (a whole number of dx = " << o.dx * 1e3 << " mm sites), not the requested";
    for (int a = 0; a < o.dim; ++a) w << (a ? " x " : " ") << o.size[a] * 1e3;
    w << " mm";
    b.warnings.push_back(w.str());
  }
  const char* names[] = {"spheres", "plates", "inline", "image"};
  b.params["mode"] = names[int(o.mode)];
  b.params["seed"] = o.seed;
  b.params["dim"] = o.dim;
  b.params["dx"] = o.dx;
  b.params["size_requested"] = o.size;
  b.params["size"] = actual;
  b.params["sites"] = {b.mask.dims[0], b.mask.dims[1], b.mask.dims[2]};
  b.params["porosity_target"] = o.porosity ? json(*o.porosity) : json(nullptr);
  b.params["h_factor"] = o.h_factor;
  b.params["keep_closed"] = o.keep_closed;
  b.params["subvoxel"] = o.subvoxel ? "on" : "off";
  b.params["boundary_layers"] = 3;
  b.params["gradient_axis"] = o.dim - 1;
  const char* periodic_names[] = {"none", "lateral", "all"};
  b.params["periodic"] = periodic_names[int(o.periodic)];
  std::string along;
  for (int a = 0; a < 3; ++a)
    if (o.periodic_axes[a]) along += std::string(along.empty() ? "" : ", ") + "xyz"[a];
  if (!along.empty()) b.summary += "; periodic along " + along;
  return b;
}

}  // namespace mkmedium

namespace mkmedium {

ColumnMedium makeColumnMedium(const Options& o, const Built& b, const std::string& generator) {
  ColumnMedium c;
  // Sub-voxel: every cell holding fluid is a site of the medium (cutCellMask), its particle then
  // takes the cell's fluid volume and its pairs the apertures of the exact geometry.
  std::vector<double> phi;
  if (o.subvoxel) {
    phi = o.mode == Mode::Plates ? g::cellFluidFractions(b.mask, b.plates, o.periodic_axes)
                                 : g::cellFluidFractions(b.mask, o.dim, b.bodies, o.periodic_axes);
    c.cut_sites = g::cutCellMask(b.mask, phi);
  }
  const poresph::SolidMask& sites = c.sites(b);
  c.fill = g::floodFill(sites, o.dim, o.dim - 1, o.h_factor, o.periodic_axes);
  if (c.fill.pore_sites == 0) throw std::invalid_argument("porosity: the voxelised column has no pore space at all");
  if (c.fill.open_sites == 0 && !o.keep_closed)
    throw std::invalid_argument(
        "porosity: no pore space is connected to either end face (use --keep-closed to write it anyway)");
  g::EmitSettings es;
  es.dim = o.dim;
  es.axis = o.dim - 1;
  es.keep_closed = o.keep_closed;
  es.periodic = o.periodic_axes;
  c.medium = g::makeMedium(sites, c.fill, es);
  if (o.subvoxel) {
    if (o.mode == Mode::Plates) g::applySubvoxel(c.medium.particles, b.mask, phi, b.plates, o.periodic_axes);
    else g::applySubvoxel(c.medium.particles, b.mask, phi, b.bodies, o.periodic_axes);
    // Cut cells every pair of which is sealed by solid are closed pores too.
    if (!o.keep_closed) c.medium.info.closed_pore_count +=
        std::int64_t(g::removeSealedCutCells(c.medium.particles, b.mask, phi, o.periodic_axes).components);
    // Porosities are the exact fluid volumes: every cell's, and the open particles'.
    double total = 0.0, open = 0.0;
    for (double f : phi) total += f;
    for (std::size_t i = 0; i < c.medium.particles.size(); ++i)
      if (c.medium.particles.kind[i] == poresph::Kind::Fluid) open += c.medium.particles.volume[i];
    c.medium.info.porosity = total / double(b.mask.sites());
    c.medium.info.porosity_open = open / c.medium.particles.columnVolume();
    if (!o.keep_closed && total > 0.0)
      c.medium.info.closed_pore_fraction = std::max(0.0, 1.0 - open / (total * std::pow(b.mask.dx, o.dim)));
  }
  c.medium.info.generator = generator;
  c.medium.info.generator_version = poresph::kVersion;
  c.medium.info.generator_params = b.params.dump();
  c.medium.info.seed = o.seed;
  return c;
}

}  // namespace mkmedium
