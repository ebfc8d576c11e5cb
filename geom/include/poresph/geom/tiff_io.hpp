#pragma once
/// \file tiff_io.hpp
/// TIFF images in and out (libtiff), in image_io.hpp's conventions: a page (or a slice file) is a
/// z slice, its columns x and its rows y, so voxel (x, y, z) is pixel (x, y) of page z.
///
/// In: one multi-page file, or a stack of 2-D slices given as a directory (every *.tif / *.tiff in
/// it) or a glob pattern, in natural name order (slice2 before slice10). Single-channel 8/16/32-bit
/// integer (signed or unsigned by SampleFormat) and 32/64-bit float samples, in strips or tiles,
/// any compression libtiff decodes. A single page is a 2-D image. The voxel size comes from
/// XResolution/YResolution and ResolutionUnit (inch or centimetre; no unit tag means inch, as the
/// TIFF standard says); ResolutionUnit "none" or no resolution tags: PoreImage::dx stays empty.
/// Out: the pore mask as a multi-page 8-bit TIFF (1 = pore, deflate), resolution in centimetres.
///
/// libtiff's messages never reach stderr: each file is opened with its own error and warning
/// handlers (TIFFOpenExt), errors become the std::invalid_argument, warnings are dropped; no
/// process-wide handler is changed.
///
/// \code
///   poresph::geom::PoreRule rule;  rule.value = 255;            // label 255 is pore
///   poresph::geom::PoreImage im = poresph::geom::readTiff("scan/*.tif", rule);
///   double dx = im.dx ? *im.dx : 5e-6;                            // the tags, when they say it
///   std::string bytes = poresph::geom::poreMaskTiff(mask, 3, "{\"tool\": \"mkmedium\"}");
/// \endcode
#include <string>
#include <vector>

#include "poresph/geom/image_io.hpp"

namespace poresph::geom {

/// The files `spec` names: a directory's *.tif / *.tiff files, the files a glob pattern (* ? [)
/// matches, or `spec` itself; sorted by name with runs of digits compared as numbers.
/// std::invalid_argument when a directory or pattern names no file.
std::vector<std::string> tiffFiles(const std::string& spec);

/// Natural name order: true when `a` sorts before `b` (digit runs by value, the rest bytewise).
bool naturalLess(const std::string& a, const std::string& b);

/// Reads `spec` (see tiffFiles): one file is read page by page, several files must hold one page
/// each. Every page must agree with the first in size and sample format. std::invalid_argument
/// "<file>: <fault>" on a file libtiff cannot read (truncated, bad compression, ...), an
/// unsupported sample format (RGB, 1-bit, complex, ...), a disagreeing page or slice, non-square
/// pixels, a NaN, no pore voxel, or more voxels than memory_budget.hpp allows (before allocating).
PoreImage readTiff(const std::string& spec, const PoreRule& rule);

/// The bytes of a multi-page TIFF of `mask`'s pore voxels: one 8-bit page per z (one page for
/// dim 2), width dims[0], height dims[1], 1 = pore (closed pores included), resolution 1 / dx per
/// centimetre, `description` as the first page's ImageDescription. std::runtime_error on a libtiff
/// failure.
std::string poreMaskTiff(const SolidMask& mask, int dim, const std::string& description);

}  // namespace poresph::geom
