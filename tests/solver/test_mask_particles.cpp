// particlesFromMask: one fluid particle per pore site at the site centre, full boundary layers at
// -(j + 1/2) dx and L + (j + 1/2) dx (METHOD.md section 4), volumes dx^dim.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "poresph/mask_particles.hpp"

TEST(MaskParticles, ThreeDColumnFollowsTheGeometryConvention) {
  const double dx = 2e-4;
  poresph::SolidMask m = poresph::openMask({3, 4, 5}, dx);
  m.solid[m.index(1, 2, 3)] = 1;
  const poresph::ParticleSet p = poresph::particlesFromMask(m, 3, 2);
  EXPECT_EQ(p.dim, 3);
  EXPECT_EQ(p.axis, 2);
  EXPECT_DOUBLE_EQ(p.length(), 5 * dx);
  EXPECT_DOUBLE_EQ(p.columnVolume(), 3 * 4 * 5 * dx * dx * dx);
  std::size_t fluid = 0, inlet = 0, outlet = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_DOUBLE_EQ(p.volume[i], dx * dx * dx);
    EXPECT_EQ(p.diffusivity[i], 1.0);
    // Every coordinate is a half-integer multiple of dx.
    for (int a = 0; a < 3; ++a) {
      const double u = p.position[i][a] / dx - 0.5;
      EXPECT_NEAR(u, std::round(u), 1e-9);
    }
    const double z = p.position[i][2];
    switch (p.kind[i]) {
      case poresph::Kind::Fluid:
        ++fluid;
        EXPECT_GT(z, 0.0);
        EXPECT_LT(z, p.length());
        EXPECT_FALSE(std::abs(p.position[i][0] - 1.5 * dx) < 1e-12 && std::abs(p.position[i][1] - 2.5 * dx) < 1e-12 &&
                     std::abs(z - 3.5 * dx) < 1e-12);  // the solid site
        break;
      case poresph::Kind::Inlet:
        ++inlet;
        EXPECT_GT(z, -3 * dx);
        EXPECT_LT(z, 0.0);
        break;
      case poresph::Kind::Outlet:
        ++outlet;
        EXPECT_GT(z, p.length());
        EXPECT_LT(z, p.length() + 3 * dx);
        break;
    }
  }
  EXPECT_EQ(fluid, 3u * 4u * 5u - 1u);
  EXPECT_EQ(inlet, 3u * 4u * 3u);
  EXPECT_EQ(outlet, 3u * 4u * 3u);
}

TEST(MaskParticles, TwoDKeepsTheThirdCoordinateZero) {
  const poresph::ParticleSet p = poresph::particlesFromMask(poresph::openMask({6, 8, 1}, 1e-4), 2, 0, 2);
  EXPECT_EQ(p.size(), 6u * 8u + 2u * 2u * 8u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.position[i][2], 0.0);
    EXPECT_DOUBLE_EQ(p.volume[i], 1e-8);
  }
  EXPECT_THROW(poresph::particlesFromMask(poresph::openMask({6, 8, 2}, 1e-4), 2, 0), std::invalid_argument);
  EXPECT_THROW(poresph::particlesFromMask(poresph::openMask({6, 8, 1}, 1e-4), 2, 2), std::invalid_argument);
  EXPECT_THROW(poresph::openMask({0, 8, 1}, 1e-4), std::invalid_argument);
}
