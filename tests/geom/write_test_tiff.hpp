#pragma once
// Test helper: TIFF files written with libtiff in whatever layout a case needs (sample format,
// strips or tiles, compression, resolution tags), so that the image tests make their own inputs.
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <tiffio.h>

namespace poresph::test {

struct TiffLayout {
  int bits = 8;
  std::uint16_t format = SAMPLEFORMAT_UINT;
  int samples_per_pixel = 1;          ///< 3: RGB with the value in every channel
  bool tiled = false;
  std::uint32_t tile = 16;            ///< tile width and length (tiled)
  std::uint32_t rows_per_strip = 3;   ///< strips
  std::uint16_t compression = COMPRESSION_NONE;
  bool big_endian = false;            ///< a Motorola-order ("MM") file
  std::optional<float> x_resolution;  ///< pixels per unit; none: no resolution tags
  std::optional<float> y_resolution;  ///< default: x_resolution
  std::optional<std::uint16_t> unit = RESUNIT_CENTIMETER;  ///< nullopt: no ResolutionUnit tag
  std::optional<std::string> description;                  ///< the first page's ImageDescription
};

/// One page's samples, x fastest: v[x + w y].
using TiffPage = std::vector<double>;

namespace detail {
template <class T>
void put(std::vector<unsigned char>& out, double v) {
  const T t = T(v);
  const auto* p = reinterpret_cast<const unsigned char*>(&t);
  out.insert(out.end(), p, p + sizeof(T));
}
inline void putSample(std::vector<unsigned char>& out, double v, const TiffLayout& l) {
  if (l.format == SAMPLEFORMAT_IEEEFP) return l.bits == 32 ? put<float>(out, v) : put<double>(out, v);
  if (l.format == SAMPLEFORMAT_INT) {
    if (l.bits == 8) return put<std::int8_t>(out, v);
    if (l.bits == 16) return put<std::int16_t>(out, v);
    if (l.bits == 32) return put<std::int32_t>(out, v);
    return put<std::int64_t>(out, v);
  }
  if (l.bits == 8) return put<std::uint8_t>(out, v);
  if (l.bits == 16) return put<std::uint16_t>(out, v);
  if (l.bits == 32) return put<std::uint32_t>(out, v);
  return put<std::uint64_t>(out, v);
}
}  // namespace detail

/// Writes `pages` (each w x h) to `path`; bits below 8 (1-bit) or complex formats write zeros of
/// the right size, for the refusal tests.
inline void writeTestTiff(const std::string& path, const std::vector<TiffPage>& pages, std::uint32_t w, std::uint32_t h,
                          const TiffLayout& l = {}) {
  TIFF* t = TIFFOpen(path.c_str(), l.big_endian ? "wb" : "wl");
  if (!t) throw std::runtime_error("cannot write " + path);
  const bool plain = l.bits >= 8 && l.format != SAMPLEFORMAT_COMPLEXIEEEFP && l.format != SAMPLEFORMAT_COMPLEXINT;
  const std::size_t pixel_bytes = plain ? std::size_t(l.bits / 8 * l.samples_per_pixel) : 0;
  const std::size_t row_bytes = plain ? w * pixel_bytes : (std::size_t(w) * l.bits * l.samples_per_pixel + 7) / 8;
  for (std::size_t z = 0; z < pages.size(); ++z) {
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, w);
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, h);
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, l.bits);
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, l.samples_per_pixel);
    TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, l.format);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, l.samples_per_pixel == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(t, TIFFTAG_COMPRESSION, l.compression);
    if (l.x_resolution) {
      TIFFSetField(t, TIFFTAG_XRESOLUTION, *l.x_resolution);
      TIFFSetField(t, TIFFTAG_YRESOLUTION, l.y_resolution ? *l.y_resolution : *l.x_resolution);
      if (l.unit) TIFFSetField(t, TIFFTAG_RESOLUTIONUNIT, *l.unit);
    }
    if (pages.size() > 1) TIFFSetField(t, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
    if (z == 0 && l.description) TIFFSetField(t, TIFFTAG_IMAGEDESCRIPTION, l.description->c_str());
    // The page's bytes, rows top to bottom.
    std::vector<unsigned char> bytes;
    if (plain) {
      for (std::uint32_t k = 0; k < w * h; ++k)
        for (int c = 0; c < l.samples_per_pixel; ++c) detail::putSample(bytes, pages[z][k], l);
    } else {
      bytes.assign(row_bytes * h, 0);
    }
    if (l.tiled) {
      TIFFSetField(t, TIFFTAG_TILEWIDTH, l.tile);
      TIFFSetField(t, TIFFTAG_TILELENGTH, l.tile);
      std::vector<unsigned char> tile(std::size_t(TIFFTileSize(t)), 0);
      for (std::uint32_t y0 = 0; y0 < h; y0 += l.tile)
        for (std::uint32_t x0 = 0; x0 < w; x0 += l.tile) {
          std::fill(tile.begin(), tile.end(), 0);
          for (std::uint32_t r = 0; r < l.tile && y0 + r < h; ++r)
            for (std::uint32_t c = 0; c < l.tile && x0 + c < w; ++c)
              std::memcpy(&tile[(r * l.tile + c) * pixel_bytes], &bytes[((y0 + r) * w + x0 + c) * pixel_bytes], pixel_bytes);
          TIFFWriteEncodedTile(t, TIFFComputeTile(t, x0, y0, 0, 0), tile.data(), tmsize_t(tile.size()));
        }
    } else {
      TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, l.rows_per_strip);
      for (std::uint32_t y = 0; y < h; ++y) TIFFWriteScanline(t, &bytes[y * row_bytes], y, 0);
    }
    TIFFWriteDirectory(t);
  }
  TIFFClose(t);
}

}  // namespace poresph::test
