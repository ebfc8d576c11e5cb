// The distributed tensor (solveTensorByBox: each rank reads only its box of a lattice file and a
// halo wrapped across every face) against the built-in tensor (solveTensor) and the PETSc engine's
// whole-read tensor (solveTensor on PetscSolver) on the same file: every d_p component within 1e-6
// of the largest, principal tau within 1e-6 relative, under mpirun -np 1 and -np 2 (ctest runs
// both). Media periodic along every axis: speckle with dead ends, a sealed cavity (a closed pore:
// the singular cell problem) and a plate to go round, a one-voxel throat; 2-D; gradient along x.
// A channel that crosses the periodic face between the two ranks' boxes, which carries flux only
// if the couplings wrap; each rank's read is its box grown by one site across every face, the
// halo past a face holding the opposite side's sites; what it refuses, alike on every rank.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "lattice_file.hpp"
#include "../solver/lattice_media.hpp"
#include "mpi_test_main.hpp"
#include "poresph/lattice_box.hpp"
#include "poresph/medium_file.hpp"
#include "poresph/petsc_box_tensor.hpp"
#include "poresph/petsc_session.hpp"
#include "poresph/petsc_solver.hpp"
#include "poresph/tensor.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kAgree = 1e-6;
poresph::petsc::Session* session = nullptr;
const std::array<bool, 3> kEvery{true, true, true};
using namespace poresph::test::media;

poresph::TensorSettings tensorSettings() {
  poresph::TensorSettings s;
  s.tolerance = 1e-11;
  s.threads = 1;
  return s;
}

// Per rank count: ctest may run the -np 1 and -np 2 runs at once.
fs::path writeCell(const std::string& name, int dim, std::array<int, 3> n, int axis,
                   const std::function<bool(int, int, int)>& solid, std::array<bool, 3> periodic = kEvery) {
  const fs::path path =
      fs::path(PORESPH_TEST_TMPDIR) / ("tensor_np" + std::to_string(session->size()) + "_" + name + ".vdb");
  poresph::test::writeLatticeFile(path, dim, n, axis, solid, nullptr, periodic);
  return path;
}

double largest(const poresph::TensorResult& t) {
  double norm = 0.0;
  for (int b = 0; b < t.dim; ++b)
    for (int a = 0; a < t.dim; ++a) norm = std::max(norm, std::abs(t.d_p[std::size_t(b)][std::size_t(a)]));
  return norm;
}

void expectSameTensor(const poresph::TensorResult& r, const poresph::TensorResult& ref, const std::string& what) {
  ASSERT_EQ(r.dim, ref.dim) << what;
  const double norm = largest(ref);
  ASSERT_GT(norm, 0.05) << what;
  for (int b = 0; b < r.dim; ++b)
    for (int a = 0; a < r.dim; ++a)
      EXPECT_NEAR(r.d_p[std::size_t(b)][std::size_t(a)], ref.d_p[std::size_t(b)][std::size_t(a)], kAgree * norm)
          << what << ": d_p[" << b << "][" << a << "]";
  for (int k = 0; k < r.dim; ++k)
    if (std::isfinite(ref.principal_tau[std::size_t(k)]))
      EXPECT_NEAR(r.principal_tau[std::size_t(k)] / ref.principal_tau[std::size_t(k)] - 1.0, 0.0, kAgree)
          << what << ": principal tau " << k;
    else
      EXPECT_FALSE(std::isfinite(r.principal_tau[std::size_t(k)])) << what << ": principal tau " << k;
  EXPECT_NEAR(r.porosity / ref.porosity - 1.0, 0.0, 1e-12) << what;
  EXPECT_NEAR(r.free_diffusivity / ref.free_diffusivity - 1.0, 0.0, 1e-12) << what;
  EXPECT_EQ(r.seamed, ref.seamed) << what;
  EXPECT_TRUE(r.lattice_path) << what;
}

// The by-box tensor against the built-in one and the whole-read PETSc one; returns the by-box result.
poresph::petsc::BoxTensorResult expectSameAsWholeReads(const fs::path& file, const std::string& what) {
  const poresph::Medium m = poresph::readMedium(file.string());
  poresph::TensorSettings s = tensorSettings();
  const poresph::TensorResult builtin = poresph::solveTensor(m.particles, s);
  poresph::petsc::PetscSolver solver;
  s.solver = &solver;
  const poresph::TensorResult whole = poresph::solveTensor(m.particles, s);
  s.solver = nullptr;
  poresph::petsc::BoxTensorResult box = poresph::petsc::solveTensorByBox(file.string(), s);
  EXPECT_TRUE(builtin.lattice_path) << what;
  expectSameTensor(box.tensor, builtin, what + " (against the built-in)");
  expectSameTensor(box.tensor, whole, what + " (against PETSc's whole read)");
  for (int a = 0; a < box.tensor.dim; ++a) EXPECT_LE(box.tensor.residual[std::size_t(a)], s.tolerance) << what;
  // One matrix and one set-up for the axes: the stats count every solve on it.
  EXPECT_EQ(box.stats.total_iterations, box.tensor.iterations[0] + box.tensor.iterations[1] + box.tensor.iterations[2]);
  poresph::test::expectEveryRankReadItsRows(box.stats, box.ranks, box.layout, what);  // closed pores too
  return box;
}

TEST(BoxTensor, DeadEndsEqualTheBuiltInAndTheWholeRead) {
  const auto box = expectSameAsWholeReads(writeCell("speckle", 3, {10, 9, 12}, 2, speckle), "speckle");
  EXPECT_GT(std::abs(box.tensor.d_p[0][1]), 1e-6) << "the speckle should couple x and y";
  expectSameAsWholeReads(writeCell("speckle_pore", 3, {10, 9, 14}, 2, speckleWithPore), "speckle, sealed pore");
}

TEST(BoxTensor, ClosedCavityAndOneVoxelThroat) {
  expectSameAsWholeReads(writeCell("cavity", 3, {9, 9, 14}, 2, cavity), "cavity");
  expectSameAsWholeReads(writeCell("throat", 3, {10, 9, 14}, 2, throat), "throat");
  // Whole 8^3 leaves of fluid, which OpenVDB's clipped read returns as tiles.
  expectSameAsWholeReads(writeCell("throat_wide", 3, {16, 16, 20}, 2, throat), "throat, 16 x 16 x 20");
}

TEST(BoxTensor, TwoDimensionsGradientAlongXAndASeam) {
  expectSameAsWholeReads(writeCell("speckle_2d", 2, {24, 30, 1}, 1, speckle), "2-D");
  expectSameAsWholeReads(writeCell("speckle_x", 3, {14, 9, 10}, 0, speckle), "gradient x");
  // Not periodic along y: wrapped with a seam, as solveTensor does.
  const auto seamed =
      expectSameAsWholeReads(writeCell("speckle_seam", 3, {10, 9, 12}, 2, speckle, {true, false, true}), "seamed");
  EXPECT_TRUE(seamed.tensor.seamed);
}

// Solid but for a straight channel along z at (2, 3) and one along x at (y, z) = (1, 0): each
// crosses a periodic face, the z one between the last and the first plane, which at two ranks
// (split along z) are the two ranks' boxes. Without the wrap neither carries flux.
bool channels(int i, int j, int k) { return !((i == 2 && j == 3) || (j == 1 && k == 0)); }

TEST(BoxTensor, ChannelsAcrossThePeriodicFacesCarryFlux) {
  const fs::path f = writeCell("channels", 3, {6, 6, 12}, 2, channels);
  const auto box = expectSameAsWholeReads(f, "channels");
  if (session->size() == 2) EXPECT_EQ(box.stats.split, (std::array<int, 3>{1, 1, 2})) << "a split along z";
  // The straight channels' d_p: a lattice channel along z carries the axial pairs only.
  EXPECT_GT(box.tensor.d_p[2][2], 0.01);
  EXPECT_GT(box.tensor.d_p[0][0], 0.01);
  EXPECT_LT(box.tensor.d_p[1][1], 1e-9) << "no path along y";
  EXPECT_FALSE(std::isfinite(box.tensor.principal_tau[2]));
}

TEST(BoxTensor, EachRankReadsItsBoxAndAHaloWrappedAcrossEveryFace) {
  const fs::path f = writeCell("channels_read", 3, {12, 12, 24}, 2, channels);
  const poresph::LatticeLayout l = poresph::readLatticeLayout(f.string());
  const poresph::petsc::BoxTensorResult box = poresph::petsc::solveTensorByBox(f.string(), tensorSettings());
  const poresph::petsc::RankInput& mine = box.ranks[std::size_t(session->rank())];
  // The box grown by one site along every axis, none clipped; the voxels read from the file (every
  // site is fluid or solid) are its distinct lattice sites: along an axis the box spans whole, the
  // halo past the faces is copied from the box, not read again.
  std::size_t grown = 1, distinct = 1;
  for (std::size_t a = 0; a < 3; ++a) {
    const int width = mine.hi[a] - mine.lo[a];
    grown *= std::size_t(width + 2);
    distinct *= std::size_t(std::min(l.dims[a], width + 2));
  }
  EXPECT_EQ(std::size_t(mine.sites_read), grown);
  EXPECT_EQ(std::size_t(mine.voxels_read), distinct);
  if (session->size() > 1) EXPECT_LT(std::size_t(mine.sites_read), l.sites());

  // The halo past each face is the opposite side's sites, whether read (a box short of the far
  // face) or copied (a box across the whole axis).
  auto expectWrappedRead = [&](const poresph::SiteBox& own) {
    const poresph::LatticeBoxSites b = poresph::readLatticeBox(l, own, 1, kEvery);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(b.read.lo[std::size_t(a)], own.lo[std::size_t(a)] - 1);
      EXPECT_EQ(b.read.hi[std::size_t(a)], own.hi[std::size_t(a)] + 1);
    }
    auto wrapped = [](int c, int n) { return (c + n) % n; };
    int wrong = 0;
    for (int k = b.read.lo[2]; k < b.read.hi[2]; ++k)
      for (int j = b.read.lo[1]; j < b.read.hi[1]; ++j)
        for (int i = b.read.lo[0]; i < b.read.hi[0]; ++i)
          wrong += b.fluid(i, j, k) != !channels(wrapped(i, 12), wrapped(j, 12), wrapped(k, 24));
    EXPECT_EQ(wrong, 0) << "sites read wrongly";
    EXPECT_EQ(b.box_fluid_sites + b.box_solid_sites, own.sites()) << "the box's own counts exclude the halo";
  };
  const poresph::SiteBox own{mine.lo, mine.hi};
  expectWrappedRead(own);
  expectWrappedRead({{0, 2, 0}, {5, 12, 24}});   // x: the far face's plane read; y: the near face's
  expectWrappedRead({{7, 0, 14}, {12, 12, 24}});  // x and z: the near face's plane read; y copied
  // Clipped where not wrapped.
  const poresph::LatticeBoxSites c = poresph::readLatticeBox(l, own, 1, {true, false, false});
  EXPECT_EQ(c.read.lo[0], own.lo[0] - 1);
  EXPECT_EQ(c.read.lo[1], std::max(0, own.lo[1] - 1));
  EXPECT_THROW(poresph::readLatticeBox(l, own, 13, kEvery), poresph::MediumError);  // wider than x's 12 sites
}

TEST(BoxTensor, RefusesWhatItDoesNotTake) {
  const fs::path f = writeCell("refuse", 3, {10, 9, 12}, 2, speckle);
  const poresph::LatticeLayout l = poresph::readLatticeLayout(f.string());
  EXPECT_EQ(poresph::petsc::boxTensorRefusal(l, tensorSettings()), "");
  auto wide = tensorSettings();
  wide.h_factor = 1.3;
  poresph::test::expectRefusedAlike<std::invalid_argument>([&] { poresph::petsc::solveTensorByBox(f.string(), wide); }, "h <= dx");
  auto general = tensorSettings();
  general.general_path = true;
  poresph::test::expectRefusedAlike<std::invalid_argument>([&] { poresph::petsc::solveTensorByBox(f.string(), general); },
                                            "general_path");
  auto loose = tensorSettings();
  loose.tolerance = 1.0;
  poresph::test::expectRefusedAlike<std::invalid_argument>([&] { poresph::petsc::solveTensorByBox(f.string(), loose); },
                                            "tensor tolerance");
  poresph::test::expectRefusedAlike<poresph::MediumError>(
      [&] { poresph::petsc::solveTensorByBox((fs::path(PORESPH_TEST_TMPDIR) / "absent.vdb").string(), tensorSettings()); },
      "absent");
  const fs::path solid = writeCell("all_solid", 3, {4, 4, 6}, 2, [](int, int, int) { return true; });
  poresph::test::expectRefusedAlike<std::invalid_argument>([&] { poresph::petsc::solveTensorByBox(solid.string(), tensorSettings()); },
                                            "no fluid sites");
}

}  // namespace

int main(int argc, char** argv) { return poresph::test::runTestsOnEveryRank(argc, argv, session); }
