#pragma once
// Internal to the image readers (image_io.cpp, image_io_tiff.cpp): one sample's bytes as a number
// and the pore rule applied to it, so that every format decides "pore" the same way.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "poresph/geom/image_io.hpp"

namespace poresph::geom::detail {

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument(path + ": " + what);
}

struct Sample {
  char kind = 'f';  // b (bool), u, i, f
  int bytes = 4;
  bool big_endian = false;
};

/// One sample as a double, from its bytes in the file's byte order.
inline double decode(const unsigned char* p, const Sample& s) {
  unsigned char b[8];
  for (int k = 0; k < s.bytes; ++k) b[k] = p[s.big_endian ? s.bytes - 1 - k : k];  // this machine is little-endian
  switch (s.kind) {
    case 'b': return b[0] != 0;
    case 'u':
      if (s.bytes == 1) return b[0];
      if (s.bytes == 2) { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      if (s.bytes == 4) { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      { std::uint64_t v; std::memcpy(&v, b, 8); return double(v); }
    case 'i':
      if (s.bytes == 1) return std::int8_t(b[0]);
      if (s.bytes == 2) { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      if (s.bytes == 4) { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      { std::int64_t v; std::memcpy(&v, b, 8); return double(v); }
    default:
      if (s.bytes == 4) { float v; std::memcpy(&v, b, 4); return v; }
      { double v; std::memcpy(&v, b, 8); return v; }
  }
}

/// Whether sample v of voxel (x, y, z) is pore under `r`. A NaN is refused (neither pore nor solid
/// is a safe guess), as is a non-boolean image without a rule.
inline bool isPore(double v, const Sample& s, const PoreRule& r, const std::string& path, long x, long y, long z) {
  if (std::isnan(v))
    fail(path, "voxel (" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) +
                   ") is NaN: mark unknown voxels with a number before reading");
  if (r.value) return v == *r.value;
  if (r.threshold) return r.below ? v < *r.threshold : v > *r.threshold;
  if (s.kind != 'b') fail(path, "a non-boolean image needs --pore-value or --threshold to say which voxels are pore");
  return v != 0.0;
}

/// Refuses an image in which no voxel is pore: the rule or the file is wrong, and no medium follows.
inline void refuseNoPore(const PoreImage& im, const std::string& path) {
  for (std::uint8_t p : im.pore)
    if (p) return;
  fail(path, "no voxel is pore under the given rule (check --pore-value or --threshold and --pore-below/--pore-above)");
}

}  // namespace poresph::geom::detail
