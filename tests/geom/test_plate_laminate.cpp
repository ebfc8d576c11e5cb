// Convergence of the plate sub-voxel treatment against an exact reference: a tilted laminate of
// plates (examples/helpers/plate_laminate.hpp: parallel solid slabs, normal (0, p, q), one period
// per unit cell) has pore-space tau_xx = 1 and tau_zz = (p^2 + q^2) / p^2 = 1 / cos^2 A (the column
// with periodic sides, 1 / d_p,aa). Solved as its periodic cell on the SPH lattice operator with
// the staircase and with mkmedium --subvoxel on's volumes and pair apertures
// (geom::cuboidUnionBoxVolume on the slabs), at 16, 32 and 64 sites per unit length.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../../examples/helpers/plate_laminate.hpp"

namespace {

struct Errors {
  double staircase[3], subvoxel[3];
};

Errors relativeErrors(const cell_problem::PlateLaminate& lam, int axis) {
  Errors e{};
  const int sites[3] = {16, 32, 64};
  for (int k = 0; k < 3; ++k) {
    const double exact = lam.exactTau(axis);
    e.staircase[k] = cell_problem::laminateCell(lam, sites[k], false, axis).tau / exact - 1.0;
    e.subvoxel[k] = cell_problem::laminateCell(lam, sites[k], true, axis).tau / exact - 1.0;
    std::printf("p:q %d:%d axis %c, %d sites: staircase %+.4f %%, sub-voxel %+.4f %%\n", lam.p, lam.q, "xyz"[axis],
                sites[k], 100 * e.staircase[k], 100 * e.subvoxel[k]);
  }
  return e;
}

}  // namespace

TEST(PlateLaminate, ExactReferenceIsTheTiltedLaminatesTensor) {
  const cell_problem::PlateLaminate lam{2, 1, 0.5, 0.13};
  EXPECT_NEAR(lam.angleDeg(), std::atan(0.5) * 180.0 / 3.14159265358979323846, 1e-12);
  EXPECT_NEAR(lam.exactTau(2), 1.0 / std::pow(std::cos(std::atan(0.5)), 2), 1e-12);  // 1.25
  EXPECT_DOUBLE_EQ(lam.exactTau(0), 1.0);
}

TEST(PlateLaminate, SubvoxelConvergesFasterThanTheStaircase) {
  for (const cell_problem::PlateLaminate lam : {cell_problem::PlateLaminate{1, 1, 0.5, 0.13},
                                                cell_problem::PlateLaminate{2, 1, 0.5, 0.13}})
    for (int axis : {0, 2}) {
      const Errors e = relativeErrors(lam, axis);
      for (int k = 0; k < 3; ++k) {
        // the sub-voxel error at least five times smaller at every resolution, and both high
        EXPECT_LT(std::abs(e.subvoxel[k]), 0.2 * std::abs(e.staircase[k])) << "level " << k;
        EXPECT_GT(e.staircase[k], 0.01) << "level " << k;
      }
      EXPECT_LT(std::abs(e.subvoxel[1]), 5e-3);  // within 0.5 % at 32 sites per period
      const double order = std::log(std::abs(e.subvoxel[0] / e.subvoxel[2])) / std::log(4.0);
      EXPECT_GT(order, 1.2) << "p:q " << lam.p << ":" << lam.q << " axis " << axis;
      const double staircase_order = std::log(e.staircase[0] / e.staircase[2]) / std::log(4.0);
      EXPECT_NEAR(staircase_order, 1.0, 0.2);  // the staircase is first order
    }
}
