// Mid-slice preview raster; see preview.hpp.
#include "poresph/geom/preview.hpp"

#include <algorithm>
#include <stdexcept>

namespace poresph::geom {
namespace {

constexpr std::uint8_t kSolid[3] = {60, 60, 60};
constexpr std::uint8_t kOpen[3] = {250, 250, 250};
constexpr std::uint8_t kClosed[3] = {220, 30, 30};
constexpr std::uint8_t kGap[3] = {255, 255, 255};
constexpr int kGapPixels = 8;

/// One slice: the plane spanned by lattice axes u (rightwards) and v (upwards) at index `at` of
/// the remaining axis w.
struct Slice {
  int u, v, w, at;
};

}  // namespace

RgbImage renderMidSlices(const SolidMask& m, const FloodFill* fill, int scale) {
  if (scale < 1) throw std::invalid_argument("preview scale: must be >= 1");
  if (fill && fill->reach.size() != m.sites()) throw std::invalid_argument("preview: flood fill of another mask");
  std::vector<Slice> slices;
  if (m.dims[2] == 1) {
    slices.push_back({0, 1, 2, 0});
  } else {
    slices.push_back({1, 2, 0, m.dims[0] / 2});  // x = mid: y rightwards, z up
    slices.push_back({0, 2, 1, m.dims[1] / 2});  // y = mid: x rightwards, z up
    slices.push_back({0, 1, 2, m.dims[2] / 2});  // z = mid: x rightwards, y up
  }
  RgbImage img;
  for (const Slice& s : slices) {
    img.width += m.dims[s.u] * scale;
    img.height = std::max(img.height, m.dims[s.v] * scale);
  }
  img.width += kGapPixels * int(slices.size() - 1);
  img.rgb.resize(std::size_t(img.width) * img.height * 3);
  for (std::size_t p = 0; p < img.rgb.size(); p += 3) std::copy(kGap, kGap + 3, img.rgb.begin() + p);

  int left = 0;
  for (const Slice& s : slices) {
    const int nu = m.dims[s.u], nv = m.dims[s.v];
    for (int b = 0; b < nv; ++b)
      for (int a = 0; a < nu; ++a) {
        int c[3];
        c[s.u] = a;
        c[s.v] = b;
        c[s.w] = s.at;
        const std::size_t idx = m.index(c[0], c[1], c[2]);
        const std::uint8_t* col = m.solid[idx] ? kSolid : (!fill || fill->open(idx)) ? kOpen : kClosed;
        for (int py = 0; py < scale; ++py) {
          const int row = (nv - 1 - b) * scale + py;  // v upwards
          for (int px = 0; px < scale; ++px) {
            const std::size_t p = (std::size_t(row) * img.width + left + a * scale + px) * 3;
            std::copy(col, col + 3, img.rgb.begin() + p);
          }
        }
      }
    left += nu * scale + kGapPixels;
  }
  return img;
}

}  // namespace poresph::geom
