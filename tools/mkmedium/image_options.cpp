// imageFileOptions and cropAndCoarsening (options.hpp): an image file's format, raw layout, crop and coarsening from
// the text mkmedium's command line and the Python module take them in.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "options.hpp"

namespace mkmedium {

namespace {

namespace fs = std::filesystem;

// Splits "a,b,c".
std::vector<std::string> splitList(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t at; (at = text.find(sep, start)) != std::string::npos; start = at + 1) parts.push_back(text.substr(start, at - start));
  parts.push_back(text.substr(start));
  return parts;
}

long parseCount(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  long v = -1;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
  }
  if (used != text.size() || text.empty() || v < 0)
    throw std::invalid_argument(option + ": '" + text + "' is not a whole number >= 0");
  return v;
}

}  // namespace

void cropAndCoarsening(const ImageFileText& text, const OptionName& name, ImageOptions& io) {
  if (!text.crop.empty()) {
    const auto parts = splitList(text.crop, ',');
    if (parts.size() != 2 && parts.size() != 3) throw std::invalid_argument(name("crop") + ": give X0:X1,Y0:Y1[,Z0:Z1]");
    std::array<std::array<long, 2>, 3> c{};
    for (std::size_t a = 0; a < 3; ++a) c[a] = {0, 1};
    for (std::size_t a = 0; a < parts.size(); ++a) {
      const auto r = splitList(parts[a], ':');
      if (r.size() != 2) throw std::invalid_argument(name("crop") + ": '" + parts[a] + "' is not START:END");
      c[a] = {parseCount(r[0], name("crop")), parseCount(r[1], name("crop"))};
    }
    io.crop = c;
    io.crop_axes = int(parts.size());
  }
  if (!text.coarsen.empty()) {
    const long f = parseCount(text.coarsen, name("coarsen"));
    if (f < 1 || f > 1024) throw std::invalid_argument(name("coarsen") + ": '" + text.coarsen + "' must be a whole number from 1 to 1024");
    io.coarsen = int(f);
  }
}

ImageOptions imageFileOptions(const std::string& path, const ImageFileText& text, const OptionName& name) {
  ImageOptions io;
  if (path.empty()) throw std::invalid_argument(name("image") + ": give the image file");
  io.path = path;
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  const bool tiff = ext == ".tif" || ext == ".tiff" || fs::is_directory(path);  // a file, a glob or a directory of slices
  io.format = !text.raw_dims.empty() ? "raw" : tiff ? "tiff" : ext == ".npy" ? "npy" : "";
  if (io.format.empty())
    throw std::invalid_argument(name("image") + ": '" + path + "' is neither .tif/.tiff (or a directory of slices), .npy nor a raw volume (give " +
                                name("raw-dims") + ")");
  if (io.format == "raw") {
    const auto parts = splitList(text.raw_dims, ',');
    if (parts.size() != 2 && parts.size() != 3) throw std::invalid_argument(name("raw-dims") + ": give X,Y or X,Y,Z voxels");
    for (std::size_t a = 0; a < parts.size(); ++a) {
      io.raw_dims[a] = parseCount(parts[a], name("raw-dims"));
      if (io.raw_dims[a] < 1) throw std::invalid_argument(name("raw-dims") + ": every axis needs at least one voxel");
    }
    const std::pair<const char*, poresph::geom::RawType> types[] = {
        {"u8", poresph::geom::RawType::U8},   {"u16", poresph::geom::RawType::U16}, {"i16", poresph::geom::RawType::I16},
        {"u32", poresph::geom::RawType::U32}, {"i32", poresph::geom::RawType::I32}, {"f32", poresph::geom::RawType::F32},
        {"f64", poresph::geom::RawType::F64}};
    bool known = false;
    for (const auto& [type_name, t] : types)
      if (text.raw_type == type_name) io.raw_type = t, known = true;
    if (!known)
      throw std::invalid_argument(name("raw-type") + ": '" + text.raw_type + "' is not one of u8, u16, i16, u32, i32, f32, f64");
    io.raw_type_name = text.raw_type;
    if (text.raw_endian != "little" && text.raw_endian != "big")
      throw std::invalid_argument(name("raw-endian") + ": must be little or big");
    io.big_endian = text.raw_endian == "big";
  }
  cropAndCoarsening(text, name, io);
  return io;
}

}  // namespace mkmedium
