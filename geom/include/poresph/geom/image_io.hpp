#pragma once
/// \file image_io.hpp
/// Images in and out. In: a NumPy `.npy` array or a headerless raw volume read into the pore mask
/// of a column (mkmedium --image; TIFF: tiff_io.hpp). Out: a column's pore mask as the same
/// formats (mkmedium --export-image), 1 = pore, so that other tools can measure the same voxels.
///
/// Axis convention: array index [i, j, k] (NumPy's order) is voxel x = i, y = j, z = k, whatever
/// the memory order (C or Fortran, both read). A raw volume has x fastest, then y, then z (the
/// order of most CT software). A 2-D array is a 2-D medium (x, y).
///
/// \code
///   poresph::geom::PoreRule rule;  rule.value = 0;        // label 0 is pore
///   poresph::geom::PoreImage im = poresph::geom::readNpy("sample.npy", rule);
///   poresph::SolidMask mask = poresph::geom::columnMask(im, 1e-5, 2);  // gradient along z
/// \endcode
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "poresph/medium_file.hpp"

namespace poresph::geom {

/// Which voxels are pore: value == *value (label images), or value below / above *threshold
/// (grey images; `below` chooses). Neither set: only a boolean array is accepted (true = pore).
struct PoreRule {
  std::optional<double> value;
  std::optional<double> threshold;
  bool below = true;
};

/// A pore mask, x fastest: pore[x + nx (y + ny z)] = 1 on pore voxels.
struct PoreImage {
  int dim = 3;
  std::array<long, 3> dims{1, 1, 1};
  std::vector<std::uint8_t> pore;
  std::optional<double> dx;  ///< the voxel size the file states [m] (TIFF resolution tags), if any
};

enum class RawType { U8, U16, I16, U32, I32, F32, F64 };

/// How one sample is stored: kind 'b' (bool), 'u', 'i' (integers) or 'f' (IEEE float), its size
/// in bytes (bool 1; integers 1, 2, 4, 8; floats 4, 8) and its byte order.
struct SampleType {
  char kind = 'f';
  int bytes = 4;
  bool big_endian = false;
};

/// The pore image of samples in memory, as NumPy's buffer protocol describes them: `shape` (2 or
/// 3 axes, index [x, y, z]) and `strides` in bytes per axis (any order, C, Fortran or a view), so
/// no copy of the samples is made. Throws std::invalid_argument starting with `what` (the file or
/// argument name): a bad shape or sample type, a NaN sample, no rule for a non-boolean array.
///
/// \code
///   std::vector<float> grey(nx * ny * nz);   // C order [x][y][z]
///   poresph::geom::PoreRule rule;  rule.threshold = 0.5;  rule.below = true;
///   auto im = poresph::geom::poreImage(grey.data(), {'f', 4}, {nx, ny, nz},
///                                      {long(4 * ny * nz), long(4 * nz), 4}, rule, "grey");
/// \endcode
PoreImage poreImage(const void* samples, const SampleType& type, const std::vector<long>& shape,
                    const std::vector<long>& strides, const PoreRule& rule, const std::string& what);

/// Reads `path` (std::invalid_argument naming the file and the fault: not .npy, an unsupported
/// dtype, a size that does not match its header, no rule for a non-boolean array, a NaN sample,
/// no pore voxel, more voxels than memory_budget.hpp allows, ...). TIFF: tiff_io.hpp.
PoreImage readNpy(const std::string& path, const PoreRule& rule);
/// A headerless volume of dims (dims[2] = 1: 2-D) samples of `type`, x fastest.
PoreImage readRaw(const std::string& path, const std::array<long, 3>& dims, RawType type, bool big_endian,
                  const PoreRule& rule);

/// Keeps voxels [lo[a], hi[a]) of each axis (std::invalid_argument when outside the image or empty).
PoreImage crop(const PoreImage& image, const std::array<long, 3>& lo, const std::array<long, 3>& hi);

/// The image at `factor` times its voxel size: each block of factor^dim voxels becomes one, pore
/// when at least half of the block is pore (a tie keeps a one-voxel throat open rather than
/// closing it). A stated voxel size is multiplied by factor. std::invalid_argument when factor
/// < 1 or does not divide every extent.
///
/// \code
///   PoreImage half = coarsen(image, 2);   // 256^3 voxels of 10 um -> 128^3 of 20 um
/// \endcode
PoreImage coarsen(const PoreImage& image, int factor);

/// The column's solid mask at spacing dx with the gradient along `axis`: the image's axes are
/// permuted so that `axis` becomes the last one (mkmedium's gradient axis), the others keeping
/// their order.
SolidMask columnMask(const PoreImage& image, double dx, int axis);

/// The bytes of a .npy file of `mask`'s pore voxels: dtype u1, 1 = pore (closed pores included),
/// shape (nx, ny[, nz]) indexed [x, y, z], stored in Fortran order (x fastest, as the mask is).
std::string poreMaskNpy(const SolidMask& mask, int dim);
/// The same samples headerless (u8, x fastest, then y, then z): a raw volume of mask.dims.
std::string poreMaskRaw(const SolidMask& mask);

}  // namespace poresph::geom
