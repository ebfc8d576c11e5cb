// The distributed steady solve (solveSteadyByBox: each rank reads only its box of a lattice file)
// against the built-in solver on the same file read whole: tau, the flux and its direction within
// 1e-6 relative, under mpirun -np 1 and -np 2 (ctest runs both), on every case of
// ../solver/lattice_file_cases.hpp (media written as mkmedium writes them). Also: each rank's read holds exactly its box and halo (not the medium); what it refuses
// (a point list, a file not flood-filled, lateral walls on a periodic file, h > dx, a box that
// cannot be split), alike on every rank.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include "lattice_file.hpp"
#include "../solver/lattice_file_cases.hpp"
#include "../solver/lattice_media.hpp"
#include "mpi_test_main.hpp"
#include "poresph/discretisation.hpp"
#include "poresph/lattice_box.hpp"
#include "poresph/mask_particles.hpp"
#include "poresph/medium_file.hpp"
#include "poresph/petsc_box_steady.hpp"
#include "poresph/petsc_session.hpp"
#include "poresph/steady.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kDx = 1e-4;
constexpr double kAgree = 1e-6;
poresph::petsc::Session* session = nullptr;

using SolidFn = std::function<bool(int, int, int)>;
using namespace poresph::test::media;

poresph::SteadySettings steady(std::array<bool, 3> wrap, std::array<bool, 3> mirror) {
  poresph::test::LatticeFileCase c;
  c.wrap = wrap;
  c.mirror = mirror;
  return c.settings(1);
}

// Per rank count: ctest may run the -np 1 and -np 2 runs at once.
fs::path tmp(const std::string& name) {
  return fs::path(PORESPH_TEST_TMPDIR) / ("box_np" + std::to_string(session->size()) + "_" + name + ".vdb");
}

// The medium as mkmedium writes it (lattice_file.hpp), closed pores made solid unless not flood_filled.
fs::path writeFilled(const std::string& name, int dim, std::array<int, 3> n, int axis, const SolidFn& solid,
                     const poresph::DiscretisationSettings& fill, std::array<bool, 3> periodic, bool flood_filled = true) {
  const fs::path path = tmp(name);
  poresph::test::writeLatticeFile(path, dim, n, axis, solid, flood_filled ? &fill : nullptr, periodic);
  return path;
}

void expectSameTau(const fs::path& file, const poresph::SteadySettings& s, const std::string& what) {
  const poresph::Medium m = poresph::readMedium(file.string());
  const poresph::SteadyResult builtin = poresph::solveSteady(m.particles, s);
  const poresph::petsc::BoxSteadyResult box = poresph::petsc::solveSteadyByBox(file.string(), s);
  const poresph::SteadyResult& r = box.steady;
  ASSERT_TRUE(builtin.connected) << what;
  ASSERT_TRUE(r.connected) << what;
  EXPECT_GT(builtin.tau, 1.0) << what;  // the medium does obstruct
  EXPECT_NEAR(r.tau / builtin.tau - 1.0, 0.0, kAgree) << what << ": box " << r.tau << " builtin " << builtin.tau;
  EXPECT_NEAR(r.flux / builtin.flux - 1.0, 0.0, kAgree) << what;
  EXPECT_NEAR(r.flux_open / builtin.flux_open - 1.0, 0.0, 1e-12) << what;
  EXPECT_NEAR(r.porosity_open / builtin.porosity_open - 1.0, 0.0, 1e-12) << what;
  for (int b = 0; b < m.particles.dim; ++b)
    EXPECT_NEAR(r.flux_direction[std::size_t(b)], builtin.flux_direction[std::size_t(b)], kAgree) << what << " " << b;
  EXPECT_LE(r.residual, s.tolerance) << what;
  poresph::test::expectEveryRankReadItsRows(box.stats, box.ranks, box.layout, what);
}

TEST(BoxSteady, EveryLatticeFileCaseAgreesWithTheBuiltIn) {
  for (const poresph::test::LatticeFileCase& c : poresph::test::latticeFileCases()) {
    expectSameTau(writeFilled(c.file, c.dim, c.n, c.axis, c.solid, c.fill(), c.periodic), c.settings(1), c.what);
  }
}

TEST(BoxSteady, EachRankReadsExactlyItsBoxAndHalo) {
  const auto walls = steady({false, false, false}, {false, false, false});
  const fs::path f = writeFilled("speckle_read", 3, {10, 9, 14}, 2, speckle, walls, {false, false, false});
  const poresph::Medium m = poresph::readMedium(f.string());
  const poresph::LatticeLayout l = poresph::readLatticeLayout(f.string());
  EXPECT_EQ(l.boundary_layers, 3);
  EXPECT_EQ(l.dims, (std::array<int, 3>{10, 9, 14}));
  std::size_t fluid = 0;
  for (poresph::Kind k : m.particles.kind) fluid += k == poresph::Kind::Fluid;
  EXPECT_EQ(std::size_t(l.fluid_site_count), fluid);

  const poresph::petsc::BoxSteadyResult box = poresph::petsc::solveSteadyByBox(f.string(), walls);
  const poresph::petsc::RankInput& mine = box.ranks[std::size_t(session->rank())];
  const poresph::SiteBox own{mine.lo, mine.hi};
  // The sites read: the box grown by one, clipped to the lattice; at two ranks half the medium and a plane.
  poresph::SiteBox grown;
  for (int a = 0; a < 3; ++a) {
    grown.lo[std::size_t(a)] = std::max(0, own.lo[std::size_t(a)] - 1);
    grown.hi[std::size_t(a)] = std::min(l.dims[std::size_t(a)], own.hi[std::size_t(a)] + 1);
  }
  EXPECT_EQ(std::size_t(mine.sites_read), grown.sites());
  if (session->size() > 1) EXPECT_LT(std::size_t(mine.sites_read), l.sites());
  // The voxels the clipped read kept are exactly the fluid and solid sites of that grown box.
  std::size_t expected = 0, expected_fluid = 0;
  for (std::size_t q = 0; q < m.particles.size(); ++q) {
    if (m.particles.kind[q] != poresph::Kind::Fluid) continue;
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = int(std::floor(m.particles.position[q][std::size_t(a)] / kDx));
    expected += grown.contains(c[0], c[1], c[2]);
    expected_fluid += own.contains(c[0], c[1], c[2]);
  }
  for (int k = grown.lo[2]; k < grown.hi[2]; ++k)
    for (int j = grown.lo[1]; j < grown.hi[1]; ++j)
      for (int i = grown.lo[0]; i < grown.hi[0]; ++i) expected += m.solid.solid[m.solid.index(i, j, k)];
  EXPECT_EQ(std::size_t(mine.voxels_read), expected);
  EXPECT_EQ(std::size_t(mine.fluid_sites), expected_fluid);

  const poresph::LatticeBoxSites b = poresph::readLatticeBox(l, own, 1);
  EXPECT_EQ(b.read.lo, grown.lo);
  EXPECT_EQ(b.read.hi, grown.hi);
  for (int k = grown.lo[2]; k < grown.hi[2]; ++k)
    for (int j = grown.lo[1]; j < grown.hi[1]; ++j)
      for (int i = grown.lo[0]; i < grown.hi[0]; ++i)
        if (m.solid.solid[m.solid.index(i, j, k)]) EXPECT_FALSE(b.fluid(i, j, k));
  EXPECT_THROW(poresph::readLatticeBox(l, {{0, 0, 0}, {11, 9, 14}}), poresph::MediumError);
  EXPECT_THROW(poresph::checkPartitionCounts(l, l.fluid_site_count - 1, l.solid_site_count), poresph::MediumError);
}

TEST(BoxSteady, RefusesWhatItDoesNotTake) {
  const auto walls = steady({false, false, false}, {false, false, false});
  // A point list: not a lattice medium (volumes other than dx^3 keep a set off the mask).
  const fs::path points = tmp("points");
  if (session->rank() == 0) {
    poresph::Medium m;
    m.solid = poresph::openMask({6, 6, 8}, kDx);
    m.particles = poresph::particlesFromMask(m.solid, 3, 2);
    m.particles.volume[0] *= 0.5;
    m.info.flood_filled = true;
    poresph::writeMedium(points.string(), m);
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  poresph::test::expectRefusedAlike<poresph::MediumError>([&] { poresph::petsc::solveSteadyByBox(points.string(), walls); },
                                           "not a lattice medium");
  poresph::test::expectRefusedAlike<poresph::MediumError>([&] { poresph::petsc::solveSteadyByBox(tmp("absent").string(), walls); },
                                           "absent");
  const fs::path unfilled = writeFilled("unfilled", 3, {10, 9, 14}, 2, speckle, walls, {false, false, false}, false);
  poresph::test::expectRefusedAlike<std::invalid_argument>([&] { poresph::petsc::solveSteadyByBox(unfilled.string(), walls); },
                                            "not flood-filled");
  const auto wrapped = steady({true, true, false}, {false, false, false});
  const fs::path periodic = writeFilled("refuse_periodic", 3, {10, 9, 14}, 2, speckle, wrapped, {true, true, false});
  poresph::test::expectRefusedAlike<std::invalid_argument>([&] { poresph::petsc::solveSteadyByBox(periodic.string(), walls); },
                                            "may close pores");
  EXPECT_EQ(poresph::petsc::boxSteadyRefusal(poresph::readLatticeLayout(periodic.string()), wrapped), "");
  auto wide = walls;
  wide.h_factor = 1.3;
  poresph::test::expectRefusedAlike<std::invalid_argument>([&] { poresph::petsc::solveSteadyByBox(periodic.string(), wide); },
                                            "h <= dx");
}

TEST(BoxSteady, ABoxThatCannotBeSplitIsRefusedOnEveryRank) {
  if (session->size() < 2) GTEST_SKIP() << "one rank takes any box";
  const auto walls = steady({false, false, false}, {false, false, false});
  const fs::path f = writeFilled("one_site", 3, {1, 1, 1}, 2, [](int, int, int) { return false; }, walls,
                                 {false, false, false});
  poresph::test::expectRefusedAlike<std::invalid_argument>([&] { poresph::petsc::solveSteadyByBox(f.string(), walls); },
                                            "cannot be split");
}

}  // namespace

int main(int argc, char** argv) { return poresph::test::runTestsOnEveryRank(argc, argv, session); }
