// readTiff and poreMaskTiff: every sample format and layout read to the voxels written, slice stacks
// in natural order, the voxel size from the resolution tags, the pore mask written and read back,
// and every malformed file refused with one message naming it, libtiff itself silent.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

#include "poresph/geom/tiff_io.hpp"
#include "poresph/geom/memory_budget.hpp"
#include "poresph/geom/plate_medium.hpp"
#include "write_test_tiff.hpp"

namespace fs = std::filesystem;
namespace g = poresph::geom;
using poresph::test::TiffLayout;
using poresph::test::TiffPage;
using poresph::test::writeTestTiff;

namespace {

std::string tmp(const std::string& name) {
  const fs::path dir = fs::path(PORESPH_TEST_TMPDIR) / ("tiff_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

// A label volume with something distinct in every voxel's position: label(x, y, z) in 0..6.
double label(int x, int y, int z) { return (x + 2 * y + 3 * z) % 7; }

std::vector<TiffPage> pages(int w, int h, int d, double (*f)(int, int, int), double scale = 1.0, double shift = 0.0) {
  std::vector<TiffPage> out(std::size_t(d), TiffPage(std::size_t(w * h)));
  for (int z = 0; z < d; ++z)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) out[std::size_t(z)][std::size_t(x + w * y)] = scale * f(x, y, z) + shift;
  return out;
}

// The pore mask `rule` gives on label(): pore where label == 3.
void expectLabelThree(const g::PoreImage& im, int w, int h, int d) {
  ASSERT_EQ(im.dims, (std::array<long, 3>{w, h, d}));
  ASSERT_EQ(im.dim, d > 1 ? 3 : 2);
  for (int z = 0; z < d; ++z)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        ASSERT_EQ(im.pore[std::size_t(x + w * (y + h * z))], label(x, y, z) == 3) << x << " " << y << " " << z;
}

g::PoreRule value(double v) {
  g::PoreRule r;
  r.value = v;
  return r;
}

}  // namespace

TEST(TiffIo, EverySampleFormatAndLayoutReadsToTheVoxelsWritten) {
  const int w = 37, h = 21, d = 5;  // not multiples of the tile or strip size
  struct Case {
    std::string name;
    TiffLayout layout;
    double scale, shift;  // sample = scale * label + shift; label 3 is pore
    g::PoreRule rule;
  };
  auto thresholdBetween = [](double lo, double hi, bool below) {
    g::PoreRule r;
    r.threshold = 0.5 * (lo + hi);
    r.below = below;
    return r;
  };
  TiffLayout u8, i16_tiles, u16_deflate, f32, f64_tiles, u32, i8, u16_big, f32_big;
  i16_tiles.bits = 16, i16_tiles.format = SAMPLEFORMAT_INT, i16_tiles.tiled = true;
  u16_deflate.bits = 16, u16_deflate.compression = COMPRESSION_ADOBE_DEFLATE, u16_deflate.rows_per_strip = 8;
  f32.bits = 32, f32.format = SAMPLEFORMAT_IEEEFP;
  f64_tiles.bits = 64, f64_tiles.format = SAMPLEFORMAT_IEEEFP, f64_tiles.tiled = true, f64_tiles.compression = COMPRESSION_LZW;
  u32.bits = 32;
  i8.format = SAMPLEFORMAT_INT;
  u16_big.bits = 16, u16_big.big_endian = true;
  f32_big.bits = 32, f32_big.format = SAMPLEFORMAT_IEEEFP, f32_big.big_endian = true, f32_big.tiled = true;
  const std::vector<Case> cases = {
      {"u8.tif", u8, 1, 0, value(3)},
      {"i16_tiles.tif", i16_tiles, -1000, 0, value(-3000)},
      {"u16_deflate.tif", u16_deflate, 10000, 7, value(30007)},
      {"f32.tif", f32, 0.25, -0.5, value(0.25)},
      {"f64_tiles_lzw.tif", f64_tiles, 1.5, 0, value(4.5)},
      {"u32.tif", u32, 1e9, 0, value(3e9)},
      {"i8.tif", i8, -20, 0, value(-60)},
      {"u16_big_endian.tif", u16_big, 300, 1, value(901)},
      {"f32_big_endian_tiles.tif", f32_big, -0.125, 0, value(-0.375)},
  };
  for (const Case& c : cases) {
    const std::string path = tmp(c.name);
    writeTestTiff(path, pages(w, h, d, label, c.scale, c.shift), w, h, c.layout);
    testing::internal::CaptureStderr();
    const g::PoreImage im = g::readTiff(path, c.rule);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << c.name;
    expectLabelThree(im, w, h, d);
    EXPECT_FALSE(im.dx) << c.name << ": no resolution tags, no voxel size";
  }
  // A threshold on a grey image: values below it are pore.
  const std::string grey = tmp("grey.tif");
  writeTestTiff(grey, pages(w, h, d, [](int x, int y, int z) { return label(x, y, z) == 3 ? 10.0 : 200.0 + x; }), w, h);
  expectLabelThree(g::readTiff(grey, thresholdBetween(10, 200, true)), w, h, d);
  const g::PoreImage above = g::readTiff(grey, thresholdBetween(10, 200, false));
  EXPECT_EQ(above.pore[0], label(0, 0, 0) != 3);
  // One page is a 2-D image.
  const std::string flat = tmp("flat.tif");
  writeTestTiff(flat, pages(w, h, 1, label), w, h);
  expectLabelThree(g::readTiff(flat, value(3)), w, h, 1);
}

TEST(TiffIo, VoxelSizeComesFromTheResolutionTags) {
  struct Case {
    std::optional<float> res;
    std::optional<std::uint16_t> unit;
    std::optional<double> dx;
  };
  const std::vector<Case> cases = {
      {50.0f, RESUNIT_CENTIMETER, 2e-4},   // 50 pixels a cm: 0.2 mm
      {254.0f, RESUNIT_INCH, 1e-4},        // 254 dpi: 0.1 mm
      {254.0f, std::nullopt, 1e-4},        // no unit tag: inch (TIFF 6.0)
      {1e5f / 1.7f, RESUNIT_CENTIMETER, 1.7e-7},  // not a round rational: 7 digits survive libtiff's float
      {50.0f, RESUNIT_NONE, std::nullopt}, // no unit: no voxel size
      {std::nullopt, RESUNIT_CENTIMETER, std::nullopt},
  };
  for (const Case& c : cases) {
    TiffLayout l;
    l.x_resolution = c.res;
    l.unit = c.unit;
    const std::string path = tmp("res.tif");
    writeTestTiff(path, pages(8, 8, 2, label), 8, 8, l);
    const g::PoreImage im = g::readTiff(path, value(3));
    ASSERT_EQ(bool(im.dx), bool(c.dx)) << (c.res ? *c.res : -1.0f);
    if (c.dx) EXPECT_NEAR(*im.dx, *c.dx, 1e-12 * *c.dx) << *c.res;
  }
}

TEST(TiffIo, ImageJCalibrationGivesTheVoxelSize) {
  // ImageJ and Fiji write ResolutionUnit none, XResolution in pixels per their unit, and the unit
  // and slice spacing in the ImageDescription.
  struct Case {
    float res;
    std::string description;
    std::optional<double> dx;
  };
  const std::vector<Case> cases = {
      {0.4f, "ImageJ=1.54f\nimages=2\nslices=2\nunit=micron\nspacing=2.5\nloop=false\n", 2.5e-6},
      {0.4f, "ImageJ=1.54f\nunit=\\u00B5m\nspacing=2.5\n", 2.5e-6},   // the micro sign as ImageJ escapes it
      {0.4f, "ImageJ=1.54f\nunit=\xc2\xb5m\n", 2.5e-6},                // and in UTF-8, no spacing
      {5.0f, "ImageJ=1.54f\nunit=mm\nspacing=0.2\n", 2e-4},
      {0.4f, "ImageJ=1.54f\nunit=pixel\n", std::nullopt},              // no length: no voxel size
      {0.4f, "made by a scanner\nunit=micron\n", std::nullopt},       // not ImageJ's
  };
  for (const Case& c : cases) {
    TiffLayout l;
    l.x_resolution = c.res;
    l.unit = RESUNIT_NONE;
    l.description = c.description;
    const std::string path = tmp("imagej.tif");
    writeTestTiff(path, pages(8, 8, 2, label), 8, 8, l);
    const g::PoreImage im = g::readTiff(path, value(3));
    ASSERT_EQ(bool(im.dx), bool(c.dx)) << c.description;
    if (c.dx) EXPECT_NEAR(*im.dx, *c.dx, 1e-9 * *c.dx) << c.description;
  }
  for (const auto& [description, fault] :
       {std::pair<std::string, std::string>{"ImageJ=1.54f\nunit=micron\nspacing=5\n", "voxels are not cubic"},
        {"ImageJ=1.54f\nunit=micron\nspacing=abc\n", "spacing 'abc' is not a positive number"}}) {
    TiffLayout l;
    l.x_resolution = 0.4f;
    l.unit = RESUNIT_NONE;
    l.description = description;
    const std::string path = tmp("imagej_bad.tif");
    writeTestTiff(path, pages(8, 8, 2, label), 8, 8, l);
    try {
      g::readTiff(path, value(3));
      ADD_FAILURE() << description << " was read";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(fault), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(TiffIo, SliceStacksAreReadInNaturalNameOrder) {
  EXPECT_TRUE(g::naturalLess("s2.tif", "s10.tif"));
  EXPECT_FALSE(g::naturalLess("s10.tif", "s2.tif"));
  EXPECT_TRUE(g::naturalLess("s007.tif", "s8.tif"));
  EXPECT_TRUE(g::naturalLess("a.tif", "b.tif"));
  EXPECT_TRUE(g::naturalLess("s7.tif", "s07.tif"));  // same value: the shorter first, never equal
  const int w = 9, h = 6, d = 12;
  const std::string dir = tmp("stack");
  fs::create_directories(dir);
  const auto all = pages(w, h, d, label);
  TiffLayout l;
  l.x_resolution = 100.0f;  // 0.1 mm
  for (int z = 0; z < d; ++z) writeTestTiff(dir + "/slice" + std::to_string(z + 1) + ".tif", {all[std::size_t(z)]}, w, h, l);
  std::ofstream(dir + "/notes.txt") << "not a slice";
  const auto files = g::tiffFiles(dir);
  ASSERT_EQ(files.size(), std::size_t(d));
  EXPECT_EQ(fs::path(files[1]).filename(), "slice2.tif");
  EXPECT_EQ(fs::path(files[9]).filename(), "slice10.tif");
  for (const std::string& spec : {dir, dir + "/slice*.tif"}) {
    const g::PoreImage im = g::readTiff(spec, value(3));
    expectLabelThree(im, w, h, d);
    ASSERT_TRUE(im.dx);
    EXPECT_NEAR(*im.dx, 1e-4, 1e-16);
  }
}

TEST(TiffIo, PoreMaskWrittenReadsBackAsTheSameMaskAndSpacing) {
  g::PlateSettings s;
  s.size = {3e-3, 2.4e-3, 4e-3};
  s.dx = 0.2e-3;
  s.seed = 9;
  const poresph::SolidMask mask = g::makePlateMedium(s).mask;
  for (double dx : {0.2e-3, 1.7e-6}) {
    poresph::SolidMask m = mask;
    m.dx = dx;
    const std::string path = tmp("mask.tif");
    {
      std::ofstream f(path, std::ios::binary);
      f << g::poreMaskTiff(m, 3, "{\"tool\": \"test\"}");
    }
    const g::PoreImage im = g::readTiff(path, value(1));
    ASSERT_EQ(im.dims, (std::array<long, 3>{m.dims[0], m.dims[1], m.dims[2]}));
    for (std::size_t i = 0; i < m.solid.size(); ++i) ASSERT_EQ(im.pore[i], !m.solid[i]) << i;
    ASSERT_TRUE(im.dx);
    EXPECT_NEAR(*im.dx, dx, 1e-12 * dx);
    // The description is stored as given (the first page's ImageDescription).
    TIFF* t = TIFFOpen(path.c_str(), "r");
    char* text = nullptr;
    ASSERT_TRUE(TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &text));
    EXPECT_STREQ(text, "{\"tool\": \"test\"}");
    EXPECT_EQ(TIFFNumberOfDirectories(t), m.dims[2]);
    TIFFClose(t);
  }
  // 2-D: one page.
  poresph::SolidMask flat = g::makeLattice(2, {2e-3, 3e-3, 0}, 1e-4);
  flat.solid[flat.index(3, 4, 0)] = 1;
  const std::string path = tmp("flat_mask.tif");
  std::ofstream(path, std::ios::binary) << g::poreMaskTiff(flat, 2, "{}");
  const g::PoreImage im = g::readTiff(path, value(1));
  EXPECT_EQ(im.dim, 2);
  EXPECT_EQ(im.pore[std::size_t(3 + 20 * 4)], 0);
  EXPECT_EQ(std::count(im.pore.begin(), im.pore.end(), 1), 20 * 30 - 1);
}

// Each bad file: std::invalid_argument naming the file and the fault, nothing from libtiff on stderr.
TEST(TiffIo, MalformedFilesAreRefusedWithOneMessageAndLibtiffStaysSilent) {
  const int w = 16, h = 12, d = 4;
  const auto good = pages(w, h, d, label);
  std::vector<std::pair<std::string, std::string>> cases;  // path, expected words
  auto add = [&](const std::string& name, const TiffLayout& l, const std::string& expect, std::vector<TiffPage> p = {}) {
    const std::string path = tmp(name);
    writeTestTiff(path, p.empty() ? good : p, w, h, l);
    cases.emplace_back(path, expect);
  };
  TiffLayout rgb, bilevel, complex, i64, aniso, nan_f32;
  rgb.samples_per_pixel = 3;
  add("rgb.tif", rgb, "3 samples per pixel");
  bilevel.bits = 1;
  add("bilevel.tif", bilevel, "1-bit unsigned integer samples are not read");
  complex.bits = 64, complex.format = SAMPLEFORMAT_COMPLEXIEEEFP;
  add("complex.tif", complex, "complex samples are not read");
  i64.bits = 64, i64.format = SAMPLEFORMAT_INT;
  add("i64.tif", i64, "64-bit signed integer samples are not read");
  aniso.x_resolution = 100.0f, aniso.y_resolution = 50.0f;
  add("aniso.tif", aniso, "not square");
  nan_f32.bits = 32, nan_f32.format = SAMPLEFORMAT_IEEEFP;
  auto with_nan = good;
  with_nan[2][5 + w * 7] = std::numeric_limits<double>::quiet_NaN();
  add("nan.tif", nan_f32, "voxel (5, 7, 2) is NaN", with_nan);
  add("no_pore.tif", {}, "no voxel is pore", pages(w, h, d, [](int, int, int) { return 1.0; }));
  {
    // Truncated: the strip data cut short, and the file cut inside its last directory.
    const std::string whole = tmp("whole.tif");
    writeTestTiff(whole, good, w, h);
    std::ifstream in(whole, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (std::size_t keep : {std::size_t(300), bytes.size() - 40}) {
      const std::string cut = tmp("truncated_" + std::to_string(keep) + ".tif");
      std::ofstream(cut, std::ios::binary) << bytes.substr(0, keep);
      cases.emplace_back(cut, "");
    }
    const std::string junk = tmp("junk.tif");
    std::ofstream(junk, std::ios::binary) << "II*\0garbage";
    cases.emplace_back(junk, "not a readable TIFF");
  }
  {
    // A multi-page file whose pages disagree in sample format.
    const std::string mixed = tmp("mixed.tif");
    TIFF* t = TIFFOpen(mixed.c_str(), "w");
    for (int bits : {8, 16}) {
      TIFFSetField(t, TIFFTAG_IMAGEWIDTH, 4);
      TIFFSetField(t, TIFFTAG_IMAGELENGTH, 2);
      TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, bits);
      TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
      TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
      const std::vector<unsigned char> row(8, 3);
      for (int y = 0; y < 2; ++y) TIFFWriteScanline(t, const_cast<unsigned char*>(row.data()), std::uint32_t(y), 0);
      TIFFWriteDirectory(t);
    }
    TIFFClose(t);
    cases.emplace_back(mixed, "page 1: has 4 x 2 pixels of 16-bit unsigned, the first page 4 x 2 pixels of 8-bit unsigned");
  }
  for (const auto& [path, expect] : cases) {
    testing::internal::CaptureStderr();
    try {
      g::readTiff(path, value(3));
      ADD_FAILURE() << path << " was read";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path, 0), 0u) << what;
      EXPECT_NE(what.find(expect), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << path;
  }
}

TEST(TiffIo, SlicesThatDisagreeAreRefusedNamingTheSlice) {
  const std::string dir = tmp("bad_stack");
  fs::create_directories(dir);
  writeTestTiff(dir + "/a1.tif", pages(8, 6, 1, label), 8, 6);
  writeTestTiff(dir + "/a2.tif", pages(8, 5, 1, label), 8, 5);
  try {
    g::readTiff(dir, value(3));
    ADD_FAILURE() << "read";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/a2.tif: has 8 x 5 pixels of 8-bit unsigned, the first slice 8 x 6 pixels of 8-bit unsigned");
  }
  TiffLayout wide;
  wide.bits = 16;
  writeTestTiff(dir + "/a2.tif", pages(8, 6, 1, label), 8, 6, wide);
  EXPECT_THROW(g::readTiff(dir, value(3)), std::invalid_argument);
  writeTestTiff(dir + "/a2.tif", pages(8, 6, 2, label), 8, 6);
  EXPECT_THROW(g::readTiff(dir, value(3)), std::invalid_argument);  // a slice of two pages
  EXPECT_THROW(g::tiffFiles(tmp("empty_dir_missing") + "/*.tif"), std::invalid_argument);
}

// 2 x 10^10 voxels: four pages written 10^5 x 1 and their ImageLength patched to 5 x 10^4 (no
// sample data behind them), refused from the tags with the memory it would need, before the mask
// is allocated.
TEST(TiffIo, HugeImageIsRefusedBeforeAllocationWithTheMemoryEstimate) {
  if (g::availableMemoryBytes() <= 0.0) GTEST_SKIP() << "no /proc/meminfo";
  const std::string path = tmp("huge.tif");
  TiffLayout one_strip;
  one_strip.rows_per_strip = 0xffffffffu;  // the whole page in one strip, whatever its length
  writeTestTiff(path, std::vector<TiffPage>(4, TiffPage(100000, 3.0)), 100000, 1, one_strip);
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  auto read = [&](std::streamoff at, int bytes) {
    std::uint32_t v = 0;
    f.seekg(at);
    f.read(reinterpret_cast<char*>(&v), bytes);
    return v;
  };
  int patched = 0;
  for (std::uint32_t ifd = read(4, 4); ifd != 0; ifd = read(ifd + 2 + 12 * read(ifd, 2), 4))
    for (std::uint32_t e = 0, n = read(ifd, 2); e < n; ++e) {
      const std::streamoff entry = ifd + 2 + 12 * e;
      if (read(entry, 2) == TIFFTAG_IMAGELENGTH && read(entry + 2, 2) == TIFF_SHORT) {
        const std::uint16_t length = 50000;
        f.seekp(entry + 8);
        f.write(reinterpret_cast<const char*>(&length), 2);
        ++patched;
      }
    }
  f.close();
  ASSERT_EQ(patched, 4);
  testing::internal::CaptureStderr();
  try {
    g::readTiff(path, value(3));
    ADD_FAILURE() << "read";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ": 2e+10 voxels need at least 480 GB to become a medium"), std::string::npos) << what;
    EXPECT_NE(what.find("GB free"), std::string::npos) << what;
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}
