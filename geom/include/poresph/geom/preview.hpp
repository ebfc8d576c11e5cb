#pragma once
/// \file preview.hpp
/// A quick look at a medium: three orthogonal mid-slices side by side (3-D: the x = mid, y = mid
/// and z = mid planes; 2-D: the one plane), as an RGB raster one pixel per site times `scale`.
/// Colours: solid dark grey, open pore white, closed pore red. The gradient axis points up in the
/// two slices that contain it. Encoding to PNG is the caller's business (mkmedium uses zlib).
///
/// \code
///   poresph::geom::RgbImage img = poresph::geom::renderMidSlices(mask, &fill, 3);
///   // img.rgb holds img.width * img.height RGB triples, top row first
/// \endcode
#include <cstdint>
#include <vector>

#include "poresph/geom/flood_fill.hpp"
#include "poresph/medium_file.hpp"

namespace poresph::geom {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major, top row first, 3 bytes per pixel
};

/// `fill` may be null (then every pore site is drawn open). Throws std::invalid_argument on
/// scale < 1 or a fill that does not belong to the mask.
RgbImage renderMidSlices(const SolidMask& mask, const FloodFill* fill, int scale = 2);

}  // namespace poresph::geom
