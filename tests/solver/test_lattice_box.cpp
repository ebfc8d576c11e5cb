// readLatticeBox (poresph/lattice_box.hpp) against readMedium's mask of the same file, site by
// site: the whole lattice, boxes inside it with halos of 1 and 2 sites (clipped at the faces),
// halos wrapped across the faces (read from the opposite side, or copied where the box spans the
// axis), a 2-D medium; the box's fluid and solid counts and the sites read. The media are larger
// than OpenVDB's 8^3 leaves, with a fully fluid leaf (the clipped read returns it as a tile).
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <string>

#include "lattice_media.hpp"
#include "lattice_medium_file.hpp"
#include "poresph/lattice_box.hpp"
#include "poresph/medium_file.hpp"

namespace fs = std::filesystem;

namespace {

// Speckled solid, with the leaf [8, 16)^3 all fluid.
bool speckleWithFluidLeaf(int i, int j, int k) {
  const bool leaf = i >= 8 && i < 16 && j >= 8 && j < 16 && k >= 8 && k < 16;
  return !leaf && poresph::test::media::speckle(i, j, k);
}

int wrapped(int c, int n) { return ((c % n) + n) % n; }

// Along one axis of extent n, the read range [lo, hi): how many of its coordinates are read from
// the file (the spans past the faces are copied when the range already holds their images).
int readAlong(int lo, int hi, int n) {
  const int in_lo = std::max(0, lo), in_hi = std::min(n, hi);
  int count = in_hi - in_lo;
  if (lo < 0 && !(lo + n >= in_lo && in_hi == n)) count += -lo;
  if (hi > n && !(in_lo == 0 && hi - n <= in_hi)) count += hi - n;
  return count;
}

void expectBoxAsMask(const fs::path& file, const poresph::SiteBox& box, int halo, std::array<bool, 3> wrap,
                     const std::string& what) {
  const poresph::Medium m = poresph::readMedium(file.string());
  const poresph::LatticeLayout l = poresph::readLatticeLayout(file.string());
  const poresph::LatticeBoxSites b = poresph::readLatticeBox(l, box, halo, wrap);
  const std::array<int, 3> n = l.dims;
  std::size_t expected_read = 1;
  for (std::size_t a = 0; a < 3; ++a) {
    const int lo = box.lo[a] - halo, hi = box.hi[a] + halo;
    EXPECT_EQ(b.read.lo[a], wrap[a] ? lo : std::max(0, lo)) << what << " axis " << a;
    EXPECT_EQ(b.read.hi[a], wrap[a] ? hi : std::min(n[a], hi)) << what << " axis " << a;
    expected_read *= std::size_t(readAlong(b.read.lo[a], b.read.hi[a], n[a]));
  }
  std::size_t fluid = 0, solid = 0, wrong = 0;
  for (int k = b.read.lo[2]; k < b.read.hi[2]; ++k)
    for (int j = b.read.lo[1]; j < b.read.hi[1]; ++j)
      for (int i = b.read.lo[0]; i < b.read.hi[0]; ++i) {
        const bool is_fluid = !m.solid.solid[m.solid.index(wrapped(i, n[0]), wrapped(j, n[1]), wrapped(k, n[2]))];
        wrong += b.fluid(i, j, k) != is_fluid;
        if (box.contains(i, j, k)) ++(is_fluid ? fluid : solid);
      }
  EXPECT_EQ(wrong, 0u) << what;
  EXPECT_EQ(b.box_fluid_sites, fluid) << what;
  EXPECT_EQ(b.box_solid_sites, solid) << what;
  EXPECT_EQ(b.voxels_read, expected_read) << what;
}

TEST(LatticeBox, ReadsTheSitesOfTheMask) {
  const fs::path file = fs::path(PORESPH_TEST_TMPDIR) / "lattice_box_3d.vdb";
  poresph::test::writeLatticeMedium(file, 3, {21, 19, 30}, 2, speckleWithFluidLeaf, nullptr, {false, false, false});
  const poresph::LatticeLayout l = poresph::readLatticeLayout(file.string());
  ASSERT_EQ(l.dims, (std::array<int, 3>{21, 19, 30}));
  expectBoxAsMask(file, {{0, 0, 0}, l.dims}, 0, {false, false, false}, "whole lattice");
  expectBoxAsMask(file, {{0, 0, 0}, l.dims}, 1, {false, false, false}, "whole lattice, halo clipped");
  expectBoxAsMask(file, {{3, 2, 5}, {12, 17, 21}}, 1, {false, false, false}, "inner box, halo 1");
  expectBoxAsMask(file, {{7, 7, 7}, {17, 17, 17}}, 2, {false, false, false}, "box around the fluid leaf, halo 2");
  expectBoxAsMask(file, {{0, 0, 0}, {9, 10, 30}}, 2, {true, true, false}, "corner box, halo wrapped in x and y");
  expectBoxAsMask(file, {{0, 4, 0}, {21, 11, 12}}, 1, {true, true, true}, "box spanning x: x halo copied");
  expectBoxAsMask(file, {{0, 0, 0}, l.dims}, 1, {true, true, true}, "whole lattice, every halo copied");
}

TEST(LatticeBox, ReadsATwoDimensionalMedium) {
  const fs::path file = fs::path(PORESPH_TEST_TMPDIR) / "lattice_box_2d.vdb";
  poresph::test::writeLatticeMedium(file, 2, {37, 26, 1}, 1, speckleWithFluidLeaf, nullptr, {false, false, false});
  const poresph::LatticeLayout l = poresph::readLatticeLayout(file.string());
  expectBoxAsMask(file, {{0, 0, 0}, l.dims}, 0, {false, false, false}, "2-D whole");
  expectBoxAsMask(file, {{5, 3, 0}, {30, 20, 1}}, 2, {true, false, false}, "2-D box, x wrapped");
}

TEST(LatticeBox, RefusesABoxOutsideTheLattice) {
  const fs::path file = fs::path(PORESPH_TEST_TMPDIR) / "lattice_box_3d_refuse.vdb";
  poresph::test::writeLatticeMedium(file, 3, {10, 9, 14}, 2, poresph::test::media::speckle, nullptr,
                                    {false, false, false});
  const poresph::LatticeLayout l = poresph::readLatticeLayout(file.string());
  EXPECT_THROW(poresph::readLatticeBox(l, {{0, 0, 0}, {11, 9, 14}}), poresph::MediumError);
  EXPECT_THROW(poresph::readLatticeBox(l, {{4, 0, 0}, {4, 9, 14}}), poresph::MediumError);
  EXPECT_THROW(poresph::readLatticeBox(l, {{0, 0, 0}, {10, 9, 14}}, -1), poresph::MediumError);
}

}  // namespace
