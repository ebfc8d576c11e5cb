// Monte-Carlo plate media: porosity on target, orientation, the Boolean model's intensity and
// homogeneity, determinism, and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "poresph/geom/plate_medium.hpp"
#include "poresph/geom/voxelise.hpp"

namespace g = poresph::geom;
constexpr double kPi = 3.14159265358979323846;

namespace {
/// A column smaller than the paper's (8 x 8 x 10 mm, 80,000 sites) to keep the tests fast; one
/// plate is still under 0.005 of its volume.
g::PlateSettings small(double angle) {
  g::PlateSettings s;
  s.size = {8e-3, 8e-3, 10e-3};
  s.angle_deg = angle;
  s.seed = 12345;
  return s;
}

double dot(const poresph::Vec3& a, const poresph::Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}  // namespace

class PlatePorosity : public ::testing::TestWithParam<double> {};

TEST_P(PlatePorosity, ReachesTheTargetWithinOnePlateAndMatchesTheBooleanModel) {
  g::PlateSettings s = small(GetParam());
  const g::PlateMedium m = g::makePlateMedium(s);
  EXPECT_NEAR(m.porosity, 0.45, 0.005);
  EXPECT_NEAR(g::porosity(m.mask), m.porosity, 1e-12);
  // Boolean model: n = exp(-lambda E[V]) with lambda = plates / (volume of the centre region).
  // Voxelising a randomly placed body is unbiased, so this holds on the lattice too.
  const double R = 0.5 * std::sqrt(3e-3 * 3e-3 + 2.4e-3 * 2.4e-3 + 0.8e-3 * 0.8e-3);
  const double region = (8e-3 + 2 * R) * (8e-3 + 2 * R) * (10e-3 + 2 * R);
  const double meanV = 2.5e-3 * 2.0e-3 * 0.6e-3;
  EXPECT_NEAR(std::exp(-double(m.plates.size()) * meanV / region), m.porosity, 0.03);
  EXPECT_LE(m.plates_in_column, m.plates.size());
}

INSTANTIATE_TEST_SUITE_P(Angles, PlatePorosity, ::testing::Values(0.0, 45.0, 90.0));

TEST(PlateOrientation, EveryNormalMakesNinetyMinusTheTiltWithTheAxis) {
  for (double angle : {0.0, 15.0, 45.0, 60.0, 90.0}) {
    g::PlateSettings s = small(angle);
    s.random_azimuth = true;
    s.count = 200;
    const g::PlateMedium m = g::makePlateMedium(s);
    ASSERT_EQ(m.plates.size(), 200u);
    for (const g::Cuboid& c : m.plates) {
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) ASSERT_NEAR(dot(c.axis[a], c.axis[b]), a == b ? 1.0 : 0.0, 1e-12);
      const double normal_to_axis = std::acos(std::min(1.0, std::abs(c.axis[2][2]))) * 180.0 / kPi;
      ASSERT_NEAR(normal_to_axis, 90.0 - angle, 1e-6) << angle;
      ASSERT_GE(2 * c.half[0], 2.0e-3 - 1e-15);
      ASSERT_LE(2 * c.half[0], 3.0e-3 + 1e-15);
      ASSERT_GE(2 * c.half[1], 1.6e-3 - 1e-15);
      ASSERT_LE(2 * c.half[1], 2.4e-3 + 1e-15);
      ASSERT_GE(2 * c.half[2], 0.4e-3 - 1e-15);
      ASSERT_LE(2 * c.half[2], 0.8e-3 + 1e-15);
    }
  }
}

TEST(PlateOrientation, FixedAzimuthAndSpinGiveTheDocumentedFrame) {
  // Vertical plate, strike along x: normal along y; spin 0 puts the length along the strike.
  const g::Cuboid v = g::orientedPlate({0, 0, 0}, 3e-3, 2e-3, 0.5e-3, 0, 0, 0);
  EXPECT_NEAR(std::abs(v.axis[2][1]), 1.0, 1e-12);
  EXPECT_NEAR(v.axis[0][0], 1.0, 1e-12);
  // Horizontal plate: normal along z.
  const g::Cuboid h = g::orientedPlate({0, 0, 0}, 3e-3, 2e-3, 0.5e-3, 90, 30, 10);
  EXPECT_NEAR(h.axis[2][2], 1.0, 1e-12);
  // The strike stays horizontal in the plate plane whatever the tilt.
  const g::Cuboid t = g::orientedPlate({0, 0, 0}, 3e-3, 2e-3, 0.5e-3, 45, 30, 0);
  EXPECT_NEAR(t.axis[0][2], 0.0, 1e-12);
  EXPECT_NEAR(t.axis[0][0], std::cos(30 * kPi / 180), 1e-12);
}

TEST(PlateCentres, DilatedRegionKeepsTheFacesAsDenseAsTheCore) {
  // With centres only inside the column the faces are depleted of solid (intensity halves at a
  // face); drawing them in the dilated column removes that. Shell = sites on a column face.
  auto shellMinusCore = [](g::CentreRegion r, std::uint64_t seed) {
    g::PlateSettings s;
    s.size = {10e-3, 10e-3, 10e-3};
    s.centres = r;
    s.seed = seed;
    const g::PlateMedium m = g::makePlateMedium(s);
    const auto& d = m.mask.dims;
    double shell = 0, shell_n = 0, core = 0, core_n = 0;
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          const bool face = i == 0 || j == 0 || k == 0 || i == d[0] - 1 || j == d[1] - 1 || k == d[2] - 1;
          const double pore = m.mask.solid[m.mask.index(i, j, k)] ? 0.0 : 1.0;
          (face ? shell : core) += pore;
          (face ? shell_n : core_n) += 1;
        }
    return shell / shell_n - core / core_n;
  };
  // Averaged over four realisations: one realisation's shell porosity scatters by about 0.03.
  double column = 0, dilated = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    column += shellMinusCore(g::CentreRegion::Column, seed) / 4;
    dilated += shellMinusCore(g::CentreRegion::Dilated, seed) / 4;
  }
  EXPECT_GT(column, 0.1);  // expected about 0.2 at a face
  EXPECT_LT(std::abs(dilated), 0.05);
}

TEST(PlateMedium, SameSeedSameMediumDifferentSeedDifferent) {
  g::PlateSettings s = small(30);
  s.random_azimuth = true;
  const g::PlateMedium a = g::makePlateMedium(s), b = g::makePlateMedium(s);
  EXPECT_EQ(a.mask.solid, b.mask.solid);
  ASSERT_EQ(a.plates.size(), b.plates.size());
  for (std::size_t i = 0; i < a.plates.size(); ++i) EXPECT_EQ(a.plates[i].centre, b.plates[i].centre);
  s.seed += 1;
  const g::PlateMedium c = g::makePlateMedium(s);
  EXPECT_NE(a.mask.solid, c.mask.solid);
}

TEST(PlateMedium, RefusesBadSettings) {
  auto fails = [](auto change) {
    g::PlateSettings s = small(0);
    change(s);
    EXPECT_THROW(g::makePlateMedium(s), std::invalid_argument);
  };
  fails([](g::PlateSettings& s) { s.angle_deg = -1; });
  fails([](g::PlateSettings& s) { s.angle_deg = 90.5; });
  fails([](g::PlateSettings& s) { s.target_porosity = 0; });
  fails([](g::PlateSettings& s) { s.target_porosity = 1; });
  fails([](g::PlateSettings& s) { s.length = {3e-3, 2e-3}; });
  fails([](g::PlateSettings& s) { s.thickness = {0.8e-3, 0.4e-3}; });
  fails([](g::PlateSettings& s) { s.dx = 0.5e-3; });              // thinner than dx: too coarse
  fails([](g::PlateSettings& s) { s.max_count = 10; });            // unreachable within the limit
  fails([](g::PlateSettings& s) { s.target_porosity = 0.99999; }); // zero plates is closest
  g::PlateSettings s = small(0);
  s.dx = 0.25e-3;  // thickness 0.4 mm is under 2 dx: allowed, with a warning
  EXPECT_FALSE(g::makePlateMedium(s).warning.empty());
}
