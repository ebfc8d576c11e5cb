// The PETSc engine (poresph::petsc) against the built-in solver on small hand-made lattice media:
// tau (steady) and d_p (tensor) must agree within 1e-6 relative, on every rank, whatever the
// rank count (ctest runs this under mpirun -np 1 and -np 2). Media: random speckle with dead ends
// and closed pores, a sealed cavity, one-voxel throat, walls / periodic / mirror lateral faces, 2-D.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "../solver/lattice_column.hpp"
#include "../solver/lattice_media.hpp"
#include "mpi_test_main.hpp"
#include "poresph/connectivity.hpp"
#include "poresph/discretisation.hpp"
#include "poresph/petsc_session.hpp"
#include "poresph/petsc_solver.hpp"
#include "poresph/steady.hpp"
#include "poresph/tensor.hpp"

namespace {

using poresph::ParticleSet;
using poresph::test::latticeColumn;
using namespace poresph::test::media;

constexpr double kDx = 1e-4;
constexpr double kAgree = 1e-6;
poresph::petsc::Session* session = nullptr;

poresph::SteadySettings steady(std::array<bool, 3> wrap, std::array<bool, 3> mirror) {
  poresph::SteadySettings s;
  s.wrap = wrap;
  s.mirror = mirror;
  s.tolerance = 1e-11;
  s.threads = 1;  // ranks share the cores
  return s;
}

struct Pair {
  poresph::SteadyResult builtin, petsc;
  poresph::petsc::PetscSolveStats stats;
};

Pair both(const ParticleSet& p, poresph::SteadySettings s) {
  Pair out;
  out.builtin = poresph::solveSteady(p, s);
  poresph::petsc::PetscSolver solver;
  s.solver = &solver;
  out.petsc = poresph::solveSteady(p, s);
  out.stats = solver.stats();
  return out;
}

void expectSameTau(const ParticleSet& p, const poresph::SteadySettings& s, const std::string& what) {
  const Pair r = both(p, s);
  ASSERT_TRUE(r.builtin.connected) << what;
  ASSERT_TRUE(r.builtin.lattice_path) << what;
  ASSERT_TRUE(r.petsc.connected) << what;
  EXPECT_GT(r.builtin.tau, 1.0) << what;  // the medium does obstruct: not the trivial column
  EXPECT_NEAR(r.petsc.tau / r.builtin.tau - 1.0, 0.0, kAgree) << what << ": petsc " << r.petsc.tau << " builtin "
                                                             << r.builtin.tau;
  EXPECT_NEAR(r.petsc.flux / r.builtin.flux - 1.0, 0.0, kAgree) << what;
  for (int b = 0; b < p.dim; ++b)
    EXPECT_NEAR(r.petsc.flux_direction[std::size_t(b)], r.builtin.flux_direction[std::size_t(b)], kAgree) << what;
  EXPECT_LE(r.petsc.residual, s.tolerance) << what;
  EXPECT_GT(r.petsc.iterations, 0) << what;
  EXPECT_EQ(r.stats.ranks, session->size());
  EXPECT_EQ(r.stats.split[0] * r.stats.split[1] * r.stats.split[2], session->size());
  EXPECT_EQ(r.stats.ksp_type, "cg");
  EXPECT_EQ(r.stats.pc_type, "hypre");  // Debian's PETSc has hypre: BoomerAMG
  EXPECT_NE(r.stats.engine_options.find("-pc_hypre_boomeramg_coarsen_type PMIS"), std::string::npos);
  // Rows for the unknowns alone: fewer than the box's sites (solid and held sites have none).
  EXPECT_GT(r.stats.unknowns, 0);
  EXPECT_LT(r.stats.unknowns, r.stats.grid[0] * r.stats.grid[1] * r.stats.grid[2]) << what;
}

bool optionSet(const char* name) {
  PetscBool set = PETSC_FALSE;
  PetscOptionsHasName(nullptr, nullptr, name, &set);
  return set == PETSC_TRUE;
}

TEST(PetscSteady, DeadEndsAndClosedPoresBetweenWalls) {
  const ParticleSet p = latticeColumn(3, {10, 9, 14}, kDx, 2, speckleWithPore);
  const poresph::Discretisation d(p, steady({false, false, false}, {false, false, false}));
  std::size_t closed = 0;
  for (std::size_t i = 0; i < p.size(); ++i) closed += p.kind[i] == poresph::Kind::Fluid && !d.connectivity().open[i];
  EXPECT_GE(closed, 1u) << "the sealed site is a closed pore to exclude";
  expectSameTau(p, steady({false, false, false}, {false, false, false}), "speckle with a closed pore, walls");
  expectSameTau(latticeColumn(3, {10, 9, 14}, kDx, 2, speckle), steady({false, false, false}, {false, false, false}),
                "speckle, walls");
}

TEST(PetscSteady, PeriodicLateralFaces) {
  const ParticleSet p = latticeColumn(3, {10, 9, 14}, kDx, 2, speckle);
  expectSameTau(p, steady({true, true, false}, {false, false, false}), "speckle, periodic x y");
  expectSameTau(p, steady({true, false, false}, {false, false, false}), "speckle, periodic x, walls y");
}

TEST(PetscSteady, MirrorLateralFaces) {
  const ParticleSet p = latticeColumn(3, {10, 9, 14}, kDx, 2, speckle);
  expectSameTau(p, steady({false, false, false}, {true, true, false}), "speckle, mirror x y");
  expectSameTau(p, steady({false, true, false}, {true, false, false}), "speckle, mirror x, periodic y");
}

TEST(PetscSteady, SealedCavity) {
  const ParticleSet p = latticeColumn(3, {9, 9, 14}, kDx, 2, cavity);
  const poresph::Discretisation d(p, steady({false, false, false}, {false, false, false}));
  std::size_t closed = 0;
  for (std::size_t i = 0; i < p.size(); ++i) closed += p.kind[i] == poresph::Kind::Fluid && !d.connectivity().open[i];
  EXPECT_EQ(closed, 8u) << "the 2 x 2 x 2 cavity is sealed";
  expectSameTau(p, steady({false, false, false}, {false, false, false}), "cavity");
}

TEST(PetscSteady, OneVoxelThroat) {
  const ParticleSet p = latticeColumn(3, {10, 9, 14}, kDx, 2, throat);
  expectSameTau(p, steady({false, false, false}, {false, false, false}), "throat, walls");
  expectSameTau(p, steady({true, true, false}, {false, false, false}), "throat, periodic");
}

TEST(PetscSteady, ARankWithoutUnknowns) {
  // Solid at x >= 5 and the box split across x on two ranks: the second owns no row.
  const auto half = [](int i, int j, int k) { return i >= 5 || speckle(i, j, k); };
  const ParticleSet p = latticeColumn(3, {10, 9, 14}, kDx, 2, half);
  if (session->size() == 2) {
    PetscOptionsSetValue(nullptr, "-da_processors_x", "2");
    PetscOptionsSetValue(nullptr, "-da_processors_y", "1");
    PetscOptionsSetValue(nullptr, "-da_processors_z", "1");
  }
  const Pair r = both(p, steady({false, false, false}, {false, false, false}));
  for (const char* name : {"-da_processors_x", "-da_processors_y", "-da_processors_z"})
    PetscOptionsClearValue(nullptr, name);
  ASSERT_TRUE(r.builtin.connected);
  EXPECT_EQ(r.stats.split[0], session->size());
  EXPECT_NEAR(r.petsc.tau / r.builtin.tau - 1.0, 0.0, kAgree) << "petsc " << r.petsc.tau << " builtin " << r.builtin.tau;
}

TEST(PetscSteady, TwoDimensionsAndOtherGradientAxis) {
  const ParticleSet p2 = latticeColumn(2, {24, 30, 1}, kDx, 1, speckle);
  expectSameTau(p2, steady({true, false, false}, {false, false, false}), "2-D speckle, periodic x");
  const ParticleSet px = latticeColumn(3, {14, 9, 10}, kDx, 0, speckle);
  expectSameTau(px, steady({false, false, true}, {false, true, false}), "gradient x, mirror y, periodic z");
}

TEST(PetscSteady, GamgGivesTheSameTau) {
  // Options set after the solver was made are read at its set-up.
  const ParticleSet p = latticeColumn(3, {10, 9, 14}, kDx, 2, speckle);
  poresph::SteadySettings s = steady({true, true, false}, {false, false, false});
  const poresph::SteadyResult builtin = poresph::solveSteady(p, s);
  PetscOptionsSetValue(nullptr, "-pc_type", "gamg");
  poresph::petsc::PetscSolver solver;
  s.solver = &solver;
  const poresph::SteadyResult petsc = poresph::solveSteady(p, s);
  PetscOptionsClearValue(nullptr, "-pc_type");
  EXPECT_EQ(solver.stats().pc_type, "gamg");
  EXPECT_EQ(solver.stats().engine_options, "") << "BoomerAMG's settings are not set for GAMG";
  EXPECT_FALSE(optionSet("-pc_hypre_boomeramg_agg_nl"));
  EXPECT_NEAR(petsc.tau / builtin.tau - 1.0, 0.0, kAgree);
}

TEST(PetscSteady, GivenBoomerAmgOptionsWinAndTheEnginesAreCleared) {
  const ParticleSet p = latticeColumn(3, {10, 9, 14}, kDx, 2, speckle);
  poresph::SteadySettings s = steady({false, false, false}, {false, false, false});
  const poresph::SteadyResult builtin = poresph::solveSteady(p, s);
  PetscOptionsSetValue(nullptr, "-pc_hypre_boomeramg_coarsen_type", "HMIS");
  {
    poresph::petsc::PetscSolver solver;
    s.solver = &solver;
    const poresph::SteadyResult petsc = poresph::solveSteady(p, s);
    const std::string& engine = solver.stats().engine_options;
    EXPECT_EQ(engine.find("coarsen_type"), std::string::npos) << engine;
    EXPECT_NE(engine.find("-pc_hypre_boomeramg_agg_nl 1"), std::string::npos) << engine;
    EXPECT_TRUE(optionSet("-pc_hypre_boomeramg_agg_nl")) << "in force while the solver lives";
    EXPECT_NEAR(petsc.tau / builtin.tau - 1.0, 0.0, kAgree);
  }
  EXPECT_FALSE(optionSet("-pc_hypre_boomeramg_agg_nl")) << "the engine's settings go with its solver";
  EXPECT_TRUE(optionSet("-pc_hypre_boomeramg_coarsen_type")) << "a given option stays";
  PetscOptionsClearValue(nullptr, "-pc_hypre_boomeramg_coarsen_type");
}

TEST(PetscSteady, OffLatticeSetsAreRefused) {
  const ParticleSet p = latticeColumn(3, {6, 6, 8}, kDx, 2, speckle);
  poresph::SteadySettings s = steady({false, false, false}, {false, false, false});
  s.h_factor = 1.3;  // h > dx: the general operator
  poresph::petsc::PetscSolver solver;
  s.solver = &solver;
  EXPECT_THROW(poresph::solveSteady(p, s), std::invalid_argument);
}

TEST(PetscTensor, SpeckleCellEqualsTheBuiltInTensor) {
  const ParticleSet p = latticeColumn(3, {10, 9, 12}, kDx, 2, speckle, {}, 0);
  poresph::TensorSettings s;
  s.threads = 1;
  s.tolerance = 1e-11;
  const poresph::TensorResult builtin = poresph::solveTensor(p, s);
  poresph::petsc::PetscSolver solver;
  s.solver = &solver;
  const poresph::TensorResult petsc = poresph::solveTensor(p, s);
  double norm = 0.0;
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a) norm = std::max(norm, std::abs(builtin.d_p[b][a]));
  ASSERT_GT(norm, 0.05);
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(petsc.d_p[b][a], builtin.d_p[b][a], kAgree * norm) << "d_p[" << b << "][" << a << "]";
  EXPECT_LT(std::abs(builtin.d_p[0][1]), 0.5 * norm);  // off-diagonals present but smaller
  EXPECT_GT(std::abs(builtin.d_p[0][1]), 1e-6) << "the speckle should couple x and y";
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(petsc.principal_tau[k] / builtin.principal_tau[k] - 1.0, 0.0, 10 * kAgree);
  EXPECT_EQ(solver.stats().total_iterations, petsc.iterations[0] + petsc.iterations[1] + petsc.iterations[2]);
}

}  // namespace

int main(int argc, char** argv) { return poresph::test::runTestsOnEveryRank(argc, argv, session); }
