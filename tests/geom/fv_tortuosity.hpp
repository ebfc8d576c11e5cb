#pragma once
// Test helper, independent of poresph's solver: the finite-volume steady diffusion of TauFactor and
// PoreSpy on a voxel image. One unknown per pore voxel, 7-point (6-connected) stencil, face
// conductance the harmonic mean of the two voxels' D (1 in pore, 0 in solid: pore-pore faces 1,
// pore-solid faces closed), C = 1 / 0 held on the inlet / outlet faces of the gradient axis (z)
// half a voxel from the first / last voxel centres (conductance 2), no flux on the other faces.
// Solved with Eigen's ConjugateGradient. Only pore voxels 6-connected to an end face are unknowns
// (the others form blocks with no held value and carry no flux).
//
//   FvResult r = fvRelativeDiffusivity(mask);   // mask.solid, x fastest, gradient along z
//   double tau_factor = porosity / r.relative_diffusivity;   // TauFactor's tau
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "poresph/medium_file.hpp"

namespace poresph::test {

struct FvResult {
  bool connected = false;             ///< a 6-connected pore path joins inlet and outlet
  double relative_diffusivity = 0.0;  ///< D_eff / D = J / J_open, per total cross-section
  int iterations = 0;
  double residual = 0.0;
};

inline FvResult fvRelativeDiffusivity(const SolidMask& m) {
  const int nx = m.dims[0], ny = m.dims[1], nz = m.dims[2];
  const std::array<std::array<int, 3>, 6> faces{{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
  auto pore = [&](int x, int y, int z) {
    return x >= 0 && y >= 0 && z >= 0 && x < nx && y < ny && z < nz && !m.solid[m.index(x, y, z)];
  };
  // 6-connected reach from each end face.
  auto reach = [&](int z_face) {
    std::vector<std::uint8_t> seen(m.sites(), 0);
    std::vector<std::array<int, 3>> stack;
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        if (pore(x, y, z_face)) seen[m.index(x, y, z_face)] = 1, stack.push_back({x, y, z_face});
    while (!stack.empty()) {
      const auto c = stack.back();
      stack.pop_back();
      for (const auto& f : faces) {
        const int x = c[0] + f[0], y = c[1] + f[1], z = c[2] + f[2];
        if (pore(x, y, z) && !seen[m.index(x, y, z)]) seen[m.index(x, y, z)] = 1, stack.push_back({x, y, z});
      }
    }
    return seen;
  };
  const auto from_in = reach(0), from_out = reach(nz - 1);
  FvResult r;
  std::vector<long> unknown(m.sites(), -1);
  long n = 0;
  for (std::size_t i = 0; i < m.sites(); ++i) {
    if (from_in[i] || from_out[i]) unknown[i] = n++;
    if (from_in[i] && from_out[i]) r.connected = true;
  }
  if (!r.connected) return r;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const long i = unknown[m.index(x, y, z)];
        if (i < 0) continue;
        double diag = 0.0;
        for (const auto& f : faces)
          if (pore(x + f[0], y + f[1], z + f[2])) {
            diag += 1.0;
            t.emplace_back(i, unknown[m.index(x + f[0], y + f[1], z + f[2])], -1.0);
          }
        if (z == 0) diag += 2.0, b[i] += 2.0;  // C = 1 half a voxel below
        if (z == nz - 1) diag += 2.0;          // C = 0 half a voxel above
        t.emplace_back(i, i, diag);
      }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(1e-12);
  cg.setMaxIterations(20 * int(n) + 100);
  cg.compute(a);
  const Eigen::VectorXd c = cg.solve(b);
  r.iterations = int(cg.iterations());
  r.residual = cg.error();
  double flux = 0.0;  // into the outlet
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const long i = unknown[m.index(x, y, nz - 1)];
      if (i >= 0) flux += 2.0 * c[i];
    }
  // The solid-free column: resistance nz per voxel column, flux nx ny / nz.
  r.relative_diffusivity = flux * nz / (double(nx) * ny);
  return r;
}

}  // namespace poresph::test
