// sphdiff's --engine (engine.hpp); the PETSc half is compiled only with PORESPH_WITH_PETSC.
#include "engine.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <optional>
#include <thread>
#include <vector>

#include "poresph/steady_lattice_file.hpp"

#ifdef PORESPH_WITH_PETSC
#include "poresph/petsc_box_steady.hpp"
#include "poresph/petsc_box_tensor.hpp"
#include "poresph/petsc_session.hpp"
#include "poresph/petsc_solver.hpp"
#endif

namespace poresph::sphdiff {

bool leadProcess() {
  for (const char* var : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const char* v = std::getenv(var)) return std::atoi(v) == 0;
  return true;
}

int jobSize() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(var)) return std::max(1, std::atoi(v));
  return 1;
}

#ifdef PORESPH_WITH_PETSC
struct Engine::Petsc {
  explicit Petsc(const std::string& options) : session(options) {}
  petsc::Session session;  // first in, last out: the solver's PETSc objects go before PetscFinalize
  petsc::PetscSolver solver;
  std::optional<petsc::PetscSolveStats> box_stats;  // of the distributed solves, when they ran
  // Adds a distributed solve's stats to box_stats: totals summed, the latest solve's the rest.
  void absorb(const petsc::PetscSolveStats& s) {
    if (!box_stats) {
      box_stats = s;
      return;
    }
    petsc::PetscSolveStats sum = s;
    sum.total_iterations += box_stats->total_iterations;
    sum.assembly_seconds += box_stats->assembly_seconds;
    sum.setup_seconds += box_stats->setup_seconds;
    sum.solve_seconds += box_stats->solve_seconds;
    box_stats = sum;
  }
};

namespace {
// The report's "input" entry of a read per rank.
nlohmann::json perRankInput(const std::vector<petsc::RankInput>& inputs) {
  nlohmann::json ranks = nlohmann::json::array();
  for (const petsc::RankInput& in : inputs)
    ranks.push_back({{"box_lo", in.lo}, {"box_hi", in.hi}, {"fluid_sites", in.fluid_sites},
                     {"sites_read", in.sites_read}, {"voxels_read", in.voxels_read}});
  return {{"read", "per rank"}, {"halo_sites", 1}, {"ranks", ranks}};
}
}  // namespace
#else
struct Engine::Petsc {};
#endif

Engine::Engine(const std::string& name, const std::string& petsc_options) : name_(name), petsc_options_(petsc_options) {
  if (name == "builtin") {
    if (!petsc_options.empty()) throw std::invalid_argument("--petsc-options applies with --engine petsc");
    return;
  }
  if (name != "petsc") throw std::invalid_argument("--engine must be builtin or petsc, not " + name);
#ifdef PORESPH_WITH_PETSC
  petsc_ = std::make_unique<Petsc>(petsc_options);
#else
  throw std::invalid_argument("--engine petsc: this sphdiff was built without PETSc (configure with "
                              "-DPORESPH_WITH_PETSC=ON, docs/SPHDIFF.md)");
#endif
}

Engine::~Engine() = default;

const SystemSolver* Engine::solver() const {
#ifdef PORESPH_WITH_PETSC
  if (petsc_) return &petsc_->solver;
#endif
  return nullptr;
}

bool Engine::writes() const {
#ifdef PORESPH_WITH_PETSC
  if (petsc_) return petsc_->session.rank() == 0;
#endif
  return leadProcess();
}

int Engine::threads(int threads) const {
#ifdef PORESPH_WITH_PETSC
  if (petsc_ && threads == 0)
    return std::max(1, int(std::thread::hardware_concurrency()) / petsc_->session.nodeSize());
#endif
  return threads;
}

std::string Engine::boxRefusal(const LatticeLayout& layout, const SteadySettings& settings) const {
  return latticeFileSteadyRefusal(layout, settings);  // both engines' solves from sites take the same files
}

BoxSteady Engine::steadyByBox(const LatticeLayout& layout, const SteadySettings& settings) const {
#ifdef PORESPH_WITH_PETSC
  if (petsc_) {
    const petsc::BoxSteadyResult r = petsc::solveSteadyByBox(layout.path, settings);
    petsc_->absorb(r.stats);
    return {r.steady, perRankInput(r.ranks)};
  }
#endif
  const LatticeFileSteady r = solveSteadyFromLatticeFile(layout, settings);
  return {r.steady, {{"read", "sites"}, {"voxels_read", r.voxels_read}}};
}

std::string Engine::tensorBoxRefusal(const LatticeLayout& layout, const TensorSettings& settings) const {
#ifdef PORESPH_WITH_PETSC
  if (petsc_) return petsc::boxTensorRefusal(layout, settings);
#endif
  (void)layout, (void)settings;
  return "--engine builtin reads the medium whole";
}

BoxTensor Engine::tensorByBox(const std::string& path, const TensorSettings& settings) const {
#ifdef PORESPH_WITH_PETSC
  if (petsc_) {
    const petsc::BoxTensorResult r = petsc::solveTensorByBox(path, settings);
    petsc_->absorb(r.stats);
    nlohmann::json input = perRankInput(r.ranks);
    input["halo_wrapped"] = true;
    return {r.tensor, input};
  }
#endif
  (void)path, (void)settings;
  throw std::logic_error("tensorByBox needs --engine petsc");
}

void Engine::requireOptionsUsed() const {
#ifdef PORESPH_WITH_PETSC
  if (!petsc_ || petsc_->session.listsUnusedOptionsAtExit()) return;
  const std::string unused = petsc_->session.unusedOptions();
  if (!unused.empty())
    throw std::invalid_argument("PETSc options not used by the solve (misspelt, or not for CG/" +
                                (petsc_->box_stats ? *petsc_->box_stats : petsc_->solver.stats()).pc_type + "): " + unused);
#endif
}

nlohmann::json Engine::report() const {
  nlohmann::json j{{"name", name_}, {"ranks", 1}};
#ifdef PORESPH_WITH_PETSC
  if (petsc_) {
    const petsc::PetscSolveStats& s = petsc_->box_stats ? *petsc_->box_stats : petsc_->solver.stats();
    j["ranks"] = petsc_->session.size();
    j["petsc_options"] = petsc_options_;
    j["ksp_type"] = s.ksp_type;
    j["pc_type"] = s.pc_type;
    j["engine_options"] = s.engine_options;
    j["grid"] = s.grid;
    j["ranks_per_axis"] = s.split;
    j["unknowns"] = s.unknowns;
    j["iterations_total"] = s.total_iterations;
    j["converged_reason"] = s.converged_reason;
    j["assembly_seconds"] = s.assembly_seconds;
    j["setup_seconds"] = s.setup_seconds;
    j["solve_seconds"] = s.solve_seconds;
  }
#endif
  return j;
}

}  // namespace poresph::sphdiff
