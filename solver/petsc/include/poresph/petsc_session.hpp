#pragma once
/// \file petsc_session.hpp
/// MPI and PETSc for the life of one object: the process's PETSc session, on PETSC_COMM_WORLD.
/// Options are PETSc's own (-ksp_*, -pc_*, -log_view ...), from the PETSC_OPTIONS environment
/// variable and then `options`. PETSc errors are returned to poresph::petsc, never printed by
/// PETSc: they come back as exceptions with PETSc's message (one line).
///
/// \code
///   poresph::petsc::Session session("-ksp_monitor");      // under mpirun -np N
///   poresph::petsc::PetscSolver solver;                   // petsc_solver.hpp
///   if (session.rank() == 0) write(report);
/// \endcode
#include <string>

namespace poresph::petsc {

class Session {
 public:
  /// Initialises MPI (if not yet) and PETSc. Throws std::invalid_argument when PETSc cannot parse
  /// `options`, std::runtime_error when it cannot start. One session per process.
  explicit Session(const std::string& options = "");
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ranks on this rank's node (shared memory), to split the cores between them.
  int nodeSize() const { return node_size_; }
  /// Options given but never read so far (misspelt, or not for the solver that ran), as
  /// "-name value ...", or "".
  std::string unusedOptions() const;
  /// -options_left was given (and not false): PETSc itself lists the unused options when the
  /// session ends, from rank 0, so a caller need not refuse them.
  bool listsUnusedOptionsAtExit() const;
  /// Logical AND of `ok` over every rank (collective): to agree on failing together.
  bool allOk(bool ok) const;

 private:
  int rank_ = 0, size_ = 1, node_size_ = 1;
};

}  // namespace poresph::petsc
