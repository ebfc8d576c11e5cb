// cellProblemShift, requireCellSolveConverged and completeTensor (cell_tensor.hpp): the tensor
// algebra by Eigen's self-adjoint eigen-solver.
#include "poresph/cell_tensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "common/validate.hpp"

namespace poresph {

double cellProblemShift(double free_diffusivity, double dx) { return 1e-12 * free_diffusivity / (dx * dx); }

void requireCellSolveConverged(const SystemSolve& r, int axis) {
  if (!r.converged)
    throw std::runtime_error(std::string("tensor: CG did not converge along ") + "xyz"[axis] + ": residual " +
                             detail::num(r.residual) + " after " + std::to_string(r.iterations) + " iterations" +
                             (r.failure.empty() ? "" : " (" + r.failure + ")"));
}

void completeTensor(TensorResult& t, int gradient_axis) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int dim = t.dim;
  Eigen::MatrixXd dp(dim, dim);
  for (int b = 0; b < dim; ++b)
    for (int a = 0; a < dim; ++a) dp(b, a) = t.d_p[std::size_t(b)][std::size_t(a)];
  t.symmetry_defect = (dp - dp.transpose()).norm() / dp.norm();

  const Eigen::MatrixXd sym = 0.5 * (dp + dp.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sym);
  // d_p is relative to free solution, so a percolating direction has d_p of order 1 / tau; below
  // 1e-6 (tau above 10^6) it is what the singular system's shift leaves where no path exists.
  constexpr double floor = 1e-6;
  Eigen::VectorXd inv(dim);
  for (int k = 0; k < dim; ++k) inv[k] = eig.eigenvalues()[k] > floor ? 1.0 / eig.eigenvalues()[k] : kInf;
  // Ascending tau = descending d_p: Eigen sorts eigenvalues ascending.
  for (int k = 0; k < dim; ++k) {
    const int e = dim - 1 - k;
    Eigen::VectorXd axis = eig.eigenvectors().col(e);
    if (axis[gradient_axis] < 0.0) axis = -axis;
    t.principal_tau[std::size_t(k)] = inv[e];
    for (int c = 0; c < dim; ++c) t.principal_axes[std::size_t(k)][std::size_t(c)] = axis[c];
    t.axis_angle_deg[std::size_t(k)] = std::acos(std::min(1.0, std::abs(axis[gradient_axis]))) * 180.0 / M_PI;
  }
  for (int b = 0; b < dim; ++b) {
    t.open_sided_tau[std::size_t(b)] = dp(b, b) > floor ? 1.0 / dp(b, b) : kInf;
    for (int a = 0; a < dim; ++a) {
      // tau = sum_k v_k v_k^T / d_k: finite only where no non-percolating direction contributes.
      double v = 0.0;
      for (int k = 0; k < dim; ++k) {
        const double c = eig.eigenvectors()(b, k) * eig.eigenvectors()(a, k);
        if (inv[k] < kInf) {
          v += inv[k] * c;
        } else if (std::abs(c) > 1e-12) {
          v = std::copysign(kInf, c);
          break;
        }
      }
      t.tau[std::size_t(b)][std::size_t(a)] = v;
    }
    t.confined_tau[std::size_t(b)] = t.tau[std::size_t(b)][std::size_t(b)];
  }
}

}  // namespace poresph
