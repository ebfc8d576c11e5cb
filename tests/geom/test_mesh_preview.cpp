// STL export: a closed, consistently outward-wound surface enclosing the voxel solid; the
// preview raster: layout and colours.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "poresph/geom/mesh_export.hpp"
#include "poresph/geom/preview.hpp"
#include "poresph/geom/voxelise.hpp"

namespace g = poresph::geom;

namespace {
using P = std::array<float, 3>;
using Tri = std::array<P, 3>;

std::vector<Tri> readBinaryStl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char header[80];
  in.read(header, 80);
  std::uint32_t n = 0;
  in.read(reinterpret_cast<char*>(&n), 4);
  std::vector<Tri> tris(n);
  for (auto& t : tris) {
    float rec[12];
    std::uint16_t attr;
    in.read(reinterpret_cast<char*>(rec), sizeof rec);
    in.read(reinterpret_cast<char*>(&attr), 2);
    for (int v = 0; v < 3; ++v) t[v] = {rec[3 + 3 * v], rec[4 + 3 * v], rec[5 + 3 * v]};
  }
  EXPECT_TRUE(bool(in));
  return tris;
}

std::string tmp(const char* name) {
  std::filesystem::create_directories(PORESPH_TEST_TMPDIR);
  return std::string(PORESPH_TEST_TMPDIR) + "/" + name;
}
}  // namespace

TEST(Stl, SurfaceIsClosedOutwardAndEnclosesTheVoxelSolid) {
  poresph::SolidMask m = g::makeLattice(3, {3e-3, 3e-3, 3e-3}, 0.1e-3);
  g::addSphere(m, 3, {{1.4e-3, 1.5e-3, 1.6e-3}, 0.8e-3});
  g::addSphere(m, 3, {{0.2e-3, 2.8e-3, 0.1e-3}, 0.6e-3});  // cut by three column faces
  const std::string path = tmp("geom_solid.stl");
  const std::size_t n = g::writeSolidStl(path, m);
  const auto tris = readBinaryStl(path);
  ASSERT_EQ(tris.size(), n);
  ASSERT_GT(n, 100u);
  // Closed and consistently wound: every directed edge appears once, its reverse once.
  std::map<std::pair<P, P>, int> edges;
  double volume = 0.0;  // divergence theorem, mm^3: positive when the normals point outwards
  for (const Tri& t : tris) {
    for (int e = 0; e < 3; ++e) ++edges[{t[e], t[(e + 1) % 3]}];
    const double a[3] = {t[0][0], t[0][1], t[0][2]}, b[3] = {t[1][0], t[1][1], t[1][2]},
                 c[3] = {t[2][0], t[2][1], t[2][2]};
    volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
               a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
  }
  for (const auto& [edge, count] : edges) {
    ASSERT_EQ(count, 1);
    ASSERT_EQ(edges.count({edge.second, edge.first}), 1u);
  }
  const double voxels = g::solidCount(m) * 1e-3;  // (0.1 mm)^3 per site
  EXPECT_GT(volume, 0.0);
  EXPECT_NEAR(volume / voxels, 1.0, 0.1);
  std::filesystem::remove(path);
}

TEST(Stl, EmptySolidGivesAValidEmptyFile) {
  const poresph::SolidMask m = g::makeLattice(3, {1e-3, 1e-3, 1e-3}, 0.1e-3);
  const std::string path = tmp("geom_empty.stl");
  EXPECT_EQ(g::writeSolidStl(path, m), 0u);
  EXPECT_EQ(std::filesystem::file_size(path), 84u);
  std::filesystem::remove(path);
  EXPECT_THROW(g::writeSolidStl("/nonexistent-dir/x.stl", m), std::runtime_error);
}

TEST(Preview, ThreeMidSlicesSideBySideWithSolidOpenAndClosedColours) {
  poresph::SolidMask m = g::makeLattice(3, {1.0e-3, 0.8e-3, 1.2e-3}, 0.1e-3);  // 10 x 8 x 12
  m.solid[m.index(5, 0, 0)] = 1;  // in the x = mid slice, bottom row
  g::FloodFill f = g::floodFill(m, 3, 2);
  f.reach[m.index(5, 2, 3)] = 0;  // pretend closed, to check the colour
  const g::RgbImage img = g::renderMidSlices(m, &f, 2);
  EXPECT_EQ(img.width, (8 + 10 + 10) * 2 + 2 * 8);
  EXPECT_EQ(img.height, 12 * 2);
  auto pixel = [&](int x, int y) {
    const std::size_t p = (std::size_t(y) * img.width + x) * 3;
    return std::array<int, 3>{img.rgb[p], img.rgb[p + 1], img.rgb[p + 2]};
  };
  // First panel: y rightwards, z up. Site (5, 0, 0) is bottom-left; (5, 2, 3) four rows up.
  EXPECT_EQ(pixel(0, img.height - 1), (std::array<int, 3>{60, 60, 60}));
  EXPECT_EQ(pixel(2 * 2, img.height - 1 - 3 * 2), (std::array<int, 3>{220, 30, 30}));
  EXPECT_EQ(pixel(3 * 2, img.height - 1), (std::array<int, 3>{250, 250, 250}));
  // 2-D: one panel.
  const poresph::SolidMask m2 = g::makeLattice(2, {1e-3, 0.5e-3, 0}, 0.1e-3);
  const g::RgbImage i2 = g::renderMidSlices(m2, nullptr, 3);
  EXPECT_EQ(i2.width, 30);
  EXPECT_EQ(i2.height, 15);
}
