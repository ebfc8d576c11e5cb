#pragma once
// mkmedium's parsed command line (lengths already in metres) and the medium it builds.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "poresph/geom/flood_fill.hpp"
#include "poresph/geom/image_io.hpp"
#include "poresph/geom/plate_medium.hpp"
#include "poresph/geom/sphere_pack.hpp"
#include "poresph/medium_file.hpp"

namespace mkmedium {

enum class Mode { Spheres, Plates, Inline, Image };

/// --image: the file, how to read it and which voxels are pore.
struct ImageOptions {
  std::string path;
  std::string format;                      ///< "npy" or "raw"
  std::array<long, 3> raw_dims{0, 0, 1};   ///< raw only
  poresph::geom::RawType raw_type = poresph::geom::RawType::U8;
  std::string raw_type_name = "u8";
  bool big_endian = false;
  poresph::geom::PoreRule rule;
  int axis = -1;                           ///< gradient axis of the image; -1: its last axis
  std::optional<std::array<std::array<long, 2>, 3>> crop;
  int crop_axes = 0;                       ///< ranges given in --crop (must match the image's dimension)
  int coarsen = 1;                         ///< --coarsen: voxels per site along each axis
};

/// The text of an image file's options, as mkmedium's --raw-dims, --raw-type, --raw-endian,
/// --crop and --coarsen take them ("" where not given).
struct ImageFileText {
  std::string raw_dims, raw_type = "u8", raw_endian = "little", crop, coarsen;
};

/// Spells an option in messages: "--crop" on mkmedium's command line, "crop" in Python.
using OptionName = std::function<std::string(const std::string& option)>;

/// The ImageOptions of the file `path`: its format from the name (.tif/.tiff, a directory or glob
/// of 2-D slices, .npy) or raw when raw_dims is given, and the raw layout, crop and coarsening
/// from `text`; the pore rule and the axis are the caller's. Throws std::invalid_argument whose
/// message starts with name(option).
ImageOptions imageFileOptions(const std::string& path, const ImageFileText& text, const OptionName& name);
/// The crop and coarsening of `text` into io: what any image takes, a file's or an array's.
void cropAndCoarsening(const ImageFileText& text, const OptionName& name, ImageOptions& io);

/// --periodic: which faces the shapes wrap across. Lateral: every axis but the gradient axis.
enum class Periodic { None, Lateral, All };

struct Options {
  Mode mode = Mode::Plates;
  std::string output, stl, preview, export_image;
  bool stl_ascii = false, keep_closed = false, quiet = false;
  bool subvoxel = false;                 ///< --subvoxel on: cut cells (inline, spheres, plates)
  std::uint64_t seed = 1;
  int dim = 2;                           ///< inline only (--dim); the other modes are 3-D
  double dx = 0.0;                       ///< 0 until defaulted by the mode
  std::vector<double> size;              ///< empty until defaulted by the mode
  std::optional<double> porosity;        ///< target (plates, spheres) or the inline array's continuum porosity
  double h_factor = 1.0;                 ///< connectivity of the flood fill: pairs with 0 < r < 2 h_factor dx
  poresph::geom::PlateSettings plates;   ///< the plate options (size, dx, porosity, seed copied in)
  poresph::geom::PackSettings pack;      ///< the sphere options (box, porosity, seed copied in)
  bool auto_sphere_count = true;         ///< no --sphere-count: at least spheresNeeded() spheres
  std::optional<double> radius;          ///< inline
  double pitch = 3e-3;                   ///< inline
  Periodic periodic = Periodic::None;
  ImageOptions image;                    ///< --image
  std::array<bool, 3> periodic_axes{false, false, false};  ///< from `periodic` and dim, set by buildColumn
};

/// What was built: the mask and everything worth reporting about it.
struct Built {
  poresph::SolidMask mask;
  nlohmann::json params;   ///< every parameter, the generator-specific results too
  std::string summary;     ///< the generator's part of the closing paragraph
  std::vector<std::string> warnings;
  std::optional<poresph::geom::PackResult> pack;  ///< --spheres: for the CSV beside the output
  std::vector<poresph::geom::Sphere> bodies;      ///< --inline, --spheres: the bodies, lattice coordinates
  std::vector<poresph::geom::Cuboid> plates;      ///< --plates: every plate drawn, lattice coordinates
};

/// Builds the column of `o` (o is completed with the mode's defaults first). Mode::Image reads
/// o.image.path unless `image` is given (the Python module's arrays). Throws
/// std::invalid_argument or poresph::geom::PackError on bad or unreachable settings.
Built buildColumn(Options& o, std::optional<poresph::geom::PoreImage> image = std::nullopt);

/// The column's medium: flood fill (closed pores removed unless o.keep_closed), particles with
/// three boundary layers, provenance (`generator`, version, b.params, o.seed).
struct ColumnMedium {
  poresph::Medium medium;
  poresph::geom::FloodFill fill;
  /// --subvoxel on: every cell holding fluid (geom::cutCellMask); empty otherwise.
  poresph::SolidMask cut_sites;
  /// The sites the medium was emitted from: the cut cells, or the column's own mask.
  const poresph::SolidMask& sites(const Built& b) const { return cut_sites.dims[0] > 0 ? cut_sites : b.mask; }
};
/// Throws std::invalid_argument when the column has no pore space, or none open and closed
/// pores are not kept. A column whose pore space does not span is returned (fill.spans false).
///
/// \code
///   mkmedium::Built b = mkmedium::buildColumn(o);
///   mkmedium::ColumnMedium c = mkmedium::makeColumnMedium(o, b, "mkmedium");
///   poresph::writeMedium(o.output, c.medium);
/// \endcode
ColumnMedium makeColumnMedium(const Options& o, const Built& b, const std::string& generator);

/// Writes an 8-bit RGB PNG through a temporary file; throws std::runtime_error.
void writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);

}  // namespace mkmedium
