// 8-bit RGB PNG (PNG spec, ISO/IEC 15948): signature, IHDR, one zlib-compressed IDAT, IEND; zlib
// does the deflate and the chunk CRCs. Written to a temporary and renamed.
#include <zlib.h>

#include <stdexcept>
#include <string>

#include "options.hpp"
#include "poresph/output_file.hpp"

namespace mkmedium {
namespace {

void put32(std::vector<unsigned char>& v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<unsigned char>(x >> s));
}

void chunk(std::string& out, const char type[4], const std::vector<unsigned char>& data) {
  std::vector<unsigned char> head;
  put32(head, std::uint32_t(data.size()));
  out.append(reinterpret_cast<const char*>(head.data()), 4);
  uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(type), 4);
  if (!data.empty()) crc = crc32(crc, data.data(), uInt(data.size()));
  out.append(type, 4);
  out.append(reinterpret_cast<const char*>(data.data()), data.size());
  std::vector<unsigned char> tail;
  put32(tail, std::uint32_t(crc));
  out.append(reinterpret_cast<const char*>(tail.data()), 4);
}

}  // namespace

void writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  if (width < 1 || height < 1 || rgb.size() != std::size_t(width) * height * 3)
    throw std::runtime_error("preview: image size does not match its pixels");
  // Raw scanlines, each led by filter type 0 (none).
  std::vector<unsigned char> raw;
  raw.reserve(std::size_t(height) * (3 * width + 1));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb.begin() + std::size_t(y) * width * 3, rgb.begin() + std::size_t(y + 1) * width * 3);
  }
  uLongf packed_size = compressBound(uLong(raw.size()));
  std::vector<unsigned char> packed(packed_size);
  if (compress2(packed.data(), &packed_size, raw.data(), uLong(raw.size()), Z_BEST_COMPRESSION) != Z_OK)
    throw std::runtime_error("preview: zlib compression failed");
  packed.resize(packed_size);

  std::vector<unsigned char> ihdr;
  put32(ihdr, std::uint32_t(width));
  put32(ihdr, std::uint32_t(height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, adaptive filtering, no interlace

  std::string png("\x89PNG\r\n\x1a\n", 8);
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", packed);
  chunk(png, "IEND", {});
  poresph::writeFileAtomically(path, png);
}

}  // namespace mkmedium
