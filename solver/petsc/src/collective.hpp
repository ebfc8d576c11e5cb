#pragma once
// Runs a step of a distributed solve on every rank of PETSC_COMM_WORLD; if it throws on any,
// every rank throws the same: the message and kind (MediumError, std::invalid_argument, else
// std::runtime_error) of the lowest rank that failed, so no rank waits in a collective call the
// others left. Collective.
//
//   LatticeBoxSites b = collectively([&] { return readLatticeBox(layout, box); });
#include <mpi.h>

#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <petscsys.h>

#include "poresph/medium_file.hpp"

namespace poresph::petsc::detail {

template <class Fn>
auto collectively(Fn&& fn) -> decltype(fn()) {
  enum Kind : int { kNone = 0, kMedium, kArgument, kOther };
  int kind = kNone;
  std::string what;
  std::optional<decltype(fn())> value;
  try {
    value.emplace(fn());
  } catch (const MediumError& e) {
    kind = kMedium, what = e.what();
  } catch (const std::invalid_argument& e) {
    kind = kArgument, what = e.what();
  } catch (const std::exception& e) {
    kind = kOther, what = e.what();
  }
  int rank = 0, ranks = 1;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  const int mine = kind == kNone ? ranks : rank;
  int first = ranks;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
  if (first == ranks) return std::move(*value);
  int head[2] = {kind, int(what.size())};
  MPI_Bcast(head, 2, MPI_INT, first, PETSC_COMM_WORLD);
  what.resize(std::size_t(head[1]));
  MPI_Bcast(what.data(), head[1], MPI_CHAR, first, PETSC_COMM_WORLD);
  if (head[0] == kMedium) throw MediumError(what);
  if (head[0] == kArgument) throw std::invalid_argument(what);
  throw std::runtime_error(what);
}

}  // namespace poresph::petsc::detail
