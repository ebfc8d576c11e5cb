#pragma once
// mkmedium's parsed command line (lengths already in metres) and the medium it builds.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "poresph/geom/flood_fill.hpp"
#include "poresph/geom/plate_medium.hpp"
#include "poresph/geom/sphere_pack.hpp"
#include "poresph/medium_file.hpp"

namespace mkmedium {

enum class Mode { Spheres, Plates, Inline };

/// --periodic: which faces the shapes wrap across. Lateral: every axis but the gradient axis.
enum class Periodic { None, Lateral, All };

struct Options {
  Mode mode = Mode::Plates;
  std::string output, stl, preview;
  bool stl_ascii = false, keep_closed = false, quiet = false;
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
  std::array<bool, 3> periodic_axes{false, false, false};  ///< from `periodic` and dim, set by buildColumn
};

/// What was built: the mask and everything worth reporting about it.
struct Built {
  poresph::SolidMask mask;
  nlohmann::json params;   ///< every parameter, the generator-specific results too
  std::string summary;     ///< the generator's part of the closing paragraph
  std::vector<std::string> warnings;
  std::optional<poresph::geom::PackResult> pack;  ///< --spheres: for the CSV beside the output
};

/// Builds the column of `o` (o is completed with the mode's defaults first). Throws
/// std::invalid_argument or poresph::geom::PackError on bad or unreachable settings.
Built buildColumn(Options& o);

/// Writes an 8-bit RGB PNG through a temporary file; throws std::runtime_error.
void writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);

}  // namespace mkmedium
