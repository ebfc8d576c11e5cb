#pragma once
// The SPH diffusion operator of METHOD.md section 3 on an arbitrary particle set, as a sparse
// linear system over the dynamic particles:  dC/dt = A C + b.
//   A_ij = V_j K_ij F(r_ij)  (j dynamic),  A_ii = -sum_j V_j K_ij F(r_ij)  (all neighbours j),
//   b_i  = sum_{j held} V_j K_ij F(r_ij) C_j,  K_ij = 4 D_i D_j / (D_i + D_j),  F = -(1/r) dW/dr,
// where held particles (boundaries, or anything not dynamic) keep the value `held[j]`.
// diag(V) A is symmetric because V_i V_j K_ij F_ij is; the steady solve relies on that.
// Unknowns are numbered in cell-list order for memory locality.
#include <cstddef>
#include <vector>

#include <Eigen/SparseCore>

#include "poresph/particle_set.hpp"

namespace poresph::detail {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

struct SphSystem {
  RowMatrix A;
  Eigen::VectorXd b;
  std::vector<std::size_t> particle;   ///< unknown -> particle index
  std::vector<long> unknown;           ///< particle -> unknown, -1 if held
  std::size_t interactions = 0;        ///< ordered interacting pairs (i dynamic, any j)
};

/// D_e [m^2/s] scales the relative diffusivities; h is the smoothing length.
SphSystem buildSphSystem(const ParticleSet& particles, const std::vector<bool>& dynamic,
                         const std::vector<double>& held, double D_e, double h, int threads);

/// Resolves a `threads` setting: 0 = every core OpenMP offers.
int resolveThreads(int threads);

/// Threads for a time loop over `rows` unknowns: at most `threads`, one per 20,000 rows, because a
/// step on a small set is shorter than the barriers that split it (and a busy machine makes
/// waiting threads far slower). The result never depends on it.
int threadsFor(std::size_t rows, int threads);

}  // namespace poresph::detail
