// Session: PetscInitialize / PetscFinalize around the solves, with an error handler that keeps
// PETSc's message for the exception instead of printing a traceback from every rank.
#include "poresph/petsc_session.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

#include <petscsys.h>

#include "petsc_error.hpp"

namespace poresph::petsc {

namespace detail {
namespace {
std::string latest_error;
}

PetscErrorCode rememberError(MPI_Comm, int, const char*, const char*, PetscErrorCode n, PetscErrorType p,
                             const char* message, void*) {
  if (p == PETSC_ERROR_INITIAL) {
    latest_error = message && *message ? message : "";
    if (latest_error.empty()) {
      const char* text = nullptr;
      PetscErrorMessage(n, &text, nullptr);
      latest_error = text ? text : "PETSc error " + std::to_string(int(n));
    }
    std::replace(latest_error.begin(), latest_error.end(), '\n', ' ');
  }
  return n;
}

std::string takeError() {
  std::string m;
  m.swap(latest_error);
  return m.empty() ? "PETSc error" : m;
}
}  // namespace detail

namespace {
// PETSc takes a word that follows a value, or a first word without '-', silently as nothing.
void requireOptionSyntax(const std::string& options) {
  std::istringstream words(options);
  std::string word, previous;
  while (words >> word) {
    const bool name = word.size() > 1 && word[0] == '-' && !std::isdigit(static_cast<unsigned char>(word[1])) &&
                      word[1] != '.';
    const bool after_name = !previous.empty() && previous[0] == '-' &&
                            !std::isdigit(static_cast<unsigned char>(previous[1])) && previous[1] != '.';
    if (!name && !after_name)
      throw std::invalid_argument("PETSc options '" + options + "': '" + word +
                                  "' is neither an option (-name) nor the value of one");
    previous = name ? word : std::string();
  }
}
}  // namespace

Session::Session(const std::string& options) {
  requireOptionSyntax(options);
  if (PetscInitializeNoArguments() != 0) throw std::runtime_error("PETSc could not be initialised");
  PetscPushErrorHandler(detail::rememberError, nullptr);
  if (PetscOptionsInsertString(nullptr, options.c_str()) != 0) {
    const std::string why = detail::takeError();
    PetscFinalize();  // no destructor runs for a half-made session: MPI must still end cleanly
    throw std::invalid_argument("PETSc options '" + options + "': " + why);
  }
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank_);
  MPI_Comm_size(PETSC_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(PETSC_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &node_size_);
  MPI_Comm_free(&node);
}

Session::~Session() {
  PetscPopErrorHandler();
  PetscFinalize();
}

std::string Session::unusedOptions() const {
  PetscInt n = 0;
  char** names = nullptr;
  char** values = nullptr;
  std::string out;
  if (PetscOptionsLeftGet(nullptr, &n, &names, &values) != 0) return out;
  for (PetscInt i = 0; i < n; ++i) {
    out += (out.empty() ? "-" : " -") + std::string(names[i]);
    if (values[i]) out += " " + std::string(values[i]);
  }
  PetscOptionsLeftRestore(nullptr, &n, &names, &values);
  return out;
}

bool Session::listsUnusedOptionsAtExit() const {
  PetscBool list = PETSC_FALSE, set = PETSC_FALSE;
  PetscOptionsGetBool(nullptr, nullptr, "-options_left", &list, &set);
  return set && list;
}

bool Session::allOk(bool ok) const {
  int mine = ok ? 1 : 0, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
  return all == 1;
}

}  // namespace poresph::petsc
