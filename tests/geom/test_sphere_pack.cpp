// DEM sphere packing: containment, overlaps, settling, random-loose solid fraction, compression to
// target, determinism, errors. Small beds keep it fast; the paper-size run is bench_pack's job.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "poresph/geom/sphere_pack.hpp"

using poresph::Vec3;
using namespace poresph::geom;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A small polydisperse bed: 8 mm box, spheres 1.0-1.6 mm, sampled column 4 mm from the floor.
PackSettings smallBed() {
  PackSettings s;
  s.count = 150;
  s.d_min = 1.0e-3;
  s.d_max = 1.6e-3;
  s.box_x = s.box_y = 6e-3;
  s.column_height = 4e-3;
  s.target_porosity = 0.0;
  s.cloud_fraction = 0.3;
  s.seed = 3;
  return s;
}

// Solid fraction of [lo, hi] by counting points of a regular grid inside any sphere: an
// independent check of the analytic volumes.
double gridSolidFraction(const std::vector<Sphere>& sp, const Vec3& lo, const Vec3& hi, int n) {
  long inside = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double p[3] = {lo[0] + (i + 0.5) * (hi[0] - lo[0]) / n, lo[1] + (j + 0.5) * (hi[1] - lo[1]) / n,
                             lo[2] + (k + 0.5) * (hi[2] - lo[2]) / n};
        for (const auto& s : sp) {
          const double dx = p[0] - s.centre[0], dy = p[1] - s.centre[1], dz = p[2] - s.centre[2];
          if (dx * dx + dy * dy + dz * dz <= s.radius * s.radius) {
            ++inside;
            break;
          }
        }
      }
  return static_cast<double>(inside) / (static_cast<double>(n) * n * n);
}

const PackResult& settledSmallBed() {
  static const PackResult r = packSpheres(smallBed());
  return r;
}

}  // namespace

TEST(SpherePack, AnalyticVolumesMatchAGridCount) {
  // Spheres cut by every face of the box, overlapping one another, one fully inside.
  const std::vector<Sphere> sp = {{{0.1, 0.5, 0.5}, 0.3},  {{0.95, 0.9, 0.2}, 0.25}, {{0.5, 0.5, 0.98}, 0.2},
                                  {{0.5, 0.45, 0.5}, 0.2}, {{0.5, 0.75, 0.5}, 0.15}, {{0.7, 0.1, 0.05}, 0.3}};
  const Vec3 lo{0, 0, 0}, hi{1, 1, 1};
  const double exact = solidVolumeInBox(sp, lo, hi);
  EXPECT_NEAR(exact, gridSolidFraction(sp, lo, hi, 200), 2e-3);
  // A sphere wholly inside: exactly its volume.
  EXPECT_NEAR(solidVolumeInBox({{{0.5, 0.5, 0.5}, 0.2}}, lo, hi), 4.0 / 3.0 * kPi * 0.008, 1e-14);
}

TEST(SpherePack, SettledBedStaysInTheBoxWithSmallOverlaps) {
  const PackSettings s = smallBed();
  const PackResult& r = settledSmallBed();
  ASSERT_EQ(static_cast<int>(r.spheres.size()), s.count);
  // Overlap bound (docs/DEM.md): contacts at rest overlap by under 1 % of the smaller radius.
  EXPECT_LT(r.max_overlap, 0.01);
  EXPECT_GT(r.max_overlap, 0.0);
  EXPECT_LT(r.mean_overlap, r.max_overlap);
  for (const auto& sp : r.spheres) {
    const double slack = 0.01 * sp.radius;  // a wall contact may overlap the wall by the bound
    EXPECT_GE(sp.centre[0] - sp.radius, -slack);
    EXPECT_LE(sp.centre[0] + sp.radius, s.box_x + slack);
    EXPECT_GE(sp.centre[1] - sp.radius, -slack);
    EXPECT_LE(sp.centre[1] + sp.radius, s.box_y + slack);
    EXPECT_GE(sp.centre[2] - sp.radius, -slack);
    EXPECT_GE(sp.radius, 0.5 * s.d_min);
    EXPECT_LE(sp.radius, 0.5 * s.d_max);
  }
  EXPECT_GT(r.coordination, 3.0);  // a mechanically stable frictional bed: about 4 to 6
}

TEST(SpherePack, KineticEnergyDecaysWhileSettling) {
  const PackResult& r = settledSmallBed();
  ASSERT_GT(r.ke_history.size(), 20u);
  const auto peak = std::max_element(r.ke_history.begin(), r.ke_history.end());
  EXPECT_GT(*peak, 1e-2);  // the cloud falls
  EXPECT_LT(r.kinetic_energy_ratio, PackSettings{}.settle_threshold);
  EXPECT_LT(r.kinetic_energy_ratio, 1e-4 * *peak);
  // After the peak the energy keeps falling: each tenth of the remaining history ends lower.
  const std::size_t from = peak - r.ke_history.begin(), n = r.ke_history.size() - from;
  double previous = *peak;
  for (int part = 1; part <= 4; ++part) {
    const double here = r.ke_history[from + part * (n - 1) / 4];
    EXPECT_LT(here, previous) << "part " << part;
    previous = here;
  }
}

TEST(SpherePack, MonodisperseBedIsRandomLoose) {
  PackSettings s;
  s.count = 300;
  s.d_min = s.d_max = 1.0e-3;
  s.box_x = s.box_y = 8e-3;
  s.column_height = 2e-3;
  s.target_porosity = 0.0;
  s.cloud_fraction = 0.3;
  const PackResult r = packSpheres(s);
  // Interior: 1.5 d from the side walls and the floor, 1.5 d below the lowest surface spheres.
  const Vec3 lo{1.5e-3, 1.5e-3, 1.5e-3}, hi{6.5e-3, 6.5e-3, 3.2e-3};
  const double phi = solidVolumeInBox(r.spheres, lo, hi) / ((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]));
  EXPECT_GT(phi, 0.55);
  EXPECT_LT(phi, 0.64);
}

TEST(SpherePack, PeriodicSidesWrapTheBedAndMeetTheTarget) {
  PackSettings s = smallBed();
  s.periodic_sides = true;
  const PackResult settled = packSpheres(s);
  std::size_t crossing = 0;
  for (const auto& sp : settled.spheres) {
    EXPECT_GE(sp.centre[0], 0.0);
    EXPECT_LT(sp.centre[0], s.box_x);
    EXPECT_GE(sp.centre[1], 0.0);
    EXPECT_LT(sp.centre[1], s.box_y);
    crossing += sp.centre[0] < sp.radius || sp.centre[0] > s.box_x - sp.radius;
  }
  EXPECT_GT(crossing, 0u);  // no side walls: spheres sit across x = 0
  EXPECT_LT(settled.max_overlap, 0.01);
  // Every pair, through its nearest image, overlaps by no more than the bound.
  double worst = 0;
  for (std::size_t i = 0; i < settled.spheres.size(); ++i)
    for (std::size_t j = i + 1; j < settled.spheres.size(); ++j) {
      const Sphere &a = settled.spheres[i], &b = settled.spheres[j];
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        double d = b.centre[k] - a.centre[k];
        if (k < 2) d -= s.box_x * std::round(d / s.box_x);
        d2 += d * d;
      }
      worst = std::max(worst, (a.radius + b.radius - std::sqrt(d2)) / std::min(a.radius, b.radius));
    }
  EXPECT_LT(worst, 0.01);
  // The column porosity counts the images: against a grid count over the spheres and those of
  // their eight lateral images that reach into the column.
  const Vec3 lo = settled.column_lo, hi = settled.column_hi;
  std::vector<Sphere> images;
  for (const auto& sp : settled.spheres)
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b) {
        const Sphere im{{sp.centre[0] + a * s.box_x, sp.centre[1] + b * s.box_y, sp.centre[2]}, sp.radius};
        bool reaches = true;
        for (int k = 0; k < 3; ++k)
          reaches = reaches && im.centre[k] + im.radius > lo[k] && im.centre[k] - im.radius < hi[k];
        if (reaches) images.push_back(im);
      }
  EXPECT_NEAR(settled.porosity_column, 1.0 - gridSolidFraction(images, lo, hi, 80), 3e-3);
  // Without side walls the bed is denser than the walled one (no wall layer), and compression
  // still reaches a target below it.
  EXPECT_LT(settled.porosity_column, settledSmallBed().porosity_column);
  s.target_porosity = settled.porosity_settled - 0.02;
  const PackResult r = packSpheres(s);
  EXPECT_NEAR(r.porosity_column, s.target_porosity, s.porosity_tolerance);
  // A pair must meet through one image only: the period must exceed 2 (d_max + 0.1 d_min) = 3.4 mm.
  s.box_x = 3.5e-3;
  EXPECT_NO_THROW(spheresNeeded(s));
  s.box_x = 3.3e-3;
  EXPECT_THROW(spheresNeeded(s), std::invalid_argument);
}

TEST(SpherePack, CompressionReachesTheTargetPorosity) {
  PackSettings s = smallBed();
  // Settled, this column sits near 0.45 (see SettledBed...); ask for a clearly denser one.
  s.target_porosity = settledSmallBed().porosity_settled - 0.02;
  const PackResult r = packSpheres(s);
  const double v = solidVolumeInBox(r.spheres, r.column_lo, r.column_hi);
  const double volume = s.box_x * s.box_y * s.column_height;
  EXPECT_NEAR(1.0 - v / volume, r.porosity_column, 1e-12);
  EXPECT_NEAR(r.porosity_column, s.target_porosity, 0.005);
  EXPECT_NEAR(gridSolidFraction(r.spheres, r.column_lo, r.column_hi, 120), 1.0 - r.porosity_column, 0.01);
  EXPECT_LT(r.porosity_column, r.porosity_settled);
  EXPECT_GE(r.plate_z, r.column_hi[2]);  // the column is filled: the plate is not inside it
  EXPECT_LT(r.max_overlap_settled, 0.01);
  EXPECT_LT(r.max_overlap, 0.01);
  for (const auto& sp : r.spheres) EXPECT_LE(sp.centre[2] + sp.radius, r.plate_z + 0.01 * sp.radius);
}

TEST(SpherePack, SameSeedSameSpheresOtherSeedOthers) {
  PackSettings s = smallBed();
  s.count = 60;
  s.column_height = 1.5e-3;
  const PackResult a = packSpheres(s), b = packSpheres(s);
  ASSERT_EQ(a.spheres.size(), b.spheres.size());
  for (std::size_t i = 0; i < a.spheres.size(); ++i) {
    EXPECT_EQ(a.spheres[i].radius, b.spheres[i].radius);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.spheres[i].centre[k], b.spheres[i].centre[k]);
  }
  s.seed += 1;
  const PackResult c = packSpheres(s);
  int differ = 0;
  for (std::size_t i = 0; i < a.spheres.size(); ++i) differ += a.spheres[i].centre[0] != c.spheres[i].centre[0];
  EXPECT_GT(differ, 50);
}

TEST(SpherePack, UnreachableTargetsThrowPackError) {
  // The paper's 400 spheres hold too little solid for a 17.5 mm column at 0.45 (seed 1): said at once.
  PackSettings few;
  try {
    packSpheres(few);
    ADD_FAILURE() << "no PackError";
  } catch (const PackError& e) {
    EXPECT_NE(std::string(e.what()).find("more spheres: about"), std::string::npos) << e.what();
  }
  // A settled bed denser than the target cannot be loosened by a plate.
  PackSettings dense = smallBed();
  dense.count = 60;
  dense.column_height = 1.5e-3;
  dense.target_porosity = 0.75;
  try {
    packSpheres(dense);
    ADD_FAILURE() << "no PackError";
  } catch (const PackError& e) {
    EXPECT_NE(std::string(e.what()).find("already denser"), std::string::npos) << e.what();
  }
  // A column taller than the bed.
  PackSettings tall = dense;
  tall.target_porosity = 0.0;
  tall.column_height = 6e-3;
  EXPECT_THROW(packSpheres(tall), PackError);
}

TEST(SpherePack, BadSettingsNameTheParameter) {
  auto expectBad = [](PackSettings s, const std::string& name) {
    try {
      packSpheres(s);
      ADD_FAILURE() << name << ": no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  PackSettings s;
  s.count = 0;
  expectBad(s, "count");
  s = {};
  s.d_min = 2e-3;
  s.d_max = 1e-3;
  expectBad(s, "d_max");
  s = {};
  s.d_min = -1;
  expectBad(s, "d_min");
  s = {};
  s.target_porosity = 1.2;
  expectBad(s, "target_porosity");
  s = {};
  s.distribution = "gaussian";
  expectBad(s, "distribution");
  s = {};
  s.restitution = 0;
  expectBad(s, "restitution");
  s = {};
  s.box_x = 2e-3;
  expectBad(s, "box_x");
  s = {};
  s.friction = -0.1;
  expectBad(s, "friction");
}

TEST(SpherePack, CsvHoldsEverySphereAndTheStatistics) {
  const PackSettings s = smallBed();
  const PackResult& r = settledSmallBed();
  const std::string path = std::string(PORESPH_TEST_TMPDIR) + "/spheres.csv";
  writeSpheresCsv(path, r, s);
  std::ifstream in(path);
  std::string line;
  int comments = 0, rows = 0;
  bool header = false;
  double x, y, z, rad;
  char c1, c2, c3;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) {
      ++comments;
      continue;
    }
    if (line == "x,y,z,radius") {
      header = true;
      continue;
    }
    std::istringstream ls(line);
    ASSERT_TRUE(ls >> x >> c1 >> y >> c2 >> z >> c3 >> rad) << line;
    EXPECT_EQ(x, r.spheres[rows].centre[0]);  // 17 digits: exact round trip
    EXPECT_EQ(rad, r.spheres[rows].radius);
    ++rows;
  }
  EXPECT_TRUE(header);
  EXPECT_GE(comments, 3);
  EXPECT_EQ(rows, s.count);
  EXPECT_THROW(writeSpheresCsv("/nonexistent-dir/x.csv", r, s), std::runtime_error);
}

TEST(SpherePack, DiameterDistributions) {
  PackSettings s;  // paper range 1.0-2.5 mm: fewer large spheres under volume-uniform and lognormal
  s.distribution = "uniform";
  const int uniform = spheresNeeded(s);
  s.distribution = "lognormal";
  const int lognormal = spheresNeeded(s);
  s.distribution = "volume-uniform";
  const int volume_uniform = spheresNeeded(s);
  EXPECT_EQ(uniform, 480);  // docs/DEM.md: (0.55 x 12 x 12 x 17.5 + top layer) / (pi/6 <d^3>)
  EXPECT_GT(lognormal, uniform);
  EXPECT_GT(volume_uniform, lognormal);

  // Drawn diameters stay in range; the number-median follows the distribution.
  PackSettings small = smallBed();
  small.count = 60;
  small.column_height = 1.5e-3;
  small.d_max = 2.5e-3;
  small.box_x = small.box_y = 8e-3;
  auto median = [&](const std::string& name) {
    small.distribution = name;
    const PackResult r = packSpheres(small);
    std::vector<double> d;
    for (const auto& sp : r.spheres) {
      EXPECT_GE(2 * sp.radius, small.d_min * (1 - 1e-12));
      EXPECT_LE(2 * sp.radius, small.d_max * (1 + 1e-12));
      d.push_back(2 * sp.radius);
    }
    std::sort(d.begin(), d.end());
    return d[d.size() / 2];
  };
  const double mu = median("uniform"), mv = median("volume-uniform");
  EXPECT_NEAR(mu, 1.75e-3, 0.3e-3);  // uniform: median at mid-range
  EXPECT_NEAR(mv, 1.0e-3 * std::sqrt(2.0 / (1.0 + 0.16)), 0.15e-3);  // d^-3 density: median 1.31 mm
}
