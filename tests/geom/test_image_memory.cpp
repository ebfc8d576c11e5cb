// geom::poreImage: samples in memory read through their strides, in any order, with the pore rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "poresph/geom/image_io.hpp"

namespace g = poresph::geom;

namespace {
constexpr long nx = 5, ny = 4, nz = 3;
double sample(long x, long y, long z) { return double((x * 7 + y * 3 + z * 5) % 4); }  // labels 0..3
}  // namespace

TEST(PoreImage, COrderFortranOrderAndAStridedViewGiveTheSameVoxels) {
  std::vector<float> c(nx * ny * nz), f(nx * ny * nz), wide(2 * nx * ny * nz);
  for (long x = 0; x < nx; ++x)
    for (long y = 0; y < ny; ++y)
      for (long z = 0; z < nz; ++z) {
        c[std::size_t((x * ny + y) * nz + z)] = float(sample(x, y, z));
        f[std::size_t(x + nx * (y + ny * z))] = float(sample(x, y, z));
        wide[std::size_t(((2 * x) * ny + y) * nz + z)] = float(sample(x, y, z));  // every other x plane
      }
  g::PoreRule rule;
  rule.value = 2.0;
  const long s = sizeof(float);
  const g::PoreImage a = g::poreImage(c.data(), {'f', 4}, {nx, ny, nz}, {s * ny * nz, s * nz, s}, rule, "c");
  const g::PoreImage b = g::poreImage(f.data(), {'f', 4}, {nx, ny, nz}, {s, s * nx, s * nx * ny}, rule, "f");
  const g::PoreImage v = g::poreImage(wide.data(), {'f', 4}, {nx, ny, nz}, {2 * s * ny * nz, s * nz, s}, rule, "v");
  ASSERT_EQ(a.dim, 3);
  EXPECT_EQ(a.dims, (std::array<long, 3>{nx, ny, nz}));
  EXPECT_EQ(a.pore, b.pore);
  EXPECT_EQ(a.pore, v.pore);
  for (long x = 0; x < nx; ++x)
    for (long y = 0; y < ny; ++y)
      for (long z = 0; z < nz; ++z)
        EXPECT_EQ(a.pore[std::size_t(x + nx * (y + ny * z))], sample(x, y, z) == 2.0) << x << y << z;
}

TEST(PoreImage, BigEndianIntegersAndThresholdsDecode) {
  // u16 big-endian 300 and 2: 300 is above the threshold 100.
  const std::vector<std::uint8_t> bytes{0x01, 0x2c, 0x00, 0x02, 0x00, 0x02, 0x01, 0x2c};
  g::PoreRule rule;
  rule.threshold = 100.0;
  rule.below = false;
  const g::PoreImage im = g::poreImage(bytes.data(), {'u', 2, true}, {2, 2}, {4, 2}, rule, "be");
  EXPECT_EQ(im.dim, 2);
  EXPECT_EQ(im.pore, (std::vector<std::uint8_t>{1, 0, 0, 1}));  // x fastest: [0,0], [1,0], [0,1], [1,1]
}

TEST(PoreImage, RefusesNaNsShapesMissingRulesAndNoPoreNamingTheArgument) {
  std::vector<double> grey(8, 0.0);
  grey[5] = std::nan("");
  g::PoreRule threshold;
  threshold.threshold = 0.5;
  auto message = [&](auto&& call) {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  // Sample 5 of a C-order 2 x 2 x 2 array is voxel (1, 0, 1).
  EXPECT_NE(message([&] { g::poreImage(grey.data(), {'f', 8}, {2, 2, 2}, {32, 16, 8}, threshold, "img"); })
                .find("img: voxel (1, 0, 1) is NaN"),
            std::string::npos);
  EXPECT_NE(message([&] { g::poreImage(grey.data(), {'f', 8}, {8}, {8}, threshold, "img"); }).find("img: the image has 1"),
            std::string::npos);
  grey[5] = 1.0;
  EXPECT_NE(message([&] { g::poreImage(grey.data(), {'f', 8}, {2, 4}, {32, 8}, g::PoreRule{}, "img"); }).find("img: a non-boolean"),
            std::string::npos);
  EXPECT_NE(message([&] { g::poreImage(grey.data(), {'f', 2}, {2, 4}, {8, 2}, threshold, "img"); }).find("not read"),
            std::string::npos);
  std::fill(grey.begin(), grey.end(), 1.0);
  EXPECT_NE(message([&] { g::poreImage(grey.data(), {'f', 8}, {2, 4}, {32, 8}, threshold, "img"); }).find("img: no voxel is pore"),
            std::string::npos);
}

// Each block of factor^dim voxels becomes one site, pore when at least half of it is pore; the
// stated voxel size scales with it; a factor that does not divide an extent is refused.
TEST(PoreImage, CoarsenTakesTheMajorityOfEachBlockTiesToPore) {
  g::PoreImage im;
  im.dim = 3;
  im.dims = {4, 2, 2};
  im.dx = 1e-5;
  im.pore.assign(16, 0);
  auto at = [&](long x, long y, long z) -> std::uint8_t& { return im.pore[std::size_t(x + 4 * (y + 2 * z))]; };
  for (long i = 0; i < 4; ++i) at(i & 1, (i >> 1) & 1, 0) = 1;  // left block: 4 of 8 pore (a tie)
  at(2, 0, 0) = at(3, 1, 1) = at(2, 1, 0) = 1;                     // right block: 3 of 8
  const g::PoreImage c = g::coarsen(im, 2);
  EXPECT_EQ(c.dims, (std::array<long, 3>{2, 1, 1}));
  EXPECT_EQ(c.pore, (std::vector<std::uint8_t>{1, 0}));
  ASSERT_TRUE(c.dx);
  EXPECT_DOUBLE_EQ(*c.dx, 2e-5);
  at(3, 0, 1) = 1;  // 4 of 8: a tie, pore
  EXPECT_EQ(g::coarsen(im, 2).pore, (std::vector<std::uint8_t>{1, 1}));
  EXPECT_EQ(g::coarsen(im, 1).pore, im.pore);
  g::PoreImage flat;  // 2-D: blocks of factor^2
  flat.dim = 2;
  flat.dims = {3, 3, 1};
  flat.pore = {1, 1, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_EQ(g::coarsen(flat, 3).pore, (std::vector<std::uint8_t>{0}));  // 4 of 9
  flat.pore[8] = 0, flat.pore[5] = 1, flat.pore[4] = 1;
  EXPECT_EQ(g::coarsen(flat, 3).pore, (std::vector<std::uint8_t>{1}));  // 5 of 9
  EXPECT_THROW(g::coarsen(im, 3), std::invalid_argument);               // 4 is not a multiple of 3
  EXPECT_THROW(g::coarsen(im, 0), std::invalid_argument);
}
