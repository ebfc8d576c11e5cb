#pragma once
// PETSc error codes as exceptions carrying PETSc's own first message (the session's error handler
// keeps it instead of printing a traceback on every rank).
//
//   check(KSPSolve(ksp, b, x), "KSPSolve");   // throws std::runtime_error("KSPSolve: <message>")
#include <string>

#include <petscsys.h>

namespace poresph::petsc::detail {

/// The handler Session installs: remembers the first message of an error, prints nothing.
PetscErrorCode rememberError(MPI_Comm, int, const char*, const char*, PetscErrorCode, PetscErrorType, const char*,
                             void*);
/// The message of the latest error, and forgets it.
std::string takeError();

/// Throws std::runtime_error (or Exception) "what: message" when code is not 0.
template <class Exception = std::runtime_error>
void check(PetscErrorCode code, const std::string& what) {
  if (code != 0) throw Exception(what + ": " + takeError());
}

}  // namespace poresph::petsc::detail
