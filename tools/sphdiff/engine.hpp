#pragma once
// sphdiff's --engine: who runs the steady and tensor linear solves. "builtin" is the solver
// library's own CG; "petsc" (a build configured with -DPORESPH_WITH_PETSC=ON) is poresph::petsc
// over the MPI ranks sphdiff was started on (mpirun -np N sphdiff ...): every rank reads the
// medium and runs the analysis, rank 0 alone prints and writes; or, for the steady solve and the
// tensor of a lattice file, each rank reads only its box of it (steadyByBox, tensorByBox). The
// builtin engine's steadyByBox is the solve from the file's sites (one box: the whole lattice,
// poresph/steady_lattice_file.hpp), which needs no particle set.
//
//   Engine e("petsc", "-pc_type hypre");        // MPI and PETSc up until e is destroyed
//   settings.solver = e.solver();
//   if (e.writes()) write(report);
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "poresph/lattice_box.hpp"
#include "poresph/steady.hpp"
#include "poresph/system_solver.hpp"
#include "poresph/tensor.hpp"

namespace poresph::sphdiff {

/// False on every MPI rank but 0 of a job started by mpirun (Open MPI, MPICH and PMIx say which
/// rank a process is in its environment), whatever the engine: the rank that prints.
bool leadProcess();
/// The number of processes in the MPI job this one was started in (1 outside mpirun).
int jobSize();

/// The steady solve's answer when it read the file's sites (Engine::steadyByBox).
struct BoxSteady {
  SteadyResult steady;
  nlohmann::json input;  ///< the report's "input" entry: read per rank, each rank's box and sites
};

/// The distributed tensor's answer (Engine::tensorByBox).
struct BoxTensor {
  TensorResult tensor;
  nlohmann::json input;  ///< its read per rank: the wrapped halo, each rank's box and sites
};

class Engine {
 public:
  /// name "builtin" or "petsc"; petsc_options: PETSc's own (-ksp_*, -pc_*), for petsc only.
  /// Throws std::invalid_argument for petsc in a build without it, or options PETSc cannot parse.
  Engine(const std::string& name, const std::string& petsc_options);
  ~Engine();
  const std::string& name() const { return name_; }
  /// The linear solver to put in the settings; nullptr for the built-in one.
  const SystemSolver* solver() const;
  /// This process prints and writes the outputs.
  bool writes() const;
  /// Threads per rank for a --threads of `threads` (0: the node's cores shared by its ranks).
  int threads(int threads) const;
  /// Why the steady solve from the sites of this lattice file does not take these settings, or ""
  /// when it does.
  std::string boxRefusal(const LatticeLayout& layout, const SteadySettings& settings) const;
  /// The steady solve of the file at layout.path from its sites: petsc with each rank reading
  /// only its box (collective), builtin reading the whole lattice as one box.
  BoxSteady steadyByBox(const LatticeLayout& layout, const SteadySettings& settings) const;
  /// The same for the tensor's cell problems: why the distributed tensor does not take these
  /// settings, or "" (petsc only); and the tensor with each rank reading its box and a wrapped halo.
  std::string tensorBoxRefusal(const LatticeLayout& layout, const TensorSettings& settings) const;
  BoxTensor tensorByBox(const std::string& path, const TensorSettings& settings) const;
  /// Throws std::invalid_argument naming the PETSc options that no solve read (misspelt ones).
  void requireOptionsUsed() const;
  /// The report's "engine" entry: name, ranks, and for petsc the KSP/PC types, the DMDA split,
  /// iterations and options (of the distributed solves when they ran: iterations and seconds
  /// summed over them, as over every solve of a whole read).
  nlohmann::json report() const;

 private:
  struct Petsc;
  std::string name_, petsc_options_;
  std::unique_ptr<Petsc> petsc_;
};

}  // namespace poresph::sphdiff
