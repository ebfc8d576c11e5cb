#pragma once
// This rank's rows of a distributed sparse matrix, built row by row into the split CSR form that
// MATMPIAIJ keeps (the block of the columns this rank owns, numbered from its first row, and the
// rest by their global row), which MatCreateMPIAIJWithSplitArrays takes without a copy: the
// builder keeps the arrays, so it must outlive the matrix. Columns are sorted within a row; a
// column added twice (two images of one site, a site's own mirror image on the diagonal) is one
// entry with the values summed.
//
//   SplitCsr csr;
//   csr.reset(first_row, local_rows, 27);
//   csr.beginRow(row, diagonal);  csr.add(column, -w);  ...  csr.endRow();   // each local row, in order
//   Mat A = csr.create();          // collective; MAT_SPD set
#include <petscmat.h>

#include <utility>
#include <vector>

namespace poresph::petsc::detail {

class SplitCsr {
 public:
  /// Forgets every row; this rank's rows are first .. first + local - 1, with about
  /// entries_per_row entries each (reserved, touched only as filled).
  void reset(PetscInt first, PetscInt local, std::size_t entries_per_row);
  void beginRow(PetscInt row, double diagonal);
  void add(PetscInt column, double value);
  void endRow();
  /// The matrix of the rows built (all of this rank's), marked symmetric positive definite.
  Mat create() const;

 private:
  struct Csr {
    std::vector<PetscInt> start, column;
    std::vector<PetscScalar> value;
  } own_, other_;
  PetscInt first_ = 0, local_ = 0;
  std::vector<std::pair<PetscInt, double>> row_;
};

}  // namespace poresph::petsc::detail
