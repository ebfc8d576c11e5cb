// SplitCsr: rows merged by insertion (couplings come nearly in column order), then split by owner.
#include "split_csr.hpp"

#include "petsc_error.hpp"

namespace poresph::petsc::detail {

void SplitCsr::reset(PetscInt first, PetscInt local, std::size_t entries_per_row) {
  first_ = first;
  local_ = local;
  for (Csr* c : {&own_, &other_}) {
    c->start.assign(1, 0);
    c->start.reserve(std::size_t(local) + 1);
    c->column.clear();
    c->value.clear();
  }
  const std::size_t most = std::size_t(local) * entries_per_row;
  own_.column.reserve(most + 1);  // never a null array, also for a rank without rows
  own_.value.reserve(most + 1);
  other_.column.reserve(1);
  other_.value.reserve(1);
}

void SplitCsr::beginRow(PetscInt row, double diagonal) { row_.assign(1, {row, diagonal}); }

void SplitCsr::add(PetscInt c, double value) {
  std::size_t at = row_.size();
  while (at > 0 && row_[at - 1].first > c) --at;
  if (at > 0 && row_[at - 1].first == c)
    row_[at - 1].second += value;
  else
    row_.insert(row_.begin() + std::ptrdiff_t(at), {c, value});
}

void SplitCsr::endRow() {
  for (const auto& [c, v] : row_) {
    const bool mine = c >= first_ && c < first_ + local_;
    Csr& to = mine ? own_ : other_;
    to.column.push_back(mine ? c - first_ : c);
    to.value.push_back(v);
  }
  own_.start.push_back(PetscInt(own_.column.size()));
  other_.start.push_back(PetscInt(other_.column.size()));
}

Mat SplitCsr::create() const {
  Mat A = nullptr;
  // PETSc takes the arrays as non-const but does not write them.
  auto& own = const_cast<Csr&>(own_);
  auto& other = const_cast<Csr&>(other_);
  check(MatCreateMPIAIJWithSplitArrays(PETSC_COMM_WORLD, local_, local_, PETSC_DETERMINE, PETSC_DETERMINE,
                                       own.start.data(), own.column.data(), own.value.data(), other.start.data(),
                                       other.column.data(), other.value.data(), &A),
        "MatCreateMPIAIJWithSplitArrays");
  check(MatSetOption(A, MAT_SPD, PETSC_TRUE), "MatSetOption");
  return A;
}

}  // namespace poresph::petsc::detail
