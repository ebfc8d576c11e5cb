// mkmedium end to end: the paper's 2-D case, plate media read back and accepted by the solver,
// determinism through the file, the optional outputs, and every kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include <unistd.h>

#include "poresph/connectivity.hpp"
#include "poresph/medium_file.hpp"
#include "poresph/steady.hpp"
#include "poresph/tensor.hpp"
#include "poresph/version.hpp"
#include "write_test_tiff.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int status = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string tmp(const std::string& name) {
  fs::create_directories(CLI_TMPDIR);
  return std::string(CLI_TMPDIR) + "/" + name;
}

// Capture files named by process: ctest runs the cases as parallel processes.
Result mkmedium(const std::string& args) {
  const std::string pid = std::to_string(getpid());
  const std::string out = tmp("stdout_" + pid + ".txt"), err = tmp("stderr_" + pid + ".txt");
  const std::string cmd = std::string(MKMEDIUM_EXE) + " " + args + " >" + out + " 2>" + err;
  const int raw = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

std::size_t countKind(const poresph::ParticleSet& p, poresph::Kind k) {
  return std::size_t(std::count(p.kind.begin(), p.kind.end(), k));
}

std::vector<std::array<double, 4>> sorted(const poresph::ParticleSet& p) {
  std::vector<std::array<double, 4>> v;
  for (std::size_t i = 0; i < p.size(); ++i)
    v.push_back({double(p.kind[i]), p.position[i][0], p.position[i][1], p.position[i][2]});
  std::sort(v.begin(), v.end());
  return v;
}

const std::string kSmallPlates = "--plates --size 4mm,4mm,6mm --porosity 0.45 ";

}  // namespace

TEST(MkmediumCli, PaperTwoDimensionalInlineCase) {
  const std::string path = tmp("inline2d.vdb");
  fs::remove(path);
  const Result r = mkmedium("--inline -o " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("9,344 fluid"), std::string::npos) << r.out;
  const poresph::Medium m = poresph::readMedium(path);
  EXPECT_EQ(m.particles.dim, 2);
  EXPECT_EQ(m.particles.axis, 1);
  EXPECT_EQ(countKind(m.particles, poresph::Kind::Fluid), 9344u);
  EXPECT_EQ(countKind(m.particles, poresph::Kind::Inlet), 360u);
  EXPECT_NEAR(m.info.porosity, 0.649, 0.0005);
  EXPECT_EQ(m.info.generator, "mkmedium");
  const auto params = nlohmann::json::parse(m.info.generator_params);
  EXPECT_EQ(params.at("mode"), "inline");
  EXPECT_DOUBLE_EQ(params.at("inline").at("radius").get<double>(), 1e-3);
  EXPECT_DOUBLE_EQ(params.at("dx").get<double>(), 1e-4);
}

TEST(MkmediumCli, PlateMediumIsReadAndAcceptedBySolver) {
  for (const char* angle : {"0", "45", "90"}) {
    const std::string path = tmp(std::string("plates") + angle + ".vdb");
    // 8 x 8 x 10 mm: one plate is under 0.005 of the column, so the target is met to 0.005.
    const Result r = mkmedium("--plates --size 8mm,8mm,10mm --angle " + std::string(angle) + " --seed 4 -q -o " + path);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.out.empty());  // --quiet
    const poresph::Medium m = poresph::readMedium(path);
    EXPECT_NEAR(m.info.porosity, 0.45, 0.005) << angle;
    EXPECT_TRUE(m.info.flood_filled);
    EXPECT_EQ(m.info.seed, 4u);
    const poresph::Connectivity c = poresph::findConnectivity(m.particles, m.particles.dx);
    EXPECT_EQ(c.closed_count, 0u);
    EXPECT_TRUE(c.spans);
    EXPECT_NEAR(m.info.porosity_open, double(countKind(m.particles, poresph::Kind::Fluid)) / m.solid.sites(), 1e-12);
    const auto params = nlohmann::json::parse(m.info.generator_params);
    EXPECT_DOUBLE_EQ(params.at("plates").at("angle_deg").get<double>(), std::stod(angle));
    EXPECT_EQ(params.at("plates").at("spin_deg"), "random");
  }
}

TEST(MkmediumCli, SphereColumnIsVoxelisedOnTarget) {
  // A small DEM bed (150 spheres of 1.0-1.6 mm in a 6 mm box, 4 mm column; about 5 s): the
  // voxelised column meets the target porosity, the voxel and exact porosities agree, the sphere
  // list is written beside the medium, and the solver accepts the result.
  const std::string path = tmp("spheres.vdb"), csv = tmp("spheres.spheres.csv");
  fs::remove(csv);
  const Result r = mkmedium("--spheres --sphere-count 150 --diameter 1mm:1.6mm --size 6mm,6mm,4mm --porosity 0.49 "
                            "--dx 0.1mm -q -o " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  const poresph::Medium m = poresph::readMedium(path);
  EXPECT_NEAR(m.info.porosity, 0.49, 0.005);
  const auto params = nlohmann::json::parse(m.info.generator_params);
  EXPECT_NEAR(params.at("spheres").at("porosity_column").get<double>(), m.info.porosity, 0.003);
  EXPECT_EQ(params.at("spheres").at("count").get<int>(), 150);
  const std::string list = slurp(csv);
  std::size_t rows = 0;
  std::istringstream lines(list);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] != '#') ++rows;
  EXPECT_GE(rows, 150u);  // the spheres (and at most a column-name line)
  EXPECT_LE(rows, 151u);
  const poresph::Connectivity c = poresph::findConnectivity(m.particles, m.particles.dx);
  EXPECT_EQ(c.closed_count, 0u);
  EXPECT_TRUE(c.spans);
}

TEST(MkmediumCli, SameSeedSameFileContentsDifferentSeedDifferent) {
  const std::string a = tmp("seed_a.vdb"), b = tmp("seed_b.vdb"), c = tmp("seed_c.vdb");
  ASSERT_EQ(mkmedium(kSmallPlates + "--seed 8 -q -o " + a).status, 0);
  ASSERT_EQ(mkmedium(kSmallPlates + "--seed 8 -q -o " + b).status, 0);
  ASSERT_EQ(mkmedium(kSmallPlates + "--seed 9 -q -o " + c).status, 0);
  const poresph::Medium ma = poresph::readMedium(a), mb = poresph::readMedium(b), mc = poresph::readMedium(c);
  EXPECT_EQ(ma.solid.solid, mb.solid.solid);
  EXPECT_EQ(sorted(ma.particles), sorted(mb.particles));
  EXPECT_NE(ma.solid.solid, mc.solid.solid);
}

TEST(MkmediumCli, KeepClosedStlAndPreview) {
  const std::string path = tmp("extras.vdb"), stl = tmp("extras.stl"), png = tmp("extras.png");
  fs::remove(stl);
  fs::remove(png);
  const Result r = mkmedium(kSmallPlates + "--keep-closed --stl " + stl + " --preview " + png + " -o " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(poresph::readMedium(path).info.flood_filled);
  EXPECT_GT(fs::file_size(stl), 84u);
  EXPECT_EQ(slurp(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

class BadInput : public ::testing::TestWithParam<const char*> {};

TEST_P(BadInput, OneStderrLineExitTwoNothingWritten) {
  // One output path per case: ctest runs the cases in parallel, and a case that writes and then
  // removes a temporary must not be seen by another.
  std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::replace(name.begin(), name.end(), '/', '_');
  const std::string path = tmp("bad_" + name + ".vdb");
  fs::remove(path);
  std::string args = GetParam();
  if (args.find("-o ") == std::string::npos) args += " -o " + path;
  const Result r = mkmedium(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("mkmedium: ", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(path)) << args;
  EXPECT_FALSE(fs::exists(path + ".tmp")) << args;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadInput,
    ::testing::Values("--plates --size 4mm,4mm,6mm --angle 91",                  // angle outside [0, 90]
                      "--plates --size 4mm,4mm,6mm --angle -5",
                      "--plates --size 4mm,4mm,6mm --porosity 0",                // porosity outside (0, 1)
                      "--plates --size 4mm,4mm,6mm --porosity 1.5",
                      "--plates --size 4mm,4mm,6mm --plate-length 3mm:2mm",      // min > max
                      "--plates --size 4mm,4mm,6mm --plate-thickness 0.8mm:0.4mm",
                      "--spheres --diameter 2.5mm:1mm",
                      "--plates --size 4mm,4mm,6mm --max-count 5",               // unreachable porosity
                      "--inline --porosity 0.1",                                 // circles would overlap
                      "--spheres --sphere-count 20 --size 12mm,12mm,17.5mm",     // too few spheres
                      "--plates --size 4mm,4mm,6mm --dx 0.5mm",                  // dx too coarse
                      "--inline --dx 2.5mm",
                      "--inline --radius 0",                                     // said "use dx <= 0 mm"
                      "--plates --size 4mm,4mm,6mm -o /nonexistent-dir/m.vdb",   // unwritable output
                      "--plates --size 4mm,4mm,6mm -o /tmp",                     // output is a directory
                      "--plates --size 4mm,4mm,6mm --stl /nonexistent-dir/s.stl",
                      "--size 4mm,4mm,6mm",                                      // no mode
                      "--plates --inline",                                       // two modes
                      "--inline --angle 30",                                     // option of another mode
                      "--plates --dx 0.2furlong",                                // bad unit
                      "--plates --dx 0",                                         // typed 0: not the default
                      "--plates --dx 1um",                                       // 3.7e11 sites: refused up front
                      "--plates --size ''",                                      // typed empty: not the default
                      "--plates --size 4mm,4mm,6mm -o /tmp/poresph_same.vdb --stl /tmp/./poresph_same.vdb",
                      "--plates --size 4mm,4mm",                                 // 2 extents for 3-D
                      "--plates --azimuth sideways",
                      "--plates --size 4mm,4mm,6mm --periodic foo",              // not none, lateral, all
                      "--plates --size 4mm,4mm,6mm --periodic ''",
                      "--inline --periodic xy",
                      "--spheres --periodic all",                                // DEM has a floor and a plate
                      "--plates --bogus",
                      "--spheres --sphere-count 100000000",                      // months of DEM: refused up front
                      "--spheres --porosity 0.15",                               // below random close packing
                      "--inline --subvoxel maybe"));                             // not on or off

// Hopeless or unreachable sphere columns are refused before the DEM runs, saying what is accepted.
TEST(MkmediumCli, HopelessSphereColumnsAreRefusedUpFront) {
  const std::string path = tmp("hopeless_spheres.vdb");
  struct Case {
    const char* args;
    const char* says;
  };
  for (const Case& c : {Case{"--spheres --sphere-count 100000000", "accepted range 1 to 1000000"},
                        Case{"--spheres --sphere-count 1e8", "--sphere-count = 1e8: not an integer"},
                        Case{"--spheres --porosity 0.15", "ask for a target of at least 0.3"}}) {
    const auto t0 = std::chrono::steady_clock::now();
    const Result r = mkmedium(std::string(c.args) + " -o " + path);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0) << c.args;
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path));
  }
}

TEST(MkmediumCli, FullyPeriodicSpheresAreRefusedWithTheReason) {
  const std::string path = tmp("periodic_spheres.vdb");
  fs::remove(path);
  const Result r = mkmedium("--spheres --periodic all -o " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "mkmedium: --periodic all is not available for --spheres (the DEM column has a floor and a plate): "
                   "use lateral\n");
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(tmp("periodic_spheres.spheres.csv")));
}

TEST(MkmediumCli, LaterallyPeriodicSphereColumnIsOnTarget) {
  // The small DEM bed of SphereColumnIsVoxelisedOnTarget with periodic sides: no wall layer, so a
  // denser target; the spheres crossing a side are voxelised on both.
  const std::string path = tmp("spheres_periodic.vdb");
  const Result r = mkmedium("--spheres --sphere-count 150 --diameter 1mm:1.6mm --size 6mm,6mm,4mm --porosity 0.42 "
                            "--dx 0.1mm --periodic lateral -q -o " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  const poresph::Medium m = poresph::readMedium(path);
  EXPECT_EQ(m.particles.periodic, (std::array<bool, 3>{true, true, false}));
  EXPECT_NEAR(m.info.porosity, 0.42, 0.005);
  const auto params = nlohmann::json::parse(m.info.generator_params);
  EXPECT_EQ(params.at("periodic"), "lateral");
  EXPECT_TRUE(params.at("spheres").at("periodic_sides").get<bool>());
  EXPECT_NEAR(params.at("spheres").at("porosity_column").get<double>(), m.info.porosity, 0.003);
}

TEST(MkmediumCli, PeriodicAxesAreRecordedAndBoundaryLayersKept) {
  struct Case {
    std::string args;
    std::array<bool, 3> axes;
    const char* name;
  };
  const std::vector<Case> cases = {
      {"--plates --size 8mm,8mm,10mm --angle 45", {false, false, false}, "none"},
      {"--plates --size 8mm,8mm,10mm --angle 45 --periodic lateral", {true, true, false}, "lateral"},
      {"--plates --size 8mm,8mm,10mm --angle 45 --periodic all", {true, true, true}, "all"},
      {"--inline --periodic lateral", {true, false, false}, "lateral"},
      {"--inline --periodic all", {true, true, false}, "all"},
      {"--inline --dim 3 --size 6mm,6mm,6mm --periodic lateral", {true, true, false}, "lateral"}};
  for (const Case& c : cases) {
    const std::string path = tmp(std::string("periodic_") + c.name + ".vdb");
    const Result r = mkmedium(c.args + " -o " + path);
    ASSERT_EQ(r.status, 0) << c.args << "\n" << r.err;
    const bool any = c.axes[0] || c.axes[1] || c.axes[2];
    EXPECT_EQ(r.out.find("periodic along") != std::string::npos, any) << r.out;
    const poresph::Medium m = poresph::readMedium(path);
    EXPECT_EQ(m.particles.periodic, c.axes) << c.args;
    const auto params = nlohmann::json::parse(m.info.generator_params);
    EXPECT_EQ(params.at("periodic"), c.name) << c.args;
    // Three boundary layers at each end whatever is periodic.
    const std::size_t cross = m.solid.sites() / std::size_t(m.solid.dims[m.particles.axis]);
    EXPECT_EQ(countKind(m.particles, poresph::Kind::Inlet), 3 * cross) << c.args;
    EXPECT_EQ(countKind(m.particles, poresph::Kind::Outlet), 3 * cross) << c.args;
    if (params.at("mode") == "plates") EXPECT_NEAR(m.info.porosity, 0.45, 0.005) << c.args;
  }
}

TEST(MkmediumCli, PeriodicCircleCrossingAFaceReappearsOnTheOppositeFace) {
  // 11 x 8.5 mm is not a whole number of 3 mm pitches: the circles centred at x = 10.5 mm and at
  // y = 7.5 mm (radius 1.2 mm) cross the faces x = L and y = L. Wrapped along x, the first covers
  // site (0, 15), 0.55 mm from its image at x = -0.5 mm; clipped, that site is 1.45 mm from the
  // nearest centre. Along y (the gradient axis) only --periodic all wraps the second, onto site
  // (15, 0), 1.05 mm from its image at y = -1 mm.
  const std::string clipped = tmp("seam_clipped.vdb"), lateral = tmp("seam_lateral.vdb"), all = tmp("seam_all.vdb");
  const std::string args = "--inline --size 11mm,8.5mm --radius 1.2mm -q -o ";
  ASSERT_EQ(mkmedium(args + clipped).status, 0);
  const Result r = mkmedium(args + lateral + " --periodic lateral");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("periodic along x, the column (11 mm) is not a whole number of pitches"), std::string::npos)
      << r.err;  // the seam is said
  ASSERT_EQ(mkmedium(args + all + " --periodic all").status, 0);
  const poresph::SolidMask c = poresph::readMedium(clipped).solid, l = poresph::readMedium(lateral).solid,
                           a = poresph::readMedium(all).solid;
  EXPECT_FALSE(c.solid[c.index(0, 15, 0)]);
  EXPECT_TRUE(l.solid[l.index(0, 15, 0)]);
  EXPECT_TRUE(a.solid[a.index(0, 15, 0)]);
  EXPECT_TRUE(l.solid[l.index(15, 84, 0)]);  // inside the circle at y = 7.5 mm
  EXPECT_FALSE(l.solid[l.index(15, 0, 0)]);  // lateral: clipped at y = L
  EXPECT_TRUE(a.solid[a.index(15, 0, 0)]);   // all: wrapped
}

namespace {

// A NumPy .npy file of the given dtype and shape; `value(x, y, z)` writes each sample's bytes.
void writeNpy(const std::string& path, const std::string& descr, bool fortran, const std::array<int, 3>& n,
              const std::function<std::string(int, int, int)>& value) {
  std::string header = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': (" +
                       std::to_string(n[0]) + ", " + std::to_string(n[1]) + ", " + std::to_string(n[2]) + "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream f(path, std::ios::binary);
  f << "\x93NUMPY" << char(1) << char(0) << char(header.size() & 0xff) << char(header.size() >> 8) << header;
  // Memory order: C has the last index fastest, Fortran the first.
  const std::array<int, 3> outer = fortran ? std::array<int, 3>{n[2], n[1], n[0]} : n;
  for (int a = 0; a < outer[0]; ++a)
    for (int b = 0; b < outer[1]; ++b)
      for (int c = 0; c < outer[2]; ++c) f << (fortran ? value(c, b, a) : value(a, b, c));
}

std::string u8(int v) { return std::string(1, char(v)); }
std::string u16be(int v) { return std::string{char(v >> 8), char(v & 0xff)}; }
std::string f32(float v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

}  // namespace

// A generated medium's pore mask written as images in every supported form reads back as the same
// medium: the same solid mask and the same particles.
TEST(MkmediumCli, ImageOfAGeneratedMediumGivesTheSameMedium) {
  const std::string ref = tmp("image_ref.vdb");
  ASSERT_EQ(mkmedium(kSmallPlates + "--seed 3 -q -o " + ref).status, 0);
  const poresph::Medium m = poresph::readMedium(ref);
  const auto& d = m.solid.dims;
  auto pore = [&](int x, int y, int z) { return m.solid.solid[m.solid.index(x, y, z)] == 0; };
  const std::string dx = " --dx 0.2mm -q -o ";
  struct Case {
    std::string name, args;
    std::function<void(const std::string&)> make;
  };
  const std::vector<Case> cases = {
      {"c_u8.npy", "--pore-value 1", [&](const std::string& p) {
         writeNpy(p, "|u1", false, d, [&](int x, int y, int z) { return u8(pore(x, y, z)); });
       }},
      {"f_bool.npy", "", [&](const std::string& p) {
         writeNpy(p, "|b1", true, d, [&](int x, int y, int z) { return u8(pore(x, y, z)); });
       }},
      {"c_f4.npy", "--threshold 0.5 --pore-below", [&](const std::string& p) {
         writeNpy(p, "<f4", false, d, [&](int x, int y, int z) { return f32(pore(x, y, z) ? 0.2f : 0.8f); });
       }},
      // Image axis 0 is the column's z: --axis x makes it the gradient axis again.
      {"zfirst.npy", "--pore-value 0 --axis x", [&](const std::string& p) {
         writeNpy(p, "|u1", false, {d[2], d[0], d[1]}, [&](int a, int b, int c) { return u8(!pore(b, c, a)); });
       }},
      {"be_u16.raw", "--raw-dims " + std::to_string(d[0]) + "," + std::to_string(d[1]) + "," + std::to_string(d[2]) +
                         " --raw-type u16 --raw-endian big --pore-value 7",
       [&](const std::string& p) {
         std::ofstream f(p, std::ios::binary);
         for (int z = 0; z < d[2]; ++z)
           for (int y = 0; y < d[1]; ++y)
             for (int x = 0; x < d[0]; ++x) f << u16be(pore(x, y, z) ? 7 : 300);
       }},
  };
  for (const Case& c : cases) {
    const std::string image = tmp(c.name), out = tmp("from_" + c.name + ".vdb");
    c.make(image);
    const Result r = mkmedium("--image " + image + " " + c.args + dx + out);
    ASSERT_EQ(r.status, 0) << c.name << ": " << r.err;
    const poresph::Medium back = poresph::readMedium(out);
    EXPECT_EQ(back.solid.dims, m.solid.dims) << c.name;
    EXPECT_EQ(back.solid.solid, m.solid.solid) << c.name;
    EXPECT_EQ(sorted(back.particles), sorted(m.particles)) << c.name;
    EXPECT_NE(back.info.generator_params.find("\"image\""), std::string::npos) << c.name;
  }
  // A crop keeps the block it names.
  const std::string image = tmp("c_u8.npy"), out = tmp("cropped.vdb");
  ASSERT_EQ(mkmedium("--image " + image + " --pore-value 1 --crop 2:12,0:20,5:25" + dx + out).status, 0);
  const poresph::Medium c = poresph::readMedium(out);
  ASSERT_EQ(c.solid.dims, (std::array<int, 3>{10, 20, 20}));
  for (int z = 0; z < 20; ++z)
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 10; ++x)
        ASSERT_EQ(c.solid.solid[c.solid.index(x, y, z)], m.solid.solid[m.solid.index(x + 2, y, z + 5)]);
}

// --coarsen 2 gives the 2 x 2 x 2 block majority (ties pore) at twice the voxel size, recorded.
TEST(MkmediumCli, CoarsenedImageIsTheBlockMajorityAtTwiceTheSpacing) {
  const std::string image = tmp("coarsen.npy"), out = tmp("coarsen.vdb");
  auto pore = [](int x, int y, int z) { return (x * 7 + y * 3 + z * 5) % 4 != 0 || x == 0; };
  writeNpy(image, "|u1", true, {8, 6, 10}, [&](int x, int y, int z) { return u8(pore(x, y, z)); });
  const Result r = mkmedium("--image " + image + " --pore-value 1 --dx 0.1mm --coarsen 2 -q -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const poresph::Medium m = poresph::readMedium(out);
  ASSERT_EQ(m.solid.dims, (std::array<int, 3>{4, 3, 5}));
  EXPECT_DOUBLE_EQ(m.particles.dx, 2e-4);
  for (int z = 0; z < 5; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) {
        int n = 0;
        for (int k = 0; k < 8; ++k) n += pore(2 * x + (k & 1), 2 * y + ((k >> 1) & 1), 2 * z + (k >> 2));
        EXPECT_EQ(m.solid.solid[m.solid.index(x, y, z)], n >= 4 ? 0 : 1) << x << "," << y << "," << z;
      }
  EXPECT_NE(m.info.generator_params.find("\"coarsen\":2"), std::string::npos) << m.info.generator_params;
}

TEST(MkmediumCli, BadImageInputGivesOneLineAndWritesNothing) {
  const std::string good = tmp("bad_good.npy");
  writeNpy(good, "|u1", false, {6, 6, 8}, [](int x, int, int) { return u8(x % 2); });
  const std::string tif = tmp("bad.tif");
  std::ofstream(tif) << "II*";
  const std::string short_raw = tmp("bad_short.raw");
  std::ofstream(short_raw) << "abc";
  // TIFFs: a truncated one, RGB, a unitless resolution, a NaN, slices that disagree.
  using poresph::test::TiffLayout;
  using poresph::test::writeTestTiff;
  const std::vector<poresph::test::TiffPage> pages(4, poresph::test::TiffPage(48, 1.0));
  const std::string whole = tmp("bad_whole.tif"), cut = tmp("bad_cut.tif");
  writeTestTiff(whole, pages, 8, 6);
  std::ofstream(cut, std::ios::binary) << slurp(whole).substr(0, 250);
  TiffLayout rgb, unitless, float_layout;
  rgb.samples_per_pixel = 3;
  unitless.x_resolution = 10.0f, unitless.unit = RESUNIT_NONE;
  float_layout.bits = 32, float_layout.format = SAMPLEFORMAT_IEEEFP;
  const std::string rgb_tif = tmp("bad_rgb.tif"), unitless_tif = tmp("bad_unitless.tif"), nan_tif = tmp("bad_nan.tif");
  writeTestTiff(rgb_tif, pages, 8, 6, rgb);
  writeTestTiff(unitless_tif, pages, 8, 6, unitless);
  auto nan_pages = pages;
  nan_pages[1][3] = std::nan("");
  writeTestTiff(nan_tif, nan_pages, 8, 6, float_layout);
  const std::string stack = tmp("bad_stack");
  fs::create_directories(stack);
  writeTestTiff(stack + "/s1.tif", {pages[0]}, 8, 6);
  writeTestTiff(stack + "/s2.tif", {pages[0]}, 6, 8);
  const std::string good_stack = tmp("good_stack");
  fs::create_directories(good_stack);
  writeTestTiff(good_stack + "/s1.tif", {pages[0]}, 8, 6);
  writeTestTiff(good_stack + "/s2.tif", {pages[0]}, 8, 6);
  const std::string huge_npy = tmp("bad_huge.npy");  // a header of 2 x 10^10 voxels, no samples
  {
    std::string header = "{'descr': '|u1', 'fortran_order': False, 'shape': (100000, 100000, 2), }";
    while ((10 + header.size() + 1) % 64 != 0) header += ' ';
    std::ofstream(huge_npy, std::ios::binary) << "\x93NUMPY" << char(1) << char(0) << char(header.size() + 1) << char(0) << header << '\n';
  }
  const std::string nan_npy = tmp("bad_nan.npy"), solid_npy = tmp("bad_solid.npy");
  writeNpy(nan_npy, "<f4", false, {4, 4, 4}, [](int x, int y, int z) { return f32(x + y + z == 5 ? NAN : 0.0f); });
  writeNpy(solid_npy, "|u1", false, {4, 4, 4}, [](int, int, int) { return u8(0); });
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--image " + good + " --pore-value 1", "--dx"},
      {"--image " + good + " --dx 0.1mm", "--pore-value or --threshold"},
      {"--image " + tif + " --dx 0.1mm --pore-value 1", tif + ": not a readable TIFF"},
      {"--image " + cut + " --dx 0.1mm --pore-value 1", cut + ":"},
      {"--image " + rgb_tif + " --dx 0.1mm --pore-value 1", "samples per pixel"},
      {"--image " + unitless_tif + " --pore-value 1", "give --dx"},
      {"--image " + nan_tif + " --dx 0.1mm --threshold 0.5 --pore-above", "voxel (3, 0, 1) is NaN"},
      {"--image " + nan_npy + " --dx 0.1mm --threshold 0.5 --pore-below", "is NaN"},
      {"--image " + stack + " --dx 0.1mm --pore-value 1", stack + "/s2.tif: has 6 x 8 pixels"},
      {"--image " + solid_npy + " --dx 0.1mm --pore-value 1", "no voxel is pore"},
      {"--image " + short_raw + " --raw-dims 100000,100000,2 --dx 0.1mm --pore-value 1", "2e+10 voxels need at least 480 GB"},
      {"--image " + huge_npy + " --dx 0.1mm --pore-value 1", huge_npy + ": 2e+10 voxels need at least 480 GB"},
      {"--image " + good_stack + " --dx 0.1mm --pore-value 1 --export-image " + good_stack + "/s2.tif", "the same file as --image"},
      {"--image " + good_stack + " --dx 0.1mm --pore-value 1 --raw-type u16", "--raw-type"},
      {"--image " + good + " --dx 0.1mm --pore-value 1 --size 1mm,1mm,1mm", "--size"},
      {"--image " + good + " --dx 0.1mm --threshold 1", "--pore-below or --pore-above"},
      {"--image " + good + " --dx 0.1mm --pore-value 1 --crop 0:3,0:3", "crop"},
      {"--image " + good + " --dx 0.1mm --pore-value 1 --crop 0:9,0:3,0:3", "crop"},
      {"--image " + good + " --dx 0.1mm --pore-value 1 --axis w", "--axis"},
      {"--image " + short_raw + " --raw-dims 4,4,4 --dx 0.1mm --pore-value 1", "bytes"},
      {"--image " + short_raw + " --raw-dims 4,4,4 --raw-type u12 --dx 0.1mm --pore-value 1", "--raw-type"},
      {"--plates --pore-value 1", "--pore-value"},
      {"--image " + good + " --dx 0.1mm --pore-value 1 --coarsen 4", "not a multiple of 4"},
      {"--image " + good + " --dx 0.1mm --pore-value 1 --coarsen 0", "--coarsen"},
      {"--image " + good + " --dx 0.1mm --pore-value 1 --coarsen 2x", "--coarsen"},
      {"--plates --coarsen 2", "--coarsen"},
  };
  for (const auto& [args, expect] : cases) {
    const std::string out = tmp("bad_image_out.vdb");
    fs::remove(out);
    const Result r = mkmedium(args + " -o " + out);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

// --export-image writes the pore mask that --image reads back as the same medium (both formats),
// with the NumPy header another tool needs.
TEST(MkmediumCli, ExportedImageReadsBackAsTheSameMedium) {
  const std::string ref = tmp("export_ref.vdb"), npy = tmp("export.npy"), raw = tmp("export.raw");
  ASSERT_EQ(mkmedium(kSmallPlates + "--angle 45 --seed 5 -q -o " + ref + " --export-image " + npy).status, 0);
  ASSERT_EQ(mkmedium(kSmallPlates + "--angle 45 --seed 5 -q -o " + ref + " --export-image " + raw).status, 0);
  const poresph::Medium m = poresph::readMedium(ref);
  const std::string bytes = slurp(npy);
  ASSERT_GT(bytes.size(), 128u);
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  const std::string shape = "'shape': (" + std::to_string(m.solid.dims[0]) + ", " + std::to_string(m.solid.dims[1]) +
                            ", " + std::to_string(m.solid.dims[2]) + ")";
  EXPECT_NE(bytes.find(shape), std::string::npos) << bytes.substr(0, 128);
  EXPECT_NE(bytes.find("'descr': '|u1'"), std::string::npos);
  EXPECT_EQ(slurp(raw).size(), m.solid.solid.size());
  const std::string dims = std::to_string(m.solid.dims[0]) + "," + std::to_string(m.solid.dims[1]) + "," +
                           std::to_string(m.solid.dims[2]);
  for (const std::string& args : {"--image " + npy + " --pore-value 1", "--image " + raw + " --raw-dims " + dims + " --pore-value 1"}) {
    const std::string out = tmp("export_back.vdb");
    ASSERT_EQ(mkmedium(args + " --dx 0.2mm -q -o " + out).status, 0) << args;
    const poresph::Medium back = poresph::readMedium(out);
    EXPECT_EQ(back.solid.solid, m.solid.solid) << args;
    EXPECT_EQ(sorted(back.particles), sorted(m.particles)) << args;
  }
  const Result bad = mkmedium(kSmallPlates + "-q -o " + tmp("export_bad.vdb") + " --export-image " + tmp("x.png"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--export-image"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(tmp("export_bad.vdb")));
}

// --export-image F.tif: a multi-page 8-bit TIFF that --image reads back, without --dx, as the same
// medium at the same spacing; --dx overrides the tags and both are recorded; the description
// carries the tool, its version and the parameters. The same mask as a directory of slices and as
// a glob reads back the same too.
TEST(MkmediumCli, ExportedTiffReadsBackAsTheSameMediumAndSpacing) {
  const std::string ref = tmp("tiff_ref.vdb"), tif = tmp("tiff_export.tif");
  ASSERT_EQ(mkmedium(kSmallPlates + "--angle 45 --seed 5 -q -o " + ref + " --export-image " + tif).status, 0);
  const poresph::Medium m = poresph::readMedium(ref);
  TIFF* t = TIFFOpen(tif.c_str(), "r");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(TIFFNumberOfDirectories(t), m.solid.dims[2]);
  char* text = nullptr;
  ASSERT_TRUE(TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &text));
  const nlohmann::json d = nlohmann::json::parse(text);
  EXPECT_EQ(d["tool"], "mkmedium");
  EXPECT_FALSE(d["version"].get<std::string>().empty());
  EXPECT_EQ(d["params"]["seed"], 5);
  EXPECT_EQ(d["params"]["plates"]["angle_deg"], 45.0);
  TIFFClose(t);

  const std::string back = tmp("tiff_back.vdb");
  const Result r = mkmedium("--image " + tif + " --pore-value 1 -q -o " + back);
  ASSERT_EQ(r.status, 0) << r.err;
  const poresph::Medium b = poresph::readMedium(back);
  EXPECT_EQ(b.solid.dims, m.solid.dims);
  EXPECT_EQ(b.solid.solid, m.solid.solid);
  EXPECT_NEAR(b.solid.dx, m.solid.dx, 1e-12 * m.solid.dx);
  EXPECT_EQ(sorted(b.particles), sorted(m.particles));
  const nlohmann::json p = nlohmann::json::parse(b.info.generator_params);
  EXPECT_EQ(p["image"]["format"], "tiff");
  EXPECT_EQ(p["image"]["dx_from"], "the file's resolution tags");

  const std::string over = tmp("tiff_over.vdb");
  ASSERT_EQ(mkmedium("--image " + tif + " --pore-value 1 --dx 0.1mm -q -o " + over).status, 0);
  const poresph::Medium o = poresph::readMedium(over);
  EXPECT_NEAR(o.solid.dx, 1e-4, 1e-16);
  const nlohmann::json q = nlohmann::json::parse(o.info.generator_params);
  EXPECT_EQ(q["image"]["dx_from"], "--dx");
  EXPECT_NEAR(q["image"]["dx_in_file"].get<double>(), 2e-4, 1e-15);

  // The same voxels as numbered slices (written out of order; slice10 after slice9).
  const std::string dir = tmp("tiff_slices");
  fs::remove_all(dir);
  fs::create_directories(dir);
  poresph::test::TiffLayout l;
  l.x_resolution = 50.0f;  // 0.2 mm
  const auto& n = m.solid.dims;
  for (int z = n[2] - 1; z >= 0; --z) {
    poresph::test::TiffPage page(std::size_t(n[0] * n[1]));
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) page[std::size_t(x + n[0] * y)] = m.solid.solid[m.solid.index(x, y, z)] ? 0 : 255;
    poresph::test::writeTestTiff(dir + "/slice" + std::to_string(z + 1) + ".tif", {page}, std::uint32_t(n[0]), std::uint32_t(n[1]), l);
  }
  for (const std::string& spec : {dir, "'" + dir + "/slice*.tif'"}) {
    const std::string out = tmp("tiff_stack.vdb");
    const Result s = mkmedium("--image " + spec + " --pore-value 255 -q -o " + out);
    ASSERT_EQ(s.status, 0) << spec << ": " << s.err;
    const poresph::Medium k = poresph::readMedium(out);
    EXPECT_EQ(k.solid.solid, m.solid.solid) << spec;
    EXPECT_NEAR(k.solid.dx, m.solid.dx, 1e-12 * m.solid.dx) << spec;
  }
}

TEST(MkmediumCli, VersionPrintsTheToolVersion) {
  const Result r = mkmedium("--version");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, std::string(poresph::kVersion) + "\n");
}

// --subvoxel off (the default) is today's staircase, the same medium as no flag (every field and
// particle; the files differ only in OpenVDB's per-file UUID); on
// writes cut-cell volumes and pair apertures, the exact porosity, records the choice, and its
// steady tau is within 1 % of the exact PMM value where the staircase is 4 % high.
// Plates with --subvoxel on: the same plates (fixed --count and seed) as cut cells, stored as a
// point list with 13 pair apertures per particle; the volumes are fluid fractions of dx^3, and
// the steady tau falls well below the staircase's (RESULTS.md 5.2: the staircase reads high).
TEST(MkmediumCli, PlatesWithSubvoxelOnAreCutCellsWithApertures) {
  const std::string off = tmp("svp_off.vdb"), on = tmp("svp_on.vdb");
  const std::string args = "--plates --angle 45 --size 4mm,4mm,6mm --count 40 --seed 2 -q ";
  ASSERT_EQ(mkmedium(args + "-o " + off).status, 0);
  const Result r = mkmedium(args + "--subvoxel on -o " + on);
  ASSERT_EQ(r.status, 0) << r.err;
  const poresph::Medium a = poresph::readMedium(off), b = poresph::readMedium(on);
  EXPECT_EQ(nlohmann::json::parse(b.info.generator_params).at("subvoxel"), "on");
  ASSERT_EQ(b.particles.aperture.size(), 13 * b.particles.size());
  for (float c : b.particles.aperture) ASSERT_TRUE(c >= 0.0f && c <= 1.0f);
  const double v = std::pow(b.particles.dx, 3);
  std::size_t cut = 0;
  for (double x : b.particles.volume) {
    ASSERT_GT(x, 0.0);
    ASSERT_LE(x, v * (1 + 1e-12));
    cut += x < v * (1 - 1e-9);
  }
  EXPECT_GT(cut, countKind(b.particles, poresph::Kind::Fluid) / 20) << "few cut cells";
  EXPECT_TRUE(a.particles.aperture.empty());
  poresph::SteadySettings s;
  s.threads = 1;
  const double tau_on = poresph::solveSteady(b.particles, s).tau, tau_off = poresph::solveSteady(a.particles, s).tau;
  std::printf("plates tau_ss: staircase %.4f, sub-voxel %.4f\n", tau_off, tau_on);
  EXPECT_TRUE(std::isfinite(tau_on));
  EXPECT_LT(tau_on, tau_off);
}

// Sub-voxel media can be periodic: the 2-D circle array with periodic sides meets the exact value
// as between walls (its walls are mirror planes), and a plate medium periodic along every axis
// gives the tensor its cut cells across the cell's faces.
TEST(MkmediumCli, PeriodicSubvoxelMediaSolveWrappedAndAsATensor) {
  const std::string lateral = tmp("sv_lateral.vdb"), all = tmp("sv_all.vdb");
  ASSERT_EQ(mkmedium("--inline -q --periodic lateral --subvoxel on -o " + lateral).status, 0);
  const Result r = mkmedium("--plates --size 4mm,4mm,6mm --count 40 --seed 2 -q --periodic all --subvoxel on -o " + all);
  ASSERT_EQ(r.status, 0) << r.err;
  const poresph::Medium a = poresph::readMedium(lateral), b = poresph::readMedium(all);
  EXPECT_TRUE(a.particles.periodic[0]);
  EXPECT_FALSE(a.particles.aperture.empty());
  poresph::SteadySettings s;
  s.threads = 1;
  s.wrap = {true, false, false};
  const double pmm = 1.353975, tau = poresph::solveSteady(a.particles, s).tau;
  std::printf("circle array, periodic sides, sub-voxel: tau_ss %.5f (%+.2f %% vs PMM)\n", tau, 100 * (tau / pmm - 1));
  EXPECT_NEAR(tau / pmm, 1.0, 0.01);
  poresph::TensorSettings t;
  t.threads = 1;
  const poresph::TensorResult cell = poresph::solveTensor(b.particles, t);
  std::printf("periodic sub-voxel plates: principal tau %.4f %.4f %.4f\n", cell.principal_tau[0], cell.principal_tau[1],
              cell.principal_tau[2]);
  EXPECT_FALSE(cell.seamed);
  for (double x : cell.principal_tau) EXPECT_TRUE(x > 1.0 && std::isfinite(x)) << x;
  // Mirrored faces stay refused: no apertures are computed across a mirror.
  s.wrap = {false, false, false};
  s.mirror = {true, false, false};
  EXPECT_THROW(poresph::solveSteady(a.particles, s), std::invalid_argument);
}

TEST(MkmediumCli, SubvoxelOffIsTheStaircaseAndOnMeetsTheExactReference) {
  const std::string plain = tmp("sv_plain.vdb"), off = tmp("sv_off.vdb"), on = tmp("sv_on.vdb");
  for (const auto& f : {plain, off, on}) fs::remove(f);
  ASSERT_EQ(mkmedium("--inline -q -o " + plain).status, 0);
  ASSERT_EQ(mkmedium("--inline -q --subvoxel off -o " + off).status, 0);
  const Result r = mkmedium("--inline --subvoxel on -o " + on);
  ASSERT_EQ(r.status, 0) << r.err;
  const poresph::Medium p0 = poresph::readMedium(plain), a = poresph::readMedium(off), b = poresph::readMedium(on);
  EXPECT_EQ(p0.info.generator_params, a.info.generator_params);
  EXPECT_EQ(p0.info.porosity, a.info.porosity);
  EXPECT_EQ(p0.info.porosity_open, a.info.porosity_open);
  EXPECT_EQ(p0.solid.solid, a.solid.solid);
  EXPECT_EQ(sorted(p0.particles), sorted(a.particles));
  EXPECT_EQ(p0.particles.volume, a.particles.volume);
  EXPECT_EQ(p0.particles.diffusivity, a.particles.diffusivity);
  EXPECT_TRUE(a.particles.aperture.empty());
  EXPECT_EQ(countKind(a.particles, poresph::Kind::Fluid), 9344u);
  for (double v : a.particles.volume) EXPECT_DOUBLE_EQ(v, 1e-8);
  EXPECT_EQ(nlohmann::json::parse(a.info.generator_params).at("subvoxel"), "off");
  EXPECT_EQ(nlohmann::json::parse(b.info.generator_params).at("subvoxel"), "on");
  EXPECT_EQ(b.particles.aperture.size(), 4 * b.particles.size());
  EXPECT_GT(countKind(b.particles, poresph::Kind::Fluid), 9344u);  // cut cells whose centre is solid
  const double exact = 1.0 - 3.14159265358979323846 / 9.0;
  EXPECT_NEAR(b.info.porosity, exact, 1e-6);
  EXPECT_NEAR(b.info.porosity_open, exact, 1e-6);
  poresph::SteadySettings s;
  s.threads = 1;
  const double pmm = 1.353975;  // Perrins, McKenzie & McPhedran at n = 1 - pi/9
  const double tau_on = poresph::solveSteady(b.particles, s).tau, tau_off = poresph::solveSteady(a.particles, s).tau;
  std::printf("tau_ss: staircase %.5f (%+.2f %%), sub-voxel %.5f (%+.2f %%) against PMM %.5f\n", tau_off,
              100 * (tau_off / pmm - 1), tau_on, 100 * (tau_on / pmm - 1), pmm);
  EXPECT_NEAR(tau_on / pmm, 1.0, 0.01);
  EXPECT_GT(tau_off / pmm, 1.03);
}
