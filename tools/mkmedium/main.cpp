// mkmedium: makes a porous medium (DEM sphere packing, Monte-Carlo plates, in-line array),
// voxelises it at the lattice-site centres, removes closed pores and writes medium.vdb.
// Bad input: one line on stderr, exit 2, nothing written. See docs/GEOMETRY.md.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "options.hpp"
#include "poresph/geom/emit_particles.hpp"
#include "poresph/geom/mesh_export.hpp"
#include "poresph/geom/preview.hpp"
#include "poresph/geom/tiff_io.hpp"
#include "poresph/output_file.hpp"
#include "poresph/version.hpp"
#include "runtime_tuning.hpp"
#include "distinct_paths.hpp"
#include "typed_values.hpp"
#include "units.hpp"

namespace {

using mkmedium::Mode;
using mkmedium::Options;
namespace g = poresph::geom;
namespace fs = std::filesystem;

/// A bad command line or unreachable settings: exit 2.
struct BadInput : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

g::LengthRange parseRange(const std::string& text, const std::string& flag) {
  const auto colon = text.find(':');
  g::LengthRange r;
  r.min = poresph::cli::parseLength(text.substr(0, colon), flag);
  r.max = colon == std::string::npos ? r.min : poresph::cli::parseLength(text.substr(colon + 1), flag);
  if (!(r.min > 0.0)) throw BadInput(flag + ": lengths must be positive");
  if (r.min > r.max) throw BadInput(flag + ": min '" + text.substr(0, colon) + "' exceeds max '" + text.substr(colon + 1) + "'");
  return r;
}

std::vector<double> parseSize(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(poresph::cli::parseLength(item, "--size"));
  return out;
}

/// "random" or an angle in degrees.
void parseAngle(const std::string& text, const std::string& flag, double& value, bool& random) {
  random = text == "random";
  if (random) return;
  try {
    std::size_t used = 0;
    value = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw BadInput(flag + ": '" + text + "' is neither an angle in degrees nor 'random'");
  }
}

std::string thousands(std::size_t n) {
  std::string s = std::to_string(n);
  for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), ",");
  return s;
}

void parseImageOptions(const CLI::App& app, mkmedium::ImageOptions& io, const std::string& image,
                       const mkmedium::ImageFileText& text, const std::string& axis, double pore_value, double threshold,
                       bool pore_below, bool pore_above) {
  for (const char* flag : {"--size", "--porosity", "--periodic", "--seed"})
    if (app.count(flag) > 0) throw BadInput(std::string(flag) + ": does not apply to --image (the image defines the medium)");
  try {
    io = mkmedium::imageFileOptions(image, text, [](const std::string& option) { return "--" + option; });
  } catch (const std::invalid_argument& e) {
    throw BadInput(e.what());
  }
  if (io.format != "raw")
    for (const char* flag : {"--raw-type", "--raw-endian"})
      if (app.count(flag) > 0) throw BadInput(std::string(flag) + ": applies to raw images (--raw-dims) only");
  const bool by_value = app.count("--pore-value") > 0, by_threshold = app.count("--threshold") > 0;
  if (by_value && by_threshold) throw BadInput("--pore-value and --threshold: give one of them");
  if (by_threshold && pore_below == pore_above)
    throw BadInput("--threshold: say which side is pore with --pore-below or --pore-above");
  if (!by_threshold && (pore_below || pore_above)) throw BadInput("--pore-below/--pore-above: need --threshold");
  if (by_value) io.rule.value = pore_value;
  if (by_threshold) io.rule.threshold = threshold, io.rule.below = pore_below;
  if (!axis.empty()) {
    if (axis != "x" && axis != "y" && axis != "z") throw BadInput("--axis: must be x, y or z");
    io.axis = axis[0] - 'x';
  }
}

int run(int argc, char** argv) {
  const auto t0 = std::chrono::steady_clock::now();
  CLI::App app{"mkmedium: make a porous medium for sphdiff (poresph " + std::string(poresph::kVersion) + ")"};
  app.set_version_flag("--version", std::string(poresph::kVersion));
  Options o;
  bool spheres = false, plates = false, inline_ = false;
  std::string image, axis;
  mkmedium::ImageFileText image_text;
  double pore_value = 0.0, threshold = 0.0;
  bool pore_below = false, pore_above = false;
  std::string dx = "", size = "", azimuth = "0", spin = "random", plen = "2mm:3mm", pwid = "1.6mm:2.4mm",
              pthk = "0.4mm:0.8mm", diameter = "1mm:2.5mm", column_z0 = "0", radius = "", pitch = "3mm",
              centres = "dilated", periodic = "none", subvoxel = "off";
  double porosity = 0.0;
  app.add_flag("--spheres", spheres, "DEM gravity-packed, plate-compressed sphere column");
  app.add_flag("--plates", plates, "Monte-Carlo oriented cuboid plates (Boolean model)");
  app.add_flag("--inline", inline_, "in-line array: circles on a square (2-D) or spheres on a cubic (3-D) lattice");
  app.add_option("--image", image, "a segmented or grey image: FILE.tif (multi-page), a directory or glob of 2-D TIFF slices, FILE.npy (NumPy) or a headerless raw volume (--raw-dims)");
  app.add_option("-o,--output", o.output, "output medium file (medium.vdb)")->required();
  app.add_option("--seed", o.seed, "random seed (recorded in the file)")->capture_default_str();
  app.add_option("--dx", dx, "lattice spacing (default 0.2mm in 3-D, 0.1mm in 2-D)");
  app.add_option("--size", size, "column X,Y[,Z] (default 12mm,12mm,17.5mm; inline 12mm square or cube)");
  auto* por = app.add_option("--porosity", porosity, "target porosity in (0, 1) (default 0.45; inline: sets the radius)");
  app.add_option("--h-factor", o.h_factor, "flood-fill connectivity: sites joined when r < 2 h, h = h-factor dx")
      ->capture_default_str();
  app.add_option("--periodic", periodic,
                 "faces the shapes wrap across: none, lateral (all but the gradient axis; spheres: periodic DEM sides) "
                 "or all (plates, inline)")
      ->capture_default_str();
  app.add_flag("--keep-closed", o.keep_closed, "keep closed pores in the particle set");
  app.add_option("--subvoxel", subvoxel,
                 "on: cut cells (particle volume = the cell's fluid fraction, pair apertures from the exact geometry; "
                 "--inline, --spheres and --plates); off: the staircase (a site is pore when its centre is)")
      ->capture_default_str();
  app.add_option("--stl", o.stl, "also write the solid surface as STL (millimetres)");
  app.add_flag("--stl-ascii", o.stl_ascii, "write the STL as text rather than binary");
  app.add_option("--preview", o.preview, "also write three orthogonal mid-slices as PNG");
  app.add_option("--export-image", o.export_image,
                 "also write the pore mask (1 = pore, index [x, y, z]) as F.tif (8-bit pages, page = z), F.npy (NumPy) or F.raw (u8, x fastest)");
  app.add_flag("-q,--quiet", o.quiet, "no progress or summary (warnings still go to stderr)");

  std::vector<CLI::Option*> plate_opts = {
      app.add_option("--angle", o.plates.angle_deg, "plate tilt from the gradient axis [deg]: 0 vertical, 90 horizontal"),
      app.add_option("--azimuth", azimuth, "plate strike direction from x [deg], or 'random'"),
      app.add_option("--spin", spin, "in-plane rotation of the plate's length axis [deg], or 'random'"),
      app.add_option("--count", o.plates.count, "fixed number of plates (instead of a target porosity)"),
      app.add_option("--max-count", o.plates.max_count, "give up after this many plates"),
      app.add_option("--plate-length", plen, "plate length range min:max"),
      app.add_option("--plate-width", pwid, "plate width range min:max"),
      app.add_option("--plate-thickness", pthk, "plate thickness range min:max"),
      app.add_option("--centres", centres, "plate centres in the 'dilated' column (homogeneous) or the 'column'")};
  std::vector<CLI::Option*> sphere_opts = {
      app.add_option("--sphere-count", o.pack.count, "number of spheres (default: 400, or the estimate needed if larger)"),
      app.add_option("--diameter", diameter, "sphere diameter range min:max"),
      app.add_option("--distribution", o.pack.distribution, "uniform | volume-uniform | lognormal"),
      app.add_option("--friction", o.pack.friction, "sphere-sphere Coulomb friction"),
      app.add_option("--restitution", o.pack.restitution, "normal coefficient of restitution"),
      app.add_option("--column-z0", column_z0, "bottom of the sampled column above the floor")};
  std::vector<CLI::Option*> inline_opts = {
      app.add_option("--dim", o.dim, "2 (circles) or 3 (spheres)"),
      app.add_option("--radius", radius, "body radius (default 1mm)"),
      app.add_option("--pitch", pitch, "centre-to-centre distance (default 3mm)")};

  std::vector<CLI::Option*> image_opts = {
      app.add_option("--pore-value", pore_value, "image: voxels of this value are pore (label images)"),
      app.add_option("--threshold", threshold, "image: grey value separating pore from solid (with --pore-below or --pore-above)"),
      app.add_flag("--pore-below", pore_below, "image: values below --threshold are pore"),
      app.add_flag("--pore-above", pore_above, "image: values above --threshold are pore"),
      app.add_option("--axis", axis, "image: the gradient axis x, y or z (default: the image's last axis)"),
      app.add_option("--crop", image_text.crop, "image: keep voxels X0:X1,Y0:Y1[,Z0:Z1] (end exclusive)"),
      app.add_option("--coarsen", image_text.coarsen,
                     "image: merge each block of N^dim voxels (after --crop) into one site of N voxel sizes, pore when at "
                     "least half the block is (default 1)"),
      app.add_option("--raw-dims", image_text.raw_dims, "raw image: voxels X,Y[,Z] (x fastest in the file)"),
      app.add_option("--raw-type", image_text.raw_type, "raw image: u8, u16, i16, u32, i32, f32 or f64"),
      app.add_option("--raw-endian", image_text.raw_endian, "raw image: little or big")};

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    throw BadInput(poresph::cli::parseErrorLine(app, e));
  }
  poresph::cli::refuseSilentDefaults(app, {"--dx"});

  const bool from_image = app.count("--image") > 0;
  if (int(spheres) + int(plates) + int(inline_) + int(from_image) != 1)
    throw BadInput("mode: give exactly one of --spheres, --plates, --inline, --image");
  o.mode = spheres ? Mode::Spheres : plates ? Mode::Plates : inline_ ? Mode::Inline : Mode::Image;
  auto only = [&](const std::vector<CLI::Option*>& opts, Mode m, const char* flag) {
    for (auto* opt : opts)
      if (opt->count() && o.mode != m) throw BadInput(opt->get_name() + ": applies to " + flag + " only");
  };
  only(plate_opts, Mode::Plates, "--plates");
  only(sphere_opts, Mode::Spheres, "--spheres");
  only(inline_opts, Mode::Inline, "--inline");
  only(image_opts, Mode::Image, "--image");
  if (o.mode == Mode::Image)
    parseImageOptions(app, o.image, image, image_text, axis, pore_value, threshold, pore_below, pore_above);

  if (periodic == "none") o.periodic = mkmedium::Periodic::None;
  else if (periodic == "lateral") o.periodic = mkmedium::Periodic::Lateral;
  else if (periodic == "all") o.periodic = mkmedium::Periodic::All;
  else throw BadInput("--periodic: '" + periodic + "' is not one of none, lateral, all");
  if (o.mode == Mode::Spheres && o.periodic == mkmedium::Periodic::All)
    throw BadInput("--periodic all is not available for --spheres (the DEM column has a floor and a plate): use lateral");

  if (subvoxel != "on" && subvoxel != "off") throw BadInput("--subvoxel: '" + subvoxel + "' is not one of on, off");
  o.subvoxel = subvoxel == "on";
  if (o.subvoxel && o.mode == Mode::Image)
    throw BadInput("--subvoxel on: available for --inline, --spheres and --plates (exact cut cells of the shapes); "
                   "an image is voxelised as a staircase only");

  o.auto_sphere_count = sphere_opts[0]->count() == 0;
  if (!dx.empty()) o.dx = poresph::cli::parseLength(dx, "--dx");
  if (!size.empty()) o.size = parseSize(size);
  if (*por) o.porosity = porosity;
  parseAngle(azimuth, "--azimuth", o.plates.azimuth_deg, o.plates.random_azimuth);
  parseAngle(spin, "--spin", o.plates.spin_deg, o.plates.random_spin);
  o.plates.length = parseRange(plen, "--plate-length");
  o.plates.width = parseRange(pwid, "--plate-width");
  o.plates.thickness = parseRange(pthk, "--plate-thickness");
  if (centres != "dilated" && centres != "column") throw BadInput("--centres: must be 'dilated' or 'column'");
  o.plates.centres = centres == "dilated" ? g::CentreRegion::Dilated : g::CentreRegion::Column;
  const g::LengthRange d = parseRange(diameter, "--diameter");
  o.pack.d_min = d.min;
  o.pack.d_max = d.max;
  o.pack.column_z0 = poresph::cli::parseLength(column_z0, "--column-z0");
  if (!radius.empty()) o.radius = poresph::cli::parseLength(radius, "--radius");
  o.pitch = poresph::cli::parseLength(pitch, "--pitch");

  {
    poresph::cli::NamedPaths out{{o.output, "--output"}};
    if (!o.stl.empty()) out.emplace_back(o.stl, "--stl");
    if (!o.preview.empty()) out.emplace_back(o.preview, "--preview");
    if (!o.export_image.empty()) out.emplace_back(o.export_image, "--export-image");
    poresph::cli::NamedPaths in;
    if (o.mode == Mode::Image)  // every slice of a TIFF stack is an input
      for (const std::string& f : o.image.format == "tiff" ? g::tiffFiles(o.image.path) : std::vector<std::string>{o.image.path})
        in.emplace_back(f, "--image");
    poresph::cli::refuseClobbering(in, out);
  }
  poresph::cli::checkWritable(o.output, "--output");
  if (!o.stl.empty()) poresph::cli::checkWritable(o.stl, "--stl");
  if (!o.preview.empty()) poresph::cli::checkWritable(o.preview, "--preview");
  if (!o.export_image.empty()) {
    const std::string ext = fs::path(o.export_image).extension().string();
    if (ext != ".npy" && ext != ".raw" && ext != ".tif" && ext != ".tiff")
      throw BadInput("--export-image: '" + o.export_image + "' must end in .tif, .tiff, .npy or .raw");
    poresph::cli::checkWritable(o.export_image, "--export-image");
  }
  const std::string csv = fs::path(o.output).replace_extension(".spheres.csv").string();

  mkmedium::Built b = mkmedium::buildColumn(o);
  for (const auto& w : b.warnings) std::cerr << "mkmedium: " << w << '\n';

  const mkmedium::ColumnMedium column = mkmedium::makeColumnMedium(o, b, "mkmedium");
  const g::FloodFill& fill = column.fill;
  const poresph::Medium& m = column.medium;
  if (!fill.spans) std::cerr << "mkmedium: warning: no pore path joins inlet and outlet (tau is infinite)\n";
  poresph::writeMedium(o.output, m);

  std::string extras;
  if (b.pack) {
    g::writeSpheresCsv(csv, *b.pack, o.pack);
    extras += ", " + csv;
  }
  if (!o.stl.empty()) {
    g::writeSolidStl(o.stl, b.mask, o.stl_ascii);
    extras += ", " + o.stl;
  }
  if (!o.export_image.empty()) {
    const std::string ext = fs::path(o.export_image).extension().string();
    const nlohmann::json description = {{"tool", "mkmedium"}, {"version", poresph::kVersion},
                                        {"content", "pore mask, 1 = pore; page z, column x, row y"}, {"params", b.params}};
    poresph::writeFileAtomically(o.export_image, ext == ".npy"   ? g::poreMaskNpy(b.mask, o.dim)
                                                 : ext == ".raw" ? g::poreMaskRaw(b.mask)
                                                                 : g::poreMaskTiff(b.mask, o.dim, description.dump()));
    extras += ", " + o.export_image;
  }
  if (!o.preview.empty()) {
    const g::RgbImage img = g::renderMidSlices(column.sites(b), &fill, 3);
    mkmedium::writePng(o.preview, img.width, img.height, img.rgb);
    extras += ", " + o.preview;
  }

  if (!o.quiet) {
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::size_t boundary = 0;
    for (auto k : m.particles.kind) boundary += k != poresph::Kind::Fluid;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "Lattice %d x %d%s sites at dx = %g mm. Porosity %.4f, open porosity %.4f, closed pores %.2f%% "
                  "of the pore space in %zu piece%s (%s); %s fluid and %s boundary particles",
                  b.mask.dims[0], b.mask.dims[1],
                  o.dim == 3 ? (" x " + std::to_string(b.mask.dims[2])).c_str() : "", o.dx * 1e3, m.info.porosity,
                  m.info.porosity_open, 100.0 * m.info.closed_pore_fraction, fill.closed_components,
                  fill.closed_components == 1 ? "" : "s", o.keep_closed ? "kept" : "removed",
                  thousands(m.particles.size() - boundary).c_str(), thousands(boundary).c_str());
    std::cout << "mkmedium: " << b.summary << ". " << buf << "; wrote " << o.output << extras << " in "
              << std::fixed;
    std::cout.precision(2);
    std::cout << secs << " s.\n";
  }
  return 0;
}

}  // namespace

/// Error messages are one line whatever the library put in them.
std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

int main(int argc, char** argv) {
  poresph::cli::tuneRuntime(argv);
  poresph::removeTempFilesOnSignal();  // a signal leaves no half-written temporary
  try {
    return run(argc, argv);
  } catch (const std::invalid_argument& e) {  // BadInput and the libraries' parameter errors
    std::cerr << "mkmedium: " << oneLine(e.what()) << '\n';
    return 2;
  } catch (const g::PackError& e) {  // unreachable packing target
    std::cerr << "mkmedium: " << oneLine(e.what()) << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mkmedium: error: " << oneLine(e.what()) << '\n';
    return 1;
  }
}
