#pragma once
// The product every assembled operator of the solver shares (the general operator's K, each
// multigrid level's Galerkin K): y = gamma base + delta (a diag(mass) + s K) x over a team
// member's piece of the rows (common/team.hpp), then a sync. K is a row-major CSR matrix; each
// row's sum runs in its stored order, so the thread count cannot change a result.
#include <cstddef>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "common/team.hpp"

namespace poresph::detail {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
using FloatMatrix = Eigen::SparseMatrix<float, Eigen::RowMajor, int>;

/// Rows [i0, i1) of y = gamma base + delta (a diag(mass) + s K) x for a float CSR matrix, vectorised
/// (gathers) and compiled for AVX-512, AVX2 and the baseline (shifted_product.cpp); each row's
/// sum runs in the same lanes on every clone's width... see there.
void floatRowsProduct(const int* outer, const int* inner, const float* val, const float* mass, const float* x,
                      float* y, const float* base, float a, float s, float gamma, float delta, std::size_t i0,
                      std::size_t i1);

/// base = y when null; `grain`: elements of work per row, for the split (team.hpp). Scalar: the
/// storage and arithmetic (double; float for the multigrid's coarse levels, vectorised).
template <class Scalar>
void shiftedProduct(const Member& m, const Eigen::SparseMatrix<Scalar, Eigen::RowMajor, int>& K,
                    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& mass, const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& xv,
                    Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& yv, double a, double s, double gamma, double delta,
                    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>* basev, std::size_t grain) {
  const int* outer = K.outerIndexPtr();
  const int* inner = K.innerIndexPtr();
  const Scalar* val = K.valuePtr();
  const Scalar* x = xv.data();
  Scalar* y = yv.data();
  const Scalar* base = basev ? basev->data() : y;
  const auto [i0, i1] = m.range(0, std::size_t(K.rows()), grain);
  if constexpr (std::is_same_v<Scalar, float>) {
    floatRowsProduct(outer, inner, val, mass.data(), x, y, base, float(a), float(s), float(gamma), float(delta), i0, i1);
  } else {
    for (std::size_t i = i0; i < i1; ++i) {
      Scalar sum = 0;
      for (int p = outer[i]; p < outer[i + 1]; ++p) sum += val[p] * x[inner[p]];
      const Scalar v = delta * (a * mass[long(i)] * x[i] + s * sum);
      y[i] = gamma != 0.0 ? gamma * base[i] + v : v;
    }
  }
  m.sync();
}

}  // namespace poresph::detail
