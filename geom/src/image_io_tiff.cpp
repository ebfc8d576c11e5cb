// TIFF reader and writer on libtiff (www.libtiff.org; TIFF 6.0 for the tags), each file opened with
// its own message handlers (TIFFOpenExt / TIFFClientOpenExt, libtiff >= 4.5).
#include "poresph/geom/tiff_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <glob.h>
#include <tiffio.h>

#include "image_samples.hpp"
#include "poresph/geom/memory_budget.hpp"

namespace poresph::geom {

namespace {

namespace fs = std::filesystem;
using detail::fail;

// libtiff's first error message for this handle; warnings (unknown tags and the like) are dropped.
int keepFirstError(TIFF*, void* user, const char* module, const char* fmt, va_list ap) {
  auto* first = static_cast<std::string*>(user);
  if (first->empty()) {
    char buf[512];
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    *first = buf;
    (void)module;  // the module is a libtiff function name: no help to the user
  }
  return 1;  // handled: the process-wide handlers (stderr) are not called
}
int dropWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

// One open TIFF with its own handlers; `error` holds libtiff's first error message.
struct TiffHandle {
  std::string error;
  TIFF* tif = nullptr;

  TiffHandle() = default;
  TiffHandle(const TiffHandle&) = delete;
  TiffHandle& operator=(const TiffHandle&) = delete;
  ~TiffHandle() {
    if (tif) TIFFClose(tif);
  }
  TIFFOpenOptions* options() {
    TIFFOpenOptions* o = TIFFOpenOptionsAlloc();
    TIFFOpenOptionsSetErrorHandlerExtR(o, keepFirstError, &error);
    TIFFOpenOptionsSetWarningHandlerExtR(o, dropWarning, nullptr);
    return o;
  }
};

// Metres per unit of an ImageJ calibration's `unit=` (ImageJ writes micron, um, \u00B5m or the
// UTF-8 micro sign); 0 for a unit that is no length (pixel, or anything else).
double imageJUnitMetres(std::string unit) {
  for (char& c : unit) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (unit == "micron" || unit == "microns" || unit == "um" || unit == "\\u00b5m" || unit == "\xc2\xb5m" ||
      unit == "\xce\xbcm")
    return 1e-6;
  if (unit == "nm" || unit == "nanometer" || unit == "nanometre") return 1e-9;
  if (unit == "mm" || unit == "millimeter" || unit == "millimetre") return 1e-3;
  if (unit == "cm" || unit == "centimeter" || unit == "centimetre") return 1e-2;
  if (unit == "m" || unit == "meter" || unit == "metre") return 1.0;
  if (unit == "inch" || unit == "in") return 0.0254;
  return 0.0;
}

// A length for a message, e.g. "2.5e-06 m".
std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g m", v);
  return buf;
}

// The value of `key=` in an ImageJ description (one key=value a line), or "".
std::string imageJField(const std::string& description, const std::string& key) {
  std::size_t at = 0;
  while (at < description.size()) {
    const std::size_t end = std::min(description.find('\n', at), description.size());
    if (description.compare(at, key.size() + 1, key + "=") == 0) return description.substr(at + key.size() + 1, end - at - key.size() - 1);
    at = end + 1;
  }
  return "";
}

// What a page holds, enough to decode it and to compare it with the first page.
struct Page {
  std::uint32_t width = 0, height = 0;
  detail::Sample sample;
  std::optional<double> dx;
  std::optional<double> z_spacing;  // an ImageJ stack's slice spacing [m]

  bool sameLayout(const Page& o) const {
    return width == o.width && height == o.height && sample.kind == o.sample.kind && sample.bytes == o.sample.bytes;
  }
  std::string describe() const {
    const char* kind = sample.kind == 'u' ? "unsigned" : sample.kind == 'i' ? "signed" : "float";
    return std::to_string(width) + " x " + std::to_string(height) + " pixels of " + std::to_string(8 * sample.bytes) +
           "-bit " + kind;
  }
};

Page describePage(TIFF* t, const std::string& where) {
  Page p;
  std::uint16_t spp = 1, bits = 1, format = SAMPLEFORMAT_UINT;
  if (!TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &p.width) || !TIFFGetField(t, TIFFTAG_IMAGELENGTH, &p.height) ||
      p.width == 0 || p.height == 0)
    fail(where, "no image size (ImageWidth/ImageLength)");
  TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLEFORMAT, &format);
  if (spp != 1)
    fail(where, std::to_string(spp) + " samples per pixel (RGB or similar): only single-channel images are read");
  const char kind = format == SAMPLEFORMAT_UINT ? 'u' : format == SAMPLEFORMAT_INT ? 'i' : format == SAMPLEFORMAT_IEEEFP ? 'f' : '?';
  const bool ok = ((kind == 'u' || kind == 'i') && (bits == 8 || bits == 16 || bits == 32)) ||
                  (kind == 'f' && (bits == 32 || bits == 64));
  if (!ok) {
    const std::string name = format == SAMPLEFORMAT_UINT ? "unsigned integer" : format == SAMPLEFORMAT_INT ? "signed integer"
                           : format == SAMPLEFORMAT_IEEEFP ? "float" : format == SAMPLEFORMAT_VOID ? "untyped" : "complex";
    fail(where, std::to_string(bits) + "-bit " + name +
                    " samples are not read (8/16/32-bit integer and 32/64-bit float are)");
  }
  p.sample = {kind, bits / 8, false};  // libtiff hands samples over in this machine's byte order
  float xres = 0.0f, yres = 0.0f;
  std::uint16_t unit = RESUNIT_INCH;  // TIFF 6.0: no ResolutionUnit tag means inch
  if (TIFFGetField(t, TIFFTAG_XRESOLUTION, &xres) && TIFFGetField(t, TIFFTAG_YRESOLUTION, &yres)) {
    TIFFGetField(t, TIFFTAG_RESOLUTIONUNIT, &unit);
    if (unit != RESUNIT_NONE && xres > 0.0f && yres > 0.0f) {
      if (std::abs(xres - yres) > 1e-6f * xres)
        fail(where, "pixels are not square (XResolution " + std::to_string(xres) + ", YResolution " + std::to_string(yres) +
                        "): the lattice needs cubic voxels");
      // The tag is a rational libtiff passes through a float: ~7 significant digits are the file's.
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.7g", (unit == RESUNIT_CENTIMETER ? 0.01 : 0.0254) / double(xres));
      p.dx = std::stod(buf);
    }
    // ImageJ and Fiji write ResolutionUnit none with the unit (and the slice spacing) in their
    // ImageDescription: XResolution is then pixels per that unit.
    const char* text = nullptr;
    if (unit == RESUNIT_NONE && xres > 0.0f && TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &text) && text &&
        std::strncmp(text, "ImageJ=", 7) == 0) {
      const std::string description(text);
      const std::string unit_name = imageJField(description, "unit");
      if (const double metres = imageJUnitMetres(unit_name); metres > 0.0) {
        if (std::abs(xres - yres) > 1e-6f * xres)
          fail(where, "pixels are not square (XResolution " + std::to_string(xres) + ", YResolution " +
                          std::to_string(yres) + " per " + unit_name + "): the lattice needs cubic voxels");
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.7g", 1.0 / double(xres));
        p.dx = std::stod(buf) * metres;
        const std::string spacing = imageJField(description, "spacing");
        char* end = nullptr;
        const double z = spacing.empty() ? 0.0 : std::strtod(spacing.c_str(), &end);
        if (!spacing.empty() && (end == spacing.c_str() || !(z > 0.0) || !std::isfinite(z)))
          fail(where, "ImageJ spacing '" + spacing + "' is not a positive number");
        if (!spacing.empty()) p.z_spacing = z * metres;
      }
    }
  }
  return p;
}

// The current page's samples into `out` (width x height, rows top to bottom), strips or tiles.
void readPage(TIFF* t, const Page& p, std::vector<unsigned char>& out, const std::string& where, const std::string& error) {
  const std::size_t bps = std::size_t(p.sample.bytes), row = std::size_t(p.width) * bps;
  out.assign(row * p.height, 0);
  auto broken = [&](const std::string& what) {
    fail(where, error.empty() ? what : what + ": " + error);
  };
  if (TIFFIsTiled(t)) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(t, TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(t, TIFFTAG_TILELENGTH, &th);
    if (tw == 0 || th == 0) broken("no tile size");
    std::vector<unsigned char> tile(std::size_t(TIFFTileSize(t)));
    if (tile.size() < std::size_t(tw) * th * bps) broken("tile size inconsistent with its tags");
    for (std::uint32_t y0 = 0; y0 < p.height; y0 += th)
      for (std::uint32_t x0 = 0; x0 < p.width; x0 += tw) {
        const tmsize_t got = TIFFReadEncodedTile(t, TIFFComputeTile(t, x0, y0, 0, 0), tile.data(), tmsize_t(tile.size()));
        if (got < tmsize_t(tile.size())) broken("tile at (" + std::to_string(x0) + ", " + std::to_string(y0) + ") is unreadable or truncated");
        const std::size_t w = std::min<std::uint32_t>(tw, p.width - x0) * bps;
        for (std::uint32_t r = 0; r < th && y0 + r < p.height; ++r)
          std::copy_n(&tile[std::size_t(r) * tw * bps], w, &out[(y0 + r) * row + x0 * bps]);
      }
  } else {
    std::uint32_t rows_per_strip = p.height;
    TIFFGetFieldDefaulted(t, TIFFTAG_ROWSPERSTRIP, &rows_per_strip);
    rows_per_strip = std::min(std::max<std::uint32_t>(rows_per_strip, 1), p.height);
    const std::uint32_t strips = (p.height + rows_per_strip - 1) / rows_per_strip;
    if (TIFFNumberOfStrips(t) < strips) broken("fewer strips than its size needs");
    for (std::uint32_t s = 0; s < strips; ++s) {
      const std::uint32_t rows = std::min(rows_per_strip, p.height - s * rows_per_strip);
      const tmsize_t want = tmsize_t(rows * row);
      const tmsize_t got = TIFFReadEncodedStrip(t, s, &out[std::size_t(s) * rows_per_strip * row], want);
      if (got < want) broken("strip " + std::to_string(s) + " is unreadable or truncated");
    }
  }
  if (!error.empty()) broken("unreadable");
}

}  // namespace

// Digit runs compared by value (then by length, so "07" and "7" still differ), other bytes as they are.
bool naturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit((unsigned char)a[i]) && std::isdigit((unsigned char)b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit((unsigned char)a[ie])) ++ie;
      while (je < b.size() && std::isdigit((unsigned char)b[je])) ++je;
      std::size_t is = i, js = j;  // skip leading zeros to compare values
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;
      i = ie, j = je;
    } else {
      if (a[i] != b[j]) return (unsigned char)a[i] < (unsigned char)b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

namespace {

bool isTiffName(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".tif" || ext == ".tiff";
}

}  // namespace

std::vector<std::string> tiffFiles(const std::string& spec) {
  std::vector<std::string> files;
  std::error_code ec;
  if (fs::is_directory(spec, ec)) {
    for (const auto& e : fs::directory_iterator(spec, ec))
      if (isTiffName(e.path()) && e.is_regular_file(ec)) files.push_back(e.path().string());
    if (files.empty()) fail(spec, "the directory holds no .tif or .tiff file");
  } else if (spec.find_first_of("*?[") != std::string::npos && !fs::exists(spec, ec)) {
    glob_t g{};
    const int rc = glob(spec.c_str(), 0, nullptr, &g);
    for (std::size_t k = 0; rc == 0 && k < g.gl_pathc; ++k)
      if (fs::is_regular_file(g.gl_pathv[k], ec)) files.push_back(g.gl_pathv[k]);
    globfree(&g);
    if (files.empty()) fail(spec, "the pattern matches no file");
  } else {
    return {spec};
  }
  std::sort(files.begin(), files.end(), [](const std::string& a, const std::string& b) {
    return naturalLess(fs::path(a).filename().string(), fs::path(b).filename().string());
  });
  return files;
}

PoreImage readTiff(const std::string& spec, const PoreRule& rule) {
  const std::vector<std::string> files = tiffFiles(spec);
  const bool stack = files.size() > 1;
  PoreImage im;
  Page first;
  std::vector<unsigned char> samples;
  long z = 0, pages = 0;
  for (const std::string& file : files) {
    TiffHandle h;
    TIFFOpenOptions* opts = h.options();
    h.tif = TIFFOpenExt(file.c_str(), "r", opts);
    TIFFOpenOptionsFree(opts);
    if (!h.tif) fail(file, "not a readable TIFF" + (h.error.empty() ? std::string() : ": " + h.error));
    const long here = long(TIFFNumberOfDirectories(h.tif));
    if (!h.error.empty() || here < 1) fail(file, "its page chain is broken (truncated?): " + h.error);
    if (stack && here != 1)
      fail(file, "holds " + std::to_string(here) + " pages: a stack of slices needs one page a file");
    if (!TIFFSetDirectory(h.tif, 0)) fail(file, "unreadable first page: " + h.error);
    if (z == 0) {
      first = describePage(h.tif, file);
      pages = stack ? long(files.size()) : here;
      im.dim = pages > 1 ? 3 : 2;
      im.dims = {long(first.width), long(first.height), pages};
      im.dx = first.dx;
      if (pages > 1 && first.dx && first.z_spacing && std::abs(*first.z_spacing - *first.dx) > 1e-6 * *first.dx)
        fail(file, "voxels are not cubic (ImageJ slice spacing " + metres(*first.z_spacing) + ", pixel " +
                       metres(*first.dx) + "): the lattice needs cubic voxels");
      // Before the mask is allocated: the image must fit as a medium.
      refuseBeyondMemory(spec, double(first.width) * double(first.height) * double(pages));
      im.pore.assign(std::size_t(first.width) * first.height * std::size_t(pages), 0);
    }
    for (long page = 0; page < here; ++page, ++z) {
      const std::string where = stack ? file : file + " page " + std::to_string(page);
      if (page > 0 && !TIFFReadDirectory(h.tif)) fail(where, "unreadable page: " + h.error);  // pages in file order
      const Page p = describePage(h.tif, where);
      if (!p.sameLayout(first))
        fail(where, "has " + p.describe() + ", the first " + (stack ? "slice" : "page") + " " + first.describe());
      readPage(h.tif, p, samples, where, h.error);
      const std::size_t bps = std::size_t(p.sample.bytes);
      for (long y = 0; y < im.dims[1]; ++y)
        for (long x = 0; x < im.dims[0]; ++x)
          im.pore[std::size_t(x + im.dims[0] * (y + im.dims[1] * z))] = detail::isPore(
              detail::decode(&samples[(std::size_t(y) * p.width + std::size_t(x)) * bps], p.sample), p.sample, rule, where, x, y, z);
    }
  }
  detail::refuseNoPore(im, spec);
  return im;
}

namespace {

// An in-memory file for TIFFClientOpenExt, so that the writer's bytes go out atomically.
struct MemoryFile {
  std::string bytes;
  std::size_t pos = 0;
};
tmsize_t memRead(thandle_t h, void* buf, tmsize_t n) {
  auto* f = static_cast<MemoryFile*>(h);
  const std::size_t k = std::min(std::size_t(n), f->bytes.size() - std::min(f->pos, f->bytes.size()));
  std::copy_n(f->bytes.data() + f->pos, k, static_cast<char*>(buf));
  f->pos += k;
  return tmsize_t(k);
}
tmsize_t memWrite(thandle_t h, void* buf, tmsize_t n) {
  auto* f = static_cast<MemoryFile*>(h);
  if (f->pos + std::size_t(n) > f->bytes.size()) f->bytes.resize(f->pos + std::size_t(n));
  std::copy_n(static_cast<const char*>(buf), n, &f->bytes[f->pos]);
  f->pos += std::size_t(n);
  return n;
}
toff_t memSeek(thandle_t h, toff_t off, int whence) {
  auto* f = static_cast<MemoryFile*>(h);
  const std::size_t base = whence == SEEK_CUR ? f->pos : whence == SEEK_END ? f->bytes.size() : 0;
  f->pos = base + std::size_t(off);
  return toff_t(f->pos);
}
int memClose(thandle_t) { return 0; }
toff_t memSize(thandle_t h) { return toff_t(static_cast<MemoryFile*>(h)->bytes.size()); }
int memMap(thandle_t, void**, toff_t*) { return 0; }
void memUnmap(thandle_t, void*, toff_t) {}

}  // namespace

std::string poreMaskTiff(const SolidMask& mask, int dim, const std::string& description) {
  const int nx = mask.dims[0], ny = mask.dims[1], nz = dim == 2 ? 1 : mask.dims[2];
  MemoryFile file;
  TiffHandle h;
  TIFFOpenOptions* opts = h.options();
  // BigTIFF only when the samples alone could pass the classic format's 4 GB.
  const char* mode = double(mask.sites()) > 3.5e9 ? "w8" : "w";
  h.tif = TIFFClientOpenExt("pore mask", mode, &file, memRead, memWrite, memSeek, memClose, memSize, memMap, memUnmap, opts);
  TIFFOpenOptionsFree(opts);
  auto check = [&](bool ok, const char* what) {
    if (!ok || !h.error.empty()) throw std::runtime_error(std::string("TIFF export: ") + what + ": " + h.error);
  };
  check(h.tif != nullptr, "cannot start the file");
  const float per_cm = float(0.01 / mask.dx);
  std::vector<unsigned char> row(static_cast<std::size_t>(nx));
  for (int z = 0; z < nz; ++z) {
    check(TIFFSetField(h.tif, TIFFTAG_IMAGEWIDTH, std::uint32_t(nx)) && TIFFSetField(h.tif, TIFFTAG_IMAGELENGTH, std::uint32_t(ny)) &&
              TIFFSetField(h.tif, TIFFTAG_BITSPERSAMPLE, 8) && TIFFSetField(h.tif, TIFFTAG_SAMPLESPERPIXEL, 1) &&
              TIFFSetField(h.tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT) &&
              TIFFSetField(h.tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK) &&
              TIFFSetField(h.tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) &&
              TIFFSetField(h.tif, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE) &&
              TIFFSetField(h.tif, TIFFTAG_ROWSPERSTRIP, TIFFDefaultStripSize(h.tif, 0)) &&
              TIFFSetField(h.tif, TIFFTAG_XRESOLUTION, per_cm) && TIFFSetField(h.tif, TIFFTAG_YRESOLUTION, per_cm) &&
              TIFFSetField(h.tif, TIFFTAG_RESOLUTIONUNIT, RESUNIT_CENTIMETER) &&
              (nz == 1 || (TIFFSetField(h.tif, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE) &&
                           TIFFSetField(h.tif, TIFFTAG_PAGENUMBER, std::uint16_t(std::min(z, 65535)), std::uint16_t(std::min(nz, 65535))))) &&
              (z > 0 || TIFFSetField(h.tif, TIFFTAG_IMAGEDESCRIPTION, description.c_str())),
          "tags");
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) row[std::size_t(x)] = mask.solid[mask.index(x, y, z)] ? 0 : 1;
      check(TIFFWriteScanline(h.tif, row.data(), std::uint32_t(y), 0) == 1, "samples");
    }
    check(TIFFWriteDirectory(h.tif) == 1, "page");
  }
  TIFFClose(h.tif);
  h.tif = nullptr;
  check(true, "closing");
  return std::move(file.bytes);
}

}  // namespace poresph::geom
