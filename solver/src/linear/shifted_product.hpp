#pragma once
// The product every assembled operator of the solver shares (the general operator's K, each
// multigrid level's Galerkin K): y = gamma base + delta (a diag(mass) + s K) x over a team
// member's piece of the rows (common/team.hpp), then a sync. K is a row-major CSR matrix; each
// row's sum runs in its stored order, so the thread count cannot change a result.
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "common/team.hpp"

namespace poresph::detail {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

/// base = y when null; `grain`: elements of work per row, for the split (team.hpp).
inline void shiftedProduct(const Member& m, const RowMatrix& K, const Eigen::VectorXd& mass,
                           const Eigen::VectorXd& xv, Eigen::VectorXd& yv, double a, double s, double gamma,
                           double delta, const Eigen::VectorXd* basev, std::size_t grain) {
  const int* outer = K.outerIndexPtr();
  const int* inner = K.innerIndexPtr();
  const double* val = K.valuePtr();
  const double* x = xv.data();
  double* y = yv.data();
  const double* base = basev ? basev->data() : y;
  const auto [i0, i1] = m.range(0, std::size_t(K.rows()), grain);
  for (std::size_t i = i0; i < i1; ++i) {
    double sum = 0.0;
    for (int p = outer[i]; p < outer[i + 1]; ++p) sum += val[p] * x[inner[p]];
    const double v = delta * (a * mass[long(i)] * x[i] + s * sum);
    y[i] = gamma != 0.0 ? gamma * base[i] + v : v;
  }
  m.sync();
}

}  // namespace poresph::detail
