// sphdiff --engine petsc end to end, under mpirun -np 1 and 2 (a PETSc build): the report's tau
// (and --tensor's d_p) equals the built-in engine's within 1e-6 and records the engine and, for a
// lattice file read per rank, each rank's read; bad PETSc options, a box that
// cannot be split, a build without PETSc and the built-in engine under mpirun -np 2 each give
// exit 2 on every rank, one "sphdiff:" line (from rank 0) and no report; -options_left turns the
// refusal of an unused option into PETSc's list of it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "poresph/mask_particles.hpp"
#include "poresph/medium_file.hpp"
#include "../cli/run_tool.hpp"

namespace fs = std::filesystem;

namespace {

using poresph::test::RunResult;
using poresph::test::slurp;

// Lines of `text` that begin with `start` (mpirun adds its own notes on a failed rank).
int linesStarting(const std::string& text, const std::string& start) {
  int n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += line.rfind(start, 0) == 0;
  return n;
}
int sphdiffLines(const std::string& text) { return linesStarting(text, "sphdiff:"); }

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(PORESPH_TEST_TMPDIR) / ("engine_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// np = 0: sphdiff alone; else under mpirun -np np (Open MPI refuses root unless told; one thread
// per rank on the shared cores).
RunResult sphdiff(const fs::path& dir, int np, const std::string& args) {
  const std::string mpi = np > 0 ? "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                                   "OMPI_MCA_rmaps_base_oversubscribe=1 OMP_NUM_THREADS=1 " +
                                       std::string(MPIEXEC) + " -np " + std::to_string(np) + " "
                                 : "";
  return poresph::test::runTool(dir, mpi + SPHDIFF_EXE + " " + args);
}

bool haveMpirun() { return std::string(MPIEXEC).size() > 0; }

// 12 x 10 x 16 sites of 0.1 mm, gradient along z, periodic lateral geometry (or along every
// axis): a pseudo-random speckle (dead ends) and a sealed one-site pore, written as mkmedium
// would with --keep-closed; filled: the pore made solid and flood_filled set, as mkmedium writes
// by default.
void writeSpeckle(const fs::path& path, bool filled = false, std::array<bool, 3> periodic = {true, true, false}) {
  poresph::Medium m;
  m.solid = poresph::openMask({12, 10, 16}, 1e-4);
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 12; ++i) {
        const unsigned h = unsigned(i * 73856093) ^ unsigned(j * 19349663) ^ unsigned(k * 83492791);
        const bool shell = std::abs(i - 6) <= 1 && std::abs(j - 5) <= 1 && std::abs(k - 8) <= 1;
        const bool solid = shell ? filled || !(i == 6 && j == 5 && k == 8) : h % 5u < 2u;
        if (solid) m.solid.solid[m.solid.index(i, j, k)] = 1;
      }
  m.particles = poresph::particlesFromMask(m.solid, 3, 2);
  m.particles.periodic = periodic;
  std::size_t pore = 0;
  for (auto s : m.solid.solid) pore += s == 0;
  m.info.porosity = m.info.porosity_open = double(pore) / double(m.solid.sites());
  m.info.flood_filled = filled;
  m.info.generator = "test_sphdiff_engine";
  m.info.generator_params = "{}";
  m.info.seed = 1;
  poresph::writeMedium(path.string(), m);
}

#ifdef PORESPH_WITH_PETSC
TEST(SphdiffEngine, PetscReportEqualsTheBuiltInOneAtOneAndTwoRanks) {
  const fs::path dir = freshDir("agree");
  writeSpeckle(dir / "m.vdb");
  const RunResult b = sphdiff(dir, 0, (dir / "m.vdb").string() + " --steady-only --threads 1 --report " +
                                          (dir / "b.json").string());
  ASSERT_EQ(b.status, 0) << b.err;
  const nlohmann::json jb = nlohmann::json::parse(slurp(dir / "b.json"));
  EXPECT_EQ(jb["engine"]["name"], "builtin");
  for (int np : {1, 2}) {
    const std::string report = "p" + std::to_string(np) + ".json";
    const RunResult p = sphdiff(dir, np, (dir / "m.vdb").string() + " --steady-only --engine petsc --report " +
                                             (dir / report).string());
    ASSERT_EQ(p.status, 0) << p.err;
    EXPECT_EQ(linesStarting(p.out, "tau = "), 1) << "one summary, from rank 0:\n" << p.out;
    const nlohmann::json j = nlohmann::json::parse(slurp(dir / report));
    EXPECT_NEAR(j["tau"].get<double>() / jb["tau"].get<double>() - 1.0, 0.0, 1e-6) << np;
    EXPECT_GT(jb["tau"].get<double>(), 1.0);
    EXPECT_EQ(j["engine"]["name"], "petsc");
    EXPECT_EQ(j["engine"]["ranks"], np);
    EXPECT_EQ(j["engine"]["ksp_type"], "cg");
    EXPECT_EQ(j["engine"]["pc_type"], "hypre");
    EXPECT_EQ(j["engine"]["converged_reason"], "CONVERGED_RTOL");
    EXPECT_EQ(j["steady"]["iterations"], j["engine"]["iterations_total"]);
    EXPECT_LE(j["steady"]["residual"].get<double>(), 1e-10);
    EXPECT_EQ(j["porosity_open"], jb["porosity_open"]);
  }
}

TEST(SphdiffEngine, AFloodFilledLatticeFileIsReadByBoxOnEachRank) {
  const fs::path dir = freshDir("box");
  writeSpeckle(dir / "m.vdb", true);
  const std::string m = (dir / "m.vdb").string();
  const RunResult b = sphdiff(dir, 0, m + " --steady-only --threads 1 --report " + (dir / "b.json").string());
  ASSERT_EQ(b.status, 0) << b.err;
  const nlohmann::json jb = nlohmann::json::parse(slurp(dir / "b.json"));
  EXPECT_EQ(jb["input"]["read"], "sites");  // the built-in engine's solve from the file's sites
  for (int np : {1, 2}) {
    const std::string report = (dir / ("p" + std::to_string(np) + ".json")).string();
    const RunResult p = sphdiff(dir, np, m + " --steady-only --engine petsc --report " + report);
    ASSERT_EQ(p.status, 0) << p.err;
    EXPECT_EQ(linesStarting(p.out, "tau = "), 1) << "one summary, from rank 0:\n" << p.out;
    const nlohmann::json j = nlohmann::json::parse(slurp(report));
    EXPECT_NEAR(j["tau"].get<double>() / jb["tau"].get<double>() - 1.0, 0.0, 1e-6) << np;
    EXPECT_GT(jb["tau"].get<double>(), 1.0);
    for (const char* key : {"n_particles", "n_fluid", "n_boundary", "slab"}) EXPECT_EQ(j[key], jb[key]) << key;
    // A count times V against a sum of the particles' V.
    EXPECT_NEAR(j["porosity_open"].get<double>(), jb["porosity_open"].get<double>(), 1e-12);
    EXPECT_NEAR(j["steady"]["flux_direction"][0].get<double>(), jb["steady"]["flux_direction"][0].get<double>(), 1e-6);
    EXPECT_EQ(j["settings"]["lateral"], "periodic");
    EXPECT_EQ(j["input"]["read"], "per rank");
    ASSERT_EQ(j["input"]["ranks"].size(), std::size_t(np));
    long long fluid = 0, read = 0;
    for (const auto& r : j["input"]["ranks"]) fluid += r["fluid_sites"].get<long long>(), read += r["sites_read"].get<long long>();
    EXPECT_EQ(fluid, j["n_fluid"].get<long long>());
    // Each rank read its box and a halo of one plane each side it shares: 12 x 10 x (16 / np + 1 or 2).
    EXPECT_LE(read, 12 * 10 * (16 + 2 * (np - 1)));
    EXPECT_EQ(j["engine"]["ranks"], np);
    EXPECT_EQ(j["engine"]["unknowns"], j["n_fluid"]);
    EXPECT_EQ(j["engine"]["converged_reason"], "CONVERGED_RTOL");
  }
  // Bad PETSc options on the per-rank path: one line, exit 2 on every rank, no report.
  for (const std::string opts : {"-ksp_type nonsense", "-ksp_rtoll 1e-8"}) {
    const std::string report = (dir / "bad.json").string();
    const RunResult r =
        sphdiff(dir, 2, m + " --steady-only --engine petsc --report " + report + " --petsc-options '" + opts + "'");
    EXPECT_EQ(r.status, 2) << opts << ": " << r.err;
    EXPECT_EQ(sphdiffLines(r.err), 1) << opts << ":\n" << r.err;
    EXPECT_FALSE(fs::exists(report)) << opts;
  }
  // Walls on a periodic file may close pores the fill left open: that medium is read whole.
  const RunResult w = sphdiff(dir, 2, m + " --steady-only --engine petsc --lateral walls --report " +
                                          (dir / "w.json").string());
  ASSERT_EQ(w.status, 0) << w.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "w.json"))["input"]["read"], "whole");
}

TEST(SphdiffEngine, TheTensorOfALatticeFileIsReadByBoxOnEachRank) {
  const fs::path dir = freshDir("box_tensor");
  writeSpeckle(dir / "m.vdb", true, {true, true, true});
  const std::string m = (dir / "m.vdb").string();
  const RunResult b = sphdiff(dir, 0, m + " --steady-only --tensor --threads 1 --report " + (dir / "b.json").string());
  ASSERT_EQ(b.status, 0) << b.err;
  const nlohmann::json jb = nlohmann::json::parse(slurp(dir / "b.json"));
  EXPECT_EQ(jb["input"]["read"], "whole");
  const nlohmann::json& tb = jb["tensor"];
  double norm = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) norm = std::max(norm, std::abs(tb["d_p"][i][k].get<double>()));
  ASSERT_GT(norm, 0.05);
  // The tensor equals the built-in one; the report names the engine and each rank's read.
  auto expectSameTensor = [&](const nlohmann::json& j, const std::string& what) {
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(j["tensor"]["d_p"][i][k].get<double>(), tb["d_p"][i][k].get<double>(), 1e-6 * norm) << what;
      EXPECT_NEAR(j["tensor"]["principal_tau"][i].get<double>() / tb["principal_tau"][i].get<double>() - 1.0, 0.0, 1e-6)
          << what;
    }
    EXPECT_NEAR(j["tau"].get<double>() / jb["tau"].get<double>() - 1.0, 0.0, 1e-6) << what;
  };
  for (int np : {1, 2}) {
    const std::string report = (dir / ("p" + std::to_string(np) + ".json")).string();
    const RunResult p = sphdiff(dir, np, m + " --steady-only --tensor --engine petsc --report " + report);
    ASSERT_EQ(p.status, 0) << p.err;
    EXPECT_EQ(linesStarting(p.out, "  tensor (periodic cell"), 1) << "one summary, from rank 0:\n" << p.out;
    const nlohmann::json j = nlohmann::json::parse(slurp(report));
    expectSameTensor(j, "np " + std::to_string(np));
    EXPECT_EQ(j["engine"]["name"], "petsc");
    EXPECT_EQ(j["engine"]["ranks"], np);
    EXPECT_EQ(j["engine"]["unknowns"], j["n_fluid"]);
    int iterations = j["steady"]["iterations"].get<int>();
    for (const auto& n : j["tensor"]["cg_iterations"]) iterations += n.get<int>();
    EXPECT_EQ(j["engine"]["iterations_total"], iterations) << "the steady solve and the three cell solves";
    EXPECT_EQ(j["input"]["read"], "per rank");
    const nlohmann::json& in = j["input"]["tensor"];
    EXPECT_EQ(in["read"], "per rank");
    EXPECT_EQ(in["halo_wrapped"], true);
    ASSERT_EQ(in["ranks"].size(), std::size_t(np));
    long long fluid = 0;
    for (const auto& r : in["ranks"]) {
      fluid += r["fluid_sites"].get<long long>();
      // Its box grown by one site across every face, the halo past a face from the opposite side.
      long long grown = 1;
      for (int a = 0; a < 3; ++a) grown *= r["box_hi"][a].get<long long>() - r["box_lo"][a].get<long long>() + 2;
      EXPECT_EQ(r["sites_read"].get<long long>(), grown);
    }
    EXPECT_EQ(fluid, j["n_fluid"].get<long long>());
  }
  // Where the steady solve reads whole (walls on a periodic file may close pores), so does the tensor.
  const RunResult w = sphdiff(dir, 2, m + " --steady-only --tensor --engine petsc --lateral walls --report " +
                                          (dir / "w.json").string());
  ASSERT_EQ(w.status, 0) << w.err;
  const nlohmann::json jw = nlohmann::json::parse(slurp(dir / "w.json"));
  EXPECT_EQ(jw["input"]["read"], "whole");
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(jw["tensor"]["d_p"][i][k].get<double>(), tb["d_p"][i][k].get<double>(), 1e-6 * norm);
}

TEST(SphdiffEngine, ALatticeFileWhoseBoxCannotBeSplitExitsTwoWithOneLine) {
  const fs::path dir = freshDir("box_split");
  poresph::Medium m;
  m.solid = poresph::openMask({1, 1, 1}, 1e-4);
  m.particles = poresph::particlesFromMask(m.solid, 3, 2);
  m.info.flood_filled = true;
  m.info.porosity = m.info.porosity_open = 1.0;
  poresph::writeMedium((dir / "m.vdb").string(), m);
  const RunResult r = sphdiff(dir, 2, (dir / "m.vdb").string() + " --steady-only --engine petsc --report " +
                                          (dir / "r.json").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(sphdiffLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("cannot be split over 2 ranks"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "r.json"));
}

TEST(SphdiffEngine, BadPetscInputExitsTwoOnEveryRankWithOneLineAndNoReport) {
  const fs::path dir = freshDir("bad");
  writeSpeckle(dir / "m.vdb");
  const std::string m = (dir / "m.vdb").string(), report = (dir / "r.json").string();
  for (const std::string opts : {"-ksp_type nonsense", "-ksp_rtol abc", "-ksp_rtoll 1e-8", "ksp_type cg",
                                 "-pc_type gamg stray", "-da_processors_x 3"}) {
    const RunResult r =
        sphdiff(dir, 2, m + " --steady-only --engine petsc --report " + report + " --petsc-options '" + opts + "'");
    EXPECT_EQ(r.status, 2) << opts << ": " << r.err;
    EXPECT_EQ(sphdiffLines(r.err), 1) << opts << ":\n" << r.err;
    EXPECT_NE(r.err.find("sphdiff: error:"), std::string::npos) << opts;
    EXPECT_FALSE(fs::exists(report)) << opts;
  }
  // -options_left: PETSc lists the unused options at the end instead of a refusal.
  const RunResult left = sphdiff(dir, 2, m + " --steady-only --engine petsc --report " + report +
                                             " --petsc-options '-options_left -ksp_rtoll 1e-8'");
  EXPECT_EQ(left.status, 0) << left.err;
  EXPECT_NE(left.out.find("ksp_rtoll"), std::string::npos) << "PETSc names the unused option:\n" << left.out;
  EXPECT_TRUE(fs::exists(report));
  fs::remove(report);
  const RunResult t = sphdiff(dir, 2, m + " --engine petsc --report " + report);  // the transient
  EXPECT_EQ(t.status, 2);
  EXPECT_NE(t.err.find("--steady-only"), std::string::npos) << t.err;
  EXPECT_FALSE(fs::exists(report));
}
#endif

TEST(SphdiffEngine, BuiltInEngineUnderMpirunIsRefusedWithOneLine) {
  if (!haveMpirun()) GTEST_SKIP() << "no mpirun";
  const fs::path dir = freshDir("builtin_mpi");
  writeSpeckle(dir / "m.vdb");
  for (const std::string engine : {"", " --engine builtin"}) {
    const RunResult r = sphdiff(dir, 2, (dir / "m.vdb").string() + " --steady-only --report " +
                                            (dir / "r.json").string() + engine);
    EXPECT_EQ(r.status, 2) << engine << ": " << r.err;
    EXPECT_EQ(sphdiffLines(r.err), 1) << engine << ":\n" << r.err;
    EXPECT_NE(r.err.find("--engine builtin runs in one process"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "r.json"));
  }
}

#ifndef PORESPH_WITH_PETSC
TEST(SphdiffEngine, PetscIsRefusedInABuildWithoutIt) {
  const fs::path dir = freshDir("absent");
  writeSpeckle(dir / "m.vdb");
  const std::string args = (dir / "m.vdb").string() + " --steady-only --engine petsc --report " + (dir / "r.json").string();
  for (int np : {0, 2}) {
    if (np > 0 && !haveMpirun()) continue;  // no Open MPI: the plain run is still checked
    const RunResult r = sphdiff(dir, np, args);
    EXPECT_EQ(r.status, 2) << np << ": " << r.err;
    EXPECT_EQ(sphdiffLines(r.err), 1) << np << ":\n" << r.err;
    EXPECT_NE(r.err.find("without PETSc"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "r.json"));
  }
}
#endif

}  // namespace
