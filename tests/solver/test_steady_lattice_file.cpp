// The steady solve from a lattice file's sites (solveSteadyFromLatticeFile) against solveSteady
// on the particle set readMedium gives for the same file: the same operator, so tau, the fluxes,
// the flux direction and the iteration count agree to the last bit, on every case of
// lattice_file_cases.hpp (media written as mkmedium writes them: closed pores removed,
// flood_filled set). Also: a medium with no spanning path (tau infinite, no NaN), and what it
// refuses (a file not flood-filled, h > dx, the general path, a periodic file with walls, a fill
// at a larger h, a wrapped gradient axis).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "lattice_file_cases.hpp"
#include "lattice_media.hpp"
#include "lattice_medium_file.hpp"
#include "poresph/lattice_box.hpp"
#include "poresph/medium_file.hpp"
#include "poresph/steady.hpp"
#include "poresph/steady_lattice_file.hpp"

namespace fs = std::filesystem;

namespace {

using SolidFn = std::function<bool(int, int, int)>;
using namespace poresph::test::media;

poresph::SteadySettings walls() { return poresph::test::LatticeFileCase{}.settings(2); }

fs::path writeFilled(const std::string& name, int dim, std::array<int, 3> n, int axis, const SolidFn& solid,
                     const poresph::DiscretisationSettings& fill, std::array<bool, 3> periodic, bool flood_filled = true) {
  const fs::path path = fs::path(PORESPH_TEST_TMPDIR) / ("sites_" + name + ".vdb");
  poresph::test::writeLatticeMedium(path, dim, n, axis, solid, flood_filled ? &fill : nullptr, periodic);
  return path;
}

TEST(SteadyFromLatticeFile, SameResultAsTheWholeReadToTheLastBit) {
  for (const poresph::test::LatticeFileCase& c : poresph::test::latticeFileCases()) {
    const fs::path file = writeFilled(c.file, c.dim, c.n, c.axis, c.solid, c.fill(), c.periodic);
    const poresph::SteadySettings s = c.settings(2);
    const poresph::Medium m = poresph::readMedium(file.string());
    const poresph::SteadyResult whole = poresph::solveSteady(m.particles, s);
    const poresph::LatticeFileSteady sites = poresph::solveSteadyFromLatticeFile(file.string(), s);
    const poresph::SteadyResult& r = sites.steady;
    const std::string& what = c.what;
    ASSERT_TRUE(whole.connected) << what;
    EXPECT_TRUE(r.connected) << what;
    EXPECT_TRUE(r.lattice_path) << what;
    EXPECT_GT(whole.tau, 1.0) << what;  // the medium does obstruct
    EXPECT_EQ(r.tau, whole.tau) << what;
    EXPECT_EQ(r.flux, whole.flux) << what;
    EXPECT_EQ(r.flux_open, whole.flux_open) << what;
    EXPECT_EQ(r.porosity_open, whole.porosity_open) << what;
    EXPECT_EQ(r.iterations, whole.iterations) << what;
    EXPECT_EQ(r.residual, whole.residual) << what;
    for (int b = 0; b < 3; ++b)
      EXPECT_EQ(r.flux_direction[std::size_t(b)], whole.flux_direction[std::size_t(b)]) << what << " " << b;
    const poresph::LatticeLayout& l = sites.layout;
    EXPECT_EQ(sites.voxels_read, std::size_t(l.fluid_site_count + l.solid_site_count)) << what;  // the lattice, once
  }
}

TEST(SteadyFromLatticeFile, NoSpanningPathGivesInfiniteTau) {
  // A solid plate across the column at z = 7: the pores on either side touch one end each.
  const fs::path plate = writeFilled("plate", 3, {8, 8, 14}, 2, [](int, int, int k) { return k == 7; }, walls(),
                                     {false, false, false});
  const poresph::SteadyResult whole = poresph::solveSteady(poresph::readMedium(plate.string()).particles, walls());
  const poresph::SteadyResult r = poresph::solveSteadyFromLatticeFile(plate.string(), walls()).steady;
  EXPECT_FALSE(whole.connected);
  EXPECT_FALSE(r.connected);
  EXPECT_TRUE(std::isinf(r.tau) && r.tau > 0);
  EXPECT_EQ(r.flux, 0.0);
  EXPECT_EQ(r.porosity_open, whole.porosity_open);
  EXPECT_GT(r.flux_open, 0.0);
}

void expectRefused(const fs::path& file, const poresph::SteadySettings& s, const std::string& needle) {
  EXPECT_NE(poresph::latticeFileSteadyRefusal(poresph::readLatticeLayout(file.string()), s).find(needle),
            std::string::npos)
      << needle;
  try {
    poresph::solveSteadyFromLatticeFile(file.string(), s);
    ADD_FAILURE() << "not refused: " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SteadyFromLatticeFile, RefusesWhatOnlyAWholeReadCanSolve) {
  const poresph::SteadySettings walls = ::walls();
  const fs::path kept = writeFilled("not_filled", 3, {10, 9, 14}, 2, speckleWithPore, walls, {false, false, false}, false);
  expectRefused(kept, walls, "not flood-filled");
  const fs::path f = writeFilled("refusals", 3, {10, 9, 14}, 2, speckle, walls, {false, false, false});
  auto wide = walls;
  wide.h_factor = 1.5;
  expectRefused(f, wide, "h <= dx");
  auto general = walls;
  general.general_path = true;
  expectRefused(f, general, "lattice operator");
  auto narrow = walls;
  narrow.h_factor = 0.8;
  expectRefused(f, narrow, "flood-filled at h_factor");
  auto along = walls;
  along.wrap = {false, false, true};
  expectRefused(f, along, "lateral axes only");
  auto wrapped = walls;
  wrapped.wrap = {true, true, false};
  const fs::path p = writeFilled("refusals_periodic", 3, {10, 9, 14}, 2, speckle, wrapped, {true, true, false});
  expectRefused(p, walls, "is periodic along x");
  EXPECT_EQ(poresph::latticeFileSteadyRefusal(poresph::readLatticeLayout(p.string()), wrapped), "");
}

}  // namespace
