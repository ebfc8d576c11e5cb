// sphdiff end to end: a good medium gives a report, CSVs and VTK; a blocked one exits 3 with
// "connected": false; each kind of bad input gives one stderr line, exit 2 and no output file.
// Bad files are made by writing a good medium with writeMedium and tampering with it in OpenVDB.
#include <gtest/gtest.h>

#include <algorithm>
#include <openvdb/openvdb.h>
#include <openvdb/points/PointAttribute.h>
#include <openvdb/points/PointDataGrid.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "poresph/mask_particles.hpp"
#include "poresph/medium_file.hpp"
#include "run_tool.hpp"

namespace fs = std::filesystem;

namespace {

using poresph::test::RunResult;
using poresph::test::slurp;

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// A fresh directory per test, so "nothing written" can be checked by listing it.
fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(PORESPH_TEST_TMPDIR) / ("cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// env: a prefix such as "env -u NAME" or "NAME=value" for the run's environment.
RunResult sphdiff(const fs::path& dir, const std::string& args, const std::string& env = "") {
  return poresph::test::runTool(dir, env + " " + SPHDIFF_EXE + " " + args);
}

// The files in dir other than the given ones.
std::vector<std::string> otherFiles(const fs::path& dir, const std::vector<std::string>& known) {
  std::vector<std::string> extra;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (std::find(known.begin(), known.end(), n) == known.end()) extra.push_back(n);
  }
  return extra;
}

// 2-D column 20 x 40 at dx = 0.1 mm, gradient along y, a 3-site-radius solid disc in the middle;
// `blocked` adds a solid wall across it; `cavity` a closed 2 x 2 pore inside a solid block.
poresph::Medium smallMedium(bool blocked = false, bool cavity = false) {
  poresph::Medium m;
  m.solid = poresph::openMask({20, 40, 1}, 1e-4);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 20; ++i) {
      const int u = 2 * i + 1 - 20, v = 2 * j + 1 - 40;
      bool s = u * u + v * v <= 36;
      if (blocked && (j == 30 || j == 31)) s = true;
      if (cavity && i >= 2 && i < 8 && j >= 5 && j < 11) s = !(i >= 4 && i < 6 && j >= 7 && j < 9);
      if (s) m.solid.solid[m.solid.index(i, j, 0)] = 1;
    }
  m.particles = poresph::particlesFromMask(m.solid, 2, 1);
  std::size_t pore = 0;
  for (auto s : m.solid.solid) pore += s == 0;
  m.info.porosity = m.info.porosity_open = double(pore) / double(m.solid.sites());
  m.info.generator = "test_sphdiff_cli";
  m.info.generator_params = "{\"case\": \"small\"}";
  m.info.seed = 42;
  return m;
}

// Reads every grid and the file metadata, lets `edit` change them, writes the file back.
void tamper(const fs::path& path, const std::function<void(openvdb::GridPtrVec&, openvdb::MetaMap&)>& edit) {
  openvdb::initialize();
  openvdb::io::File in(path.string());
  in.open();
  openvdb::GridPtrVecPtr grids = in.getGrids();
  openvdb::MetaMap::Ptr meta = in.getMetadata();
  in.close();
  edit(*grids, *meta);
  openvdb::io::File out(path.string());
  out.write(*grids, *meta);
  out.close();
}

openvdb::points::PointDataGrid::Ptr particleGrid(openvdb::GridPtrVec& grids) {
  for (auto& g : grids)
    if (g->getName() == "particles") return openvdb::gridPtrCast<openvdb::points::PointDataGrid>(g);
  return nullptr;
}

void setFirstD(openvdb::GridPtrVec& grids, float value) {
  auto grid = particleGrid(grids);
  auto leaf = grid->tree().beginLeaf();
  const std::size_t index = leaf->attributeSet().find("D");
  ASSERT_NE(index, openvdb::points::AttributeSet::INVALID_POS) << "the medium has no D attribute";
  openvdb::points::AttributeWriteHandle<float> d(leaf->attributeArray(index));
  d.set(0, value);
}

}  // namespace

TEST(SphdiffCli, GoodMediumWritesReportCsvsAndVtk) {
  const fs::path dir = freshDir("good");
  poresph::writeMedium((dir / "medium.vdb").string(), smallMedium());
  const RunResult r = sphdiff(dir, (dir / "medium.vdb").string() + " --tv 0.02,0.05,0.1 --snapshot-tv 0.05 --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  ASSERT_EQ(r.out.rfind("tau = ", 0), 0u) << r.out;

  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "report.json"));
  for (const char* key : {"tau", "r2", "tv_chosen", "tau_steady", "porosity", "porosity_open", "d_p", "d_eff_total",
                          "n_particles", "series", "wall_seconds", "connected", "poresph_version", "command_line",
                          "date", "host", "medium", "settings"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["connected"].get<bool>());
  // The disc sits at mid-column, where the symmetric drain has no flux, and takes away storage
  // where C is highest: this medium drains slightly faster than a free column (tau just below 1).
  const double tau = j["tau"].get<double>();
  EXPECT_GT(tau, 0.8);
  EXPECT_LT(tau, 1.2);
  EXPECT_NEAR(std::stod(r.out.substr(6)), tau, 1e-5 * tau);
  EXPECT_EQ(j["series"].size(), 3u);
  EXPECT_NEAR(j["d_p"].get<double>(), 1e-9 / tau, 1e-15);
  EXPECT_NEAR(j["d_eff_total"].get<double>(), j["porosity_open"].get<double>() * 1e-9 / tau, 1e-15);
  EXPECT_GT(j["tau_steady"].get<double>(), 1.0);
  EXPECT_EQ(j["medium"]["seed"].get<std::uint64_t>(), 42u);
  EXPECT_EQ(j["medium"]["generator_params"]["case"], "small");
  EXPECT_EQ(j["n_particles"].get<std::size_t>(), smallMedium().particles.size());

  // CSVs: header plus one row per output time; profiles: one row per slice per output time.
  EXPECT_EQ(lines(slurp(dir / "report_series.csv")), 1 + 3);
  EXPECT_EQ(lines(slurp(dir / "report_profiles.csv")), 1 + 3 * 40);
  const std::string vtk = slurp(dir / "report_C_tv0.05.vtk");
  EXPECT_EQ(vtk.rfind("# vtk DataFile Version 3.0", 0), 0u);
  EXPECT_NE(vtk.find("POINTS " + std::to_string(smallMedium().particles.size()) + " double"), std::string::npos);
  EXPECT_TRUE(otherFiles(dir, {"medium.vdb", "report.json", "report_series.csv", "report_profiles.csv",
                               "report_C_tv0.05.vtk"}).empty());  // no temporaries left
}

TEST(SphdiffCli, ImplicitIntegratorsAgreeWithHeunInFewerSteps) {
  const fs::path dir = freshDir("implicit");
  poresph::writeMedium((dir / "medium.vdb").string(), smallMedium());
  auto run = [&](const std::string& name, const std::string& flags) {
    const RunResult r = sphdiff(dir, (dir / "medium.vdb").string() + " --tv 0.05,0.1 --no-steady --quiet --report " +
                                         (dir / (name + ".json")).string() + " " + flags);
    EXPECT_EQ(r.status, 0) << name << ": " << r.err;
    return nlohmann::json::parse(slurp(dir / (name + ".json")));
  };
  const nlohmann::json heun = run("heun", "");
  EXPECT_EQ(heun["transient"]["integrator"], "heun");
  EXPECT_EQ(heun["transient"]["cg_iterations"].get<long>(), 0);
  for (const char* integ : {"bdf2", "cn"}) {
    const nlohmann::json j = run(integ, std::string("--integrator ") + integ + " --dt-factor 20");
    EXPECT_EQ(j["transient"]["integrator"], integ);
    EXPECT_EQ(j["settings"]["integrator"], integ);
    EXPECT_GT(j["transient"]["cg_iterations"].get<long>(), 0);
    EXPECT_LE(j["transient"]["steps"].get<long>() * 19, heun["transient"]["steps"].get<long>());
    EXPECT_NEAR(j["tau"].get<double>(), heun["tau"].get<double>(), 0.005 * heun["tau"].get<double>()) << integ;
  }
}

TEST(SphdiffCli, BlockedMediumReportsNotConnected) {
  const fs::path dir = freshDir("blocked");
  poresph::writeMedium((dir / "medium.vdb").string(), smallMedium(true));
  const RunResult r = sphdiff(dir, (dir / "medium.vdb").string() + " --tv 0.05 --report " + (dir / "out.json").string());
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("no open path"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("tau = inf"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "out.json"));
  EXPECT_FALSE(j["connected"].get<bool>());
  EXPECT_TRUE(j["tau"].is_null());
  EXPECT_TRUE(j["tau_steady"].is_null());
  EXPECT_EQ(j["d_p"].get<double>(), 0.0);
  EXPECT_TRUE(j["series"].empty());
  EXPECT_EQ(slurp(dir / "out.json").find("NaN"), std::string::npos);
}

// Each case: how to spoil the medium (or the flags), and the word the error line must contain.
struct BadCase {
  std::string name, args, expect;
  std::function<void(const fs::path&)> make;
};

TEST(SphdiffCli, BadInputGivesOneLineExitTwoAndWritesNothing) {
  auto good = [](const fs::path& p) { poresph::writeMedium(p.string(), smallMedium()); };
  auto heterogeneous = [](const fs::path& p) {
    poresph::Medium m = smallMedium();
    m.particles.diffusivity[5] = 0.5;  // makes the writer store the D attribute
    poresph::writeMedium(p.string(), m);
  };
  const std::vector<BadCase> cases = {
      {"missing", "", "no such file", [](const fs::path&) {}},
      {"nogrids", "", "grid", [&](const fs::path& p) {
         good(p);
         tamper(p, [](openvdb::GridPtrVec& g, openvdb::MetaMap&) { g.clear(); });
       }},
      {"schema99", "", "schema version 99", [&](const fs::path& p) {
         good(p);
         tamper(p, [](openvdb::GridPtrVec&, openvdb::MetaMap& m) {
           m.removeMeta("poresph_schema_version");
           m.insertMeta("poresph_schema_version", openvdb::Int32Metadata(99));
         });
       }},
      {"kindfloat", "", "kind", [&](const fs::path& p) {
         heterogeneous(p);
         tamper(p, [](openvdb::GridPtrVec& g, openvdb::MetaMap&) {
           auto grid = particleGrid(g);
           openvdb::points::dropAttribute(grid->tree(), "kind");
           openvdb::points::appendAttribute<float>(grid->tree(), "kind");
         });
       }},
      {"noparticles", "", "particles", [&](const fs::path& p) {
         heterogeneous(p);
         tamper(p, [](openvdb::GridPtrVec& g, openvdb::MetaMap&) {
           auto old = particleGrid(g);
           auto empty = openvdb::points::PointDataGrid::create();
           empty->setName("particles");
           empty->setTransform(old->transform().copy());
           for (auto& grid : g)
             if (grid->getName() == "particles") grid = empty;
         });
       }},
      {"nanD", "", "D", [&](const fs::path& p) {
         heterogeneous(p);
         tamper(p, [](openvdb::GridPtrVec& g, openvdb::MetaMap&) { setFirstD(g, std::nanf("")); });
       }},
      {"negativeD", "", "D", [&](const fs::path& p) {
         heterogeneous(p);
         tamper(p, [](openvdb::GridPtrVec& g, openvdb::MetaMap&) { setFirstD(g, -1.0f); });
       }},
      {"beta", "--beta 0.2", "beta", good},
      {"De", "--De -1e-9", "D_e", good},
      {"integrator", "--integrator rk4", "--integrator", good},
      {"dtheun", "--dt 5", "dt", good},
      {"sptheun", "--steps-per-tv 100", "--steps-per-tv", good},
      {"dtfactor", "--integrator bdf2 --dt-factor -2", "dt_factor", good},
      {"stepspertv", "--integrator cn --steps-per-tv 0", "steps_per_tv", good},
      {"terms", "--terms 0", "terms", good},
      {"termshuge", "--terms 2e9", "--terms = 2e9: not an integer", good},
      {"termsfloat", "--terms 2.5", "--terms = 2.5: not an integer", good},
      {"betanotnumber", "--beta fast", "--beta = fast: not a number", good},
      {"reportdevicenoprefix", "--report /dev/null", "give --csv-prefix", good},
      {"hfactorhuge", "--h-factor 1e6", "h_factor", good},
      {"tvrange", "--tv-range 0.2:0.1:0.02", "--tv-range", good},
      {"tvlist", "--tv 0.1,abc", "--tv", good},
      // Typed values that used to become the defaults, or a wrong tau with exit 0.
      {"betazero", "--beta 0", "--beta", good},
      {"dtzero", "--integrator bdf2 --dt 0", "--dt", good},
      {"tauatzero", "--tau-at 0", "--tau-at", good},
      {"reportempty", "--report ''", "--report", good},
      {"prefixempty", "--csv-prefix ' '", "--csv-prefix", good},
      {"cgtolerance", "--integrator bdf2 --cg-tolerance 2", "cg_tolerance", good},
      {"dttiny", "--integrator bdf2 --dt 1e-30", "steps", good},
      // Outputs that would overwrite the medium or each other.
      {"reportismedium", "--report {dir}/medium.vdb", "the same file as the medium", good},
      {"csvisreport", "--report {dir}/x_series.csv --csv-prefix {dir}/x", "the same file as --report", good},
      {"reportisdir", "--report {dir}/sub --csv-prefix {dir}/x", "is a directory", [&](const fs::path& p) {
         good(p);
         fs::create_directories(p.parent_path() / "sub");
       }},
      {"profilesisdir", "--report {dir}/sub/x.json", "is a directory", [&](const fs::path& p) {
         good(p);
         fs::create_directories(p.parent_path() / "sub" / "x_profiles.csv");
       }},
      {"reportnotutf8", "--report \"$(printf '{dir}/\\377.json')\"", "UTF-8", good},
      // Periodic faces where they cannot apply.
      {"steadyonlytv", "--steady-only", "--steady-only runs none", good},
      {"snapshotformat", "--snapshot-format npy", "--snapshot-format applies with --snapshot-tv", good},
      {"snapshotformatbad", "--snapshot-tv 0.02 --snapshot-format png", "--snapshot-format", good},
      {"steadyonlynosteady", "--steady-only --no-steady", "nothing to compute", good},
      {"tensornotperiodic", "--tensor", "--tensor needs a medium periodic along every axis", good},
      {"lateralbad", "--lateral sideways", "--lateral", good},
      {"lateralempty", "--lateral ''", "--lateral", good},
      {"floodfilled", "", "flood_filled", [](const fs::path& p) {
         poresph::Medium m = smallMedium(false, true);
         m.info.flood_filled = true;
         poresph::writeMedium(p.string(), m);
       }},
  };
  for (const BadCase& c : cases) {
    const fs::path dir = freshDir("bad_" + c.name);
    const fs::path medium = dir / "medium.vdb";
    c.make(medium);
    std::string args = c.args;  // {dir}: the case's own directory
    for (std::size_t at; (at = args.find("{dir}")) != std::string::npos;) args.replace(at, 5, dir.string());
    const RunResult r = sphdiff(dir, medium.string() + " --tv 0.02,0.05 " + args);
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(r.out, "") << c.name;
    EXPECT_TRUE(otherFiles(dir, {"medium.vdb", "sub"}).empty()) << c.name << ": wrote output";
  }
}

// A report path that is a symlink updates the link's target and keeps the link; a device node is
// written through, not replaced by a renamed temporary.
TEST(SphdiffCli, ReportThroughSymlinkAndToDevNull) {
  const fs::path dir = freshDir("report_targets");
  const fs::path medium = dir / "medium.vdb";
  poresph::writeMedium(medium.string(), smallMedium());
  { std::ofstream(dir / "real.json") << "old"; }
  fs::create_symlink("real.json", dir / "link.json");
  RunResult r = sphdiff(dir, medium.string() + " --tv 0.02,0.05 --quiet --report " + (dir / "link.json").string() +
                                 " --csv-prefix " + (dir / "a").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "link.json"));
  EXPECT_TRUE(nlohmann::json::parse(slurp(dir / "real.json")).contains("tau"));
  r = sphdiff(dir, medium.string() + " --tv 0.02,0.05 --quiet --report /dev/null --csv-prefix " + (dir / "b").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_TRUE(otherFiles(dir, {"medium.vdb", "real.json", "link.json", "a_series.csv", "a_profiles.csv", "b_series.csv",
                               "b_profiles.csv"}).empty());
}

// Damaged files (the reader's own fuzz test is test_medium_fuzz): sphdiff refuses each with one
// line and exit 2 within a bounded time, never a signal, and writes nothing.
TEST(SphdiffCli, DamagedMediumIsRefusedInOneLineWithinSeconds) {
  const fs::path dir = freshDir("damaged");
  const fs::path medium = dir / "medium.vdb";
  // Both ways of storing the particles: the lattice medium's fluid mask, and a point list (D varies).
  poresph::Medium listed = smallMedium();
  listed.particles.diffusivity[5] = 0.5;
  std::vector<std::string> cases;
  struct Stored {
    poresph::Medium medium;
    std::vector<const char*> fields;  // names whose length field is overwritten
    bool lattice;
  };
  for (const auto& [m, fields, lattice] : {Stored{smallMedium(), {"generator_params", "lattice_dims", "fluid"}, true},
                                           Stored{listed, {"particles", "kind"}, false}}) {
    poresph::writeMedium(medium.string(), m);
    const std::string good = slurp(medium);
    // The last bytes of a lattice file hold no site (test_medium_file: such a cut reads as the same
    // medium), so its cuts stop at 90 %.
    for (double keep : {0.1, 0.5, 0.9, 0.999})
      if (keep < 0.95 || !lattice) cases.push_back(good.substr(0, std::size_t(keep * good.size())));
    for (const char* field : fields) {
      std::string bad = good;
      const std::size_t at = bad.find(field);
      ASSERT_NE(at, std::string::npos) << field;
      const std::uint32_t huge = 0x7ffffff0u;
      std::memcpy(&bad[at - 4], &huge, 4);  // the length field before the name
      cases.push_back(bad);
    }
  }
  for (std::size_t c = 0; c < cases.size(); ++c) {
    { std::ofstream(medium, std::ios::binary | std::ios::trunc) << cases[c]; }
    const RunResult r = sphdiff(dir, medium.string() + " --tv 0.02,0.05 --report " + (dir / "r.json").string(),
                                "timeout -s KILL 30");
    EXPECT_EQ(r.status, 2) << "case " << c << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << "case " << c << ": " << r.err;
    EXPECT_LE(r.err.size(), medium.string().size() + 290u) << "case " << c;  // the path, then at most about 270
    EXPECT_NE(r.err.find(medium.string()), std::string::npos) << "case " << c << ": " << r.err;
    EXPECT_TRUE(otherFiles(dir, {"medium.vdb"}).empty()) << "case " << c << ": wrote output";
  }
}

// A medium periodic along x and y (the disc does not cross a face, so the pattern tiles): the
// lateral faces default to periodic, the tensor is reported, and walls give another steady tau.
TEST(SphdiffCli, PeriodicMediumReportsTheTensorAndItsLateralFaces) {
  const fs::path dir = freshDir("periodic");
  poresph::Medium m = smallMedium();
  m.particles.periodic = {true, true, false};
  poresph::writeMedium((dir / "medium.vdb").string(), m);
  const RunResult r = sphdiff(dir, (dir / "medium.vdb").string() + " --tv 0.05,0.1 --tensor --integrator bdf2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir / "report.json"));
  EXPECT_EQ(j["settings"]["lateral"], "periodic");
  EXPECT_EQ(j["settings"]["lateral_seamed"], false);
  EXPECT_EQ(j["medium"]["periodic_axes"], "xy");
  const auto& t = j["tensor"];
  ASSERT_TRUE(t.is_object());
  EXPECT_EQ(t["seamed"], false);
  ASSERT_EQ(t["d_p"].size(), 2u);
  // The disc is symmetric under x -> -x about its centre: no off-diagonal term.
  EXPECT_NEAR(t["d_p"][0][1].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(t["symmetry_defect"].get<double>(), 0.0, 1e-8);
  // The periodic column (two cells long) reads the open-sided tau_yy up to its ends.
  const double periodic_ss = j["tau_steady"], open_sided = t["open_sided_tau"][1];
  EXPECT_NEAR(periodic_ss, open_sided, 0.03 * open_sided);
  EXPECT_NE(r.out.find("principal tau"), std::string::npos) << r.out;

  const RunResult w = sphdiff(dir, (dir / "medium.vdb").string() + " --tv 0.05,0.1 --lateral walls --integrator bdf2");
  ASSERT_EQ(w.status, 0) << w.err;
  const auto jw = nlohmann::json::parse(slurp(dir / "report.json"));
  EXPECT_EQ(jw["settings"]["lateral"], "walls");
  EXPECT_TRUE(jw["tensor"].is_null());
  EXPECT_GT(std::abs(jw["tau_steady"].get<double>() - periodic_ss), 1e-4);
}

// --steady-only on a flood-filled file with no open path: solved from its sites, it reports what
// the whole read reports (exit 3, tau null, no steady entry, the same counts and slab).
TEST(SphdiffCli, SteadyOnlyFromTheSitesOfABlockedFileReportsAsTheWholeRead) {
  const fs::path dir = freshDir("steadyonly_blocked");
  poresph::Medium filled = smallMedium(true);  // a solid band across: each side reaches one end only
  filled.info.flood_filled = true;
  poresph::writeMedium((dir / "filled.vdb").string(), filled);
  poresph::writeMedium((dir / "whole.vdb").string(), smallMedium(true));
  for (const char* name : {"filled", "whole"}) {
    const RunResult r = sphdiff(dir, (dir / (std::string(name) + ".vdb")).string() + " --steady-only --report " +
                                         (dir / (std::string(name) + ".json")).string());
    EXPECT_EQ(r.status, 3) << name << ": " << r.err;
  }
  const auto a = nlohmann::json::parse(slurp(dir / "filled.json")), b = nlohmann::json::parse(slurp(dir / "whole.json"));
  EXPECT_EQ(a["input"]["read"], "sites");
  EXPECT_EQ(b["input"]["read"], "whole");
  for (const char* key : {"tau", "tau_steady", "steady", "connected", "slab", "n_fluid", "n_boundary", "porosity_open"})
    EXPECT_EQ(a[key], b[key]) << key;
}

// --steady-only on a damaged flood-filled lattice file (the path from sites would take it): one
// line naming the file, exit 2, no report, at every cut through it.
TEST(SphdiffCli, SteadyOnlyOnATruncatedLatticeFileGivesOneLineExitTwo) {
  const fs::path dir = freshDir("steadyonly_truncated");
  poresph::Medium filled = smallMedium();
  filled.info.flood_filled = true;
  poresph::writeMedium((dir / "whole.vdb").string(), filled);
  const std::string bytes = slurp(dir / "whole.vdb");
  for (double part : {0.3, 0.6, 0.9, 0.99}) {
    const fs::path cut = dir / "cut.vdb", report = dir / "cut.json";
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, std::size_t(part * double(bytes.size())));
    const RunResult r = sphdiff(dir, cut.string() + " --steady-only --report " + report.string());
    EXPECT_EQ(r.status, 2) << part << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << part << ": " << r.err;
    EXPECT_NE(r.err.find(cut.string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(report)) << part;
  }
}

// --steady-only: the steady estimate alone, reported as tau, with no transient and no CSVs.
TEST(SphdiffCli, SteadyOnlyReportsTheSteadyTauAndNoTransient) {
  const fs::path dir = freshDir("steadyonly");
  poresph::Medium filled = smallMedium();  // no closed pore: what mkmedium's flood fill writes
  filled.info.flood_filled = true;
  poresph::writeMedium((dir / "medium.vdb").string(), filled);
  ASSERT_EQ(sphdiff(dir, (dir / "medium.vdb").string() + " --tv 0.05,0.1 --integrator bdf2 --report " +
                             (dir / "full.json").string()).status, 0);
  const double steady = nlohmann::json::parse(slurp(dir / "full.json"))["tau_steady"];
  const RunResult r = sphdiff(dir, (dir / "medium.vdb").string() + " --steady-only");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir / "report.json"));
  EXPECT_EQ(j["tau"].get<double>(), steady);
  EXPECT_EQ(j["tau_steady"].get<double>(), steady);
  // A flood-filled lattice file: solved from its sites, to the last bit of the whole read's solve.
  EXPECT_EQ(j["input"]["read"], "sites");
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "full.json"))["input"]["read"], "whole");
  // Not flood-filled: closed pores may remain, so the medium is read whole (and flood-filled here).
  poresph::writeMedium((dir / "kept.vdb").string(), smallMedium());
  ASSERT_EQ(sphdiff(dir, (dir / "kept.vdb").string() + " --steady-only --report " + (dir / "kept.json").string()).status, 0);
  const auto k = nlohmann::json::parse(slurp(dir / "kept.json"));
  EXPECT_EQ(k["input"]["read"], "whole");
  EXPECT_EQ(k["tau"].get<double>(), steady);
  // Where the steady solve's time went, on both reads: its phases, together within its wall time.
  for (const auto* report : {&j, &k}) {
    const auto& st = (*report)["steady"];
    double phases = 0.0;
    for (const char* phase : {"discretisation", "setup", "solve", "flux"}) {
      EXPECT_GE(st["phase_seconds"][phase].get<double>(), 0.0) << phase;
      phases += st["phase_seconds"][phase].get<double>();
    }
    EXPECT_GT(phases, 0.0);
    EXPECT_LE(phases, st["wall_seconds"].get<double>());
  }
  EXPECT_EQ(j["estimates"], nlohmann::json::array({"steady"}));
  EXPECT_TRUE(j["series"].empty());
  EXPECT_TRUE(j["transient"].is_null());
  EXPECT_TRUE(j["outputs"]["series_csv"].is_null());
  EXPECT_FALSE(fs::exists(dir / "report_series.csv"));
  EXPECT_NE(j["tau_basis"].get<std::string>().find("steady only"), std::string::npos);
}

// --snapshot-format npy: the concentration on the column's lattice, NaN on the solid disc.
TEST(SphdiffCli, SnapshotAsNpyHoldsTheLatticeField) {
  const fs::path dir = freshDir("snapnpy");
  const poresph::Medium m = smallMedium();
  poresph::writeMedium((dir / "medium.vdb").string(), m);
  const RunResult r = sphdiff(dir, (dir / "medium.vdb").string() + " --tv 0.05,0.1 --snapshot-tv 0.1 --snapshot-format npy");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string bytes = slurp(dir / "report_C_tv0.1.npy");
  ASSERT_GT(bytes.size(), 10u);
  ASSERT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  const std::size_t header = 10 + std::size_t(std::uint8_t(bytes[8])) + 256 * std::size_t(std::uint8_t(bytes[9]));
  EXPECT_NE(bytes.find("'shape': (20, 40)"), std::string::npos) << bytes.substr(0, header);
  EXPECT_NE(bytes.find("'descr': '<f8'"), std::string::npos);
  ASSERT_EQ(bytes.size() - header, 20u * 40u * 8u);
  std::size_t nan = 0, solid = 0, positive = 0;
  for (std::size_t k = 0; k < 800; ++k) {
    double c = 0.0;
    std::memcpy(&c, bytes.data() + header + 8 * k, 8);
    if (std::isnan(c)) ++nan;
    else EXPECT_TRUE(c >= 0.0 && c <= 1.0) << c;
    if (!std::isnan(c) && c > 0.0) ++positive;
  }
  for (auto v : m.solid.solid) solid += v;
  EXPECT_EQ(nan, solid);
  EXPECT_EQ(positive, 800u - solid);
}

TEST(SphdiffCli, PeriodicFacesOnANonPeriodicFileAreReportedAsSeamed) {
  const fs::path dir = freshDir("seamed");
  poresph::writeMedium((dir / "medium.vdb").string(), smallMedium());
  const RunResult r = sphdiff(dir, (dir / "medium.vdb").string() + " --tv 0.05,0.1 --lateral periodic");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir / "report.json"));
  EXPECT_EQ(j["settings"]["lateral"], "periodic");
  EXPECT_EQ(j["settings"]["lateral_seamed"], true);
  EXPECT_NE(r.out.find("seam"), std::string::npos) << r.out;
}

TEST(SphdiffCli, FloatStateGivesTheSameTauToAboutTenToTheMinusFive) {
  const fs::path dir = freshDir("float");
  poresph::writeMedium((dir / "medium.vdb").string(), smallMedium());
  const std::string common = (dir / "medium.vdb").string() + " --tv 0.05,0.1 --no-steady --quiet --report ";
  const RunResult d = sphdiff(dir, common + (dir / "double.json").string());
  const RunResult f = sphdiff(dir, common + (dir / "float.json").string() + " --float-state");
  ASSERT_EQ(d.status, 0) << d.err;
  ASSERT_EQ(f.status, 0) << f.err;
  const nlohmann::json jd = nlohmann::json::parse(slurp(dir / "double.json"));
  const nlohmann::json jf = nlohmann::json::parse(slurp(dir / "float.json"));
  EXPECT_FALSE(jd["settings"]["float_state"].get<bool>());
  EXPECT_TRUE(jf["settings"]["float_state"].get<bool>());
  const double td = jd["tau"].get<double>(), tf = jf["tau"].get<double>();
  EXPECT_NE(td, tf);  // the flag reached the solver
  EXPECT_NEAR(tf, td, 1e-4 * td);
}

TEST(SphdiffCli, RuntimeTuningChangesNoResult) {
  // With GLIBC_TUNABLES unset, sphdiff re-executes itself with glibc's huge-page tunable (where
  // THP is "madvise") and leaves OpenMP's wait policy alone; the report says so, and the numbers
  // are the same bits as with both set otherwise by the caller.
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  const std::string modes((std::istreambuf_iterator<char>(thp)), std::istreambuf_iterator<char>());
  const bool always = modes.find("[always]") != std::string::npos;
  const bool madvise = modes.find("[madvise]") != std::string::npos;
  const fs::path dir = freshDir("runtime_tuning");
  poresph::writeMedium((dir / "medium.vdb").string(), smallMedium());
  const std::string common = (dir / "medium.vdb").string() + " --tv 0.05,0.1 --quiet --report ";
  const RunResult tuned = sphdiff(dir, common + (dir / "tuned.json").string(), "env -u GLIBC_TUNABLES -u OMP_WAIT_POLICY");
  const RunResult given = sphdiff(dir, common + (dir / "given.json").string(), "GLIBC_TUNABLES= OMP_WAIT_POLICY=active");
  ASSERT_EQ(tuned.status, 0) << tuned.err;
  ASSERT_EQ(given.status, 0) << given.err;
  const nlohmann::json a = nlohmann::json::parse(slurp(dir / "tuned.json"));
  const nlohmann::json b = nlohmann::json::parse(slurp(dir / "given.json"));
  EXPECT_EQ(a["huge_pages"].get<bool>(), always || madvise) << modes;
  EXPECT_EQ(b["huge_pages"].get<bool>(), always) << modes;
  EXPECT_EQ(a["omp_wait_policy"], "");
  EXPECT_EQ(b["omp_wait_policy"], "active");
  EXPECT_EQ(a["tau"].get<double>(), b["tau"].get<double>());
  EXPECT_EQ(a["tau_steady"].get<double>(), b["tau_steady"].get<double>());
  EXPECT_EQ(a["series"], b["series"]);
}

TEST(SphdiffCli, N1CheckRunsTheControlColumn) {
  const fs::path dir = freshDir("n1");
  const RunResult r = sphdiff(dir, "--n1-check --dim 2 --csv-prefix " + (dir / "n1").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("T_v = 0.005"), std::string::npos);
  const std::string last = r.out.substr(r.out.rfind("tau = "));
  EXPECT_NEAR(std::stod(last.substr(6)), 1.0, 0.015);
  // The CSVs: 120 slices at each of the 3 output times, and one row per time.
  const std::string profiles = slurp(dir / "n1_profiles.csv");
  EXPECT_EQ(profiles.rfind("tv,X,C,C_fit,C_free,count\n", 0), 0u);
  EXPECT_EQ(std::count(profiles.begin(), profiles.end(), '\n'), 1 + 3 * 120);
  const std::string series = slurp(dir / "n1_series.csv");
  EXPECT_EQ(std::count(series.begin(), series.end(), '\n'), 1 + 3);
}

TEST(SphdiffCli, N1CheckPassesInThreeDimensions) {
  // The 60 x 60 x 88 column: the literal slab fitted 1.019 at T_v = 0.1 and failed (exit 4).
  const fs::path dir = freshDir("n1_3d");
  const RunResult pass = sphdiff(dir, "--n1-check --dim 3 --quiet");
  EXPECT_EQ(pass.status, 0) << pass.err;
  EXPECT_NEAR(std::stod(pass.out.substr(6)), 1.0, 0.015);
  const RunResult literal = sphdiff(dir, "--n1-check --dim 3 --quiet --slab-faces column --free-diffusivity nominal");
  EXPECT_EQ(literal.status, 4) << literal.out;
}
