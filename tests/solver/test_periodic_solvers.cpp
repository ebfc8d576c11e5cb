// Periodic faces and the tortuosity tensor (issue 13): exact references (solid-free cells, the
// laminate's arithmetic and harmonic means), invariance under a periodic shift, the lattice and
// general paths against each other, and the tensor against the periodic column.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "lattice_column.hpp"
#include "poresph/analysis.hpp"
#include "poresph/kernel.hpp"
#include "poresph/steady.hpp"
#include "poresph/tensor.hpp"
#include "poresph/transient.hpp"

namespace {

using poresph::ParticleSet;
using poresph::test::latticeColumn;

constexpr double kDx = 1e-4;

// A pseudo-random porous pattern that is not symmetric under any lattice symmetry.
bool speckle(int i, int j, int k) {
  const unsigned h = unsigned(i * 73856093) ^ unsigned(j * 19349663) ^ unsigned(k * 83492791);
  return (h % 7u) < 3u;
}

// The same pattern rolled by `s` sites along x over a period of n.
poresph::test::SiteFn rolled(poresph::test::SiteFn f, int s, int n) {
  return [=](int i, int j, int k) { return f((i + s) % n, j, k); };
}

poresph::SteadySettings steadyWith(bool general, std::array<bool, 3> wrap) {
  poresph::SteadySettings s;
  s.general_path = general;
  s.wrap = wrap;
  s.tolerance = 1e-12;
  return s;
}

TEST(Periodic, SolidFreeCellHasTheIdentityTensor) {
  for (bool general : {false, true}) {
    for (int dim : {2, 3}) {
      ParticleSet p = latticeColumn(dim, {8, 9, 10}, kDx, dim - 1, {}, {}, 0);
      poresph::TensorSettings s;
      s.general_path = general;
      const poresph::TensorResult t = poresph::solveTensor(p, s);
      EXPECT_EQ(t.lattice_path, !general);
      for (int b = 0; b < dim; ++b)
        for (int a = 0; a < dim; ++a) EXPECT_NEAR(t.d_p[b][a], a == b ? 1.0 : 0.0, 1e-9) << dim << "-D " << b << a;
      EXPECT_NEAR(t.porosity, 1.0, 1e-12);
    }
  }
}

// A steady column whose lateral faces are wrapped does not depend on where the period starts;
// between walls it does (so the test can tell the two apart).
TEST(Periodic, SteadyTauIsInvariantUnderAPeriodicShift) {
  const int n = 12;
  const ParticleSet a = latticeColumn(3, {n, 10, 16}, kDx, 2, speckle);
  const ParticleSet b = latticeColumn(3, {n, 10, 16}, kDx, 2, rolled(speckle, 5, n));
  for (bool general : {false, true}) {
    const auto s = steadyWith(general, {true, true, false});
    const poresph::SteadyResult ra = poresph::solveSteady(a, s), rb = poresph::solveSteady(b, s);
    ASSERT_TRUE(ra.connected);
    EXPECT_EQ(ra.lattice_path, !general);
    EXPECT_NEAR(ra.tau, rb.tau, 1e-8 * ra.tau) << "general " << general;
    const auto w = steadyWith(general, {false, false, false});
    EXPECT_GT(std::abs(poresph::solveSteady(a, w).tau - poresph::solveSteady(b, w).tau), 1e-4);
  }
}

TEST(Periodic, LatticeAndGeneralPathsAgree) {
  const ParticleSet p = latticeColumn(3, {10, 12, 14}, kDx, 2, speckle);
  const poresph::SteadyResult l = poresph::solveSteady(p, steadyWith(false, {true, true, false}));
  const poresph::SteadyResult g = poresph::solveSteady(p, steadyWith(true, {true, true, false}));
  EXPECT_TRUE(l.lattice_path);
  EXPECT_NEAR(l.tau, g.tau, 1e-8 * g.tau);

  const ParticleSet cell = latticeColumn(3, {10, 12, 14}, kDx, 2, speckle, {}, 0);
  poresph::TensorSettings ts;
  const poresph::TensorResult tl = poresph::solveTensor(cell, ts);
  ts.general_path = true;
  const poresph::TensorResult tg = poresph::solveTensor(cell, ts);
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(tl.d_p[b][a], tg.d_p[b][a], 1e-7) << b << a;
}

// Every transient integrator on a wrapped lattice (Heun's stencil in double and float, in 3-D and
// 2-D; BDF2's matrix-free CG) against the general path's.
TEST(Periodic, TransientPathsAgree) {
  struct Case {
    int dim;
    poresph::Integrator scheme;
    bool single;
    double tolerance;
  };
  for (const Case k : {Case{3, poresph::Integrator::Heun, false, 1e-7}, Case{3, poresph::Integrator::Heun, true, 1e-5},
                       Case{2, poresph::Integrator::Heun, false, 1e-7}, Case{3, poresph::Integrator::BDF2, false, 1e-7}}) {
    const ParticleSet p = latticeColumn(k.dim, {8, 9, 12}, kDx, k.dim - 1, speckle);
    const poresph::Integrator scheme = k.scheme;
    poresph::TransientSettings s;
    s.integrator = scheme;
    s.single_precision = k.single;
    s.wrap = {true, k.dim == 3, false};
    s.output_tv = {0.05, 0.2};
    s.snapshot_tv = {0.2};
    s.cg_tolerance = 1e-12;  // the two paths have different preconditioners
    const poresph::TransientResult l = poresph::runTransient(p, s);
    s.general_path = true;
    s.single_precision = false;
    const poresph::TransientResult g = poresph::runTransient(p, s);
    EXPECT_TRUE(l.lattice_path);
    EXPECT_FALSE(g.lattice_path);
    ASSERT_EQ(l.snapshots.size(), 1u);
    double worst = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, std::abs(l.snapshots[0][i] - g.snapshots[0][i]));
    EXPECT_LT(worst, k.tolerance) << k.dim << "-D scheme " << int(scheme) << " float " << k.single;
    // Periodic faces differ from walls on this medium.
    s.wrap = {false, false, false};
    const poresph::TransientResult w = poresph::runTransient(p, s);
    double apart = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) apart = std::max(apart, std::abs(w.snapshots[0][i] - g.snapshots[0][i]));
    EXPECT_GT(apart, 1e-3);
  }
}

}  // namespace

namespace {

// Layers of relative diffusivity 1 and 0.1 whose normal is (k1, k2) / |k| in the x-y plane: the
// pattern is periodic over the L x L box. Exact: D_par = arithmetic mean, D_perp = harmonic mean.
struct Laminate {
  int k1, k2, n;
  bool fast(int i, int j) const {
    const double phase = (k1 * (i + 0.5) + k2 * (j + 0.5)) / n;
    return phase - std::floor(phase) < 0.5;
  }
  double diffusivity(int i, int j) const { return fast(((i % n) + n) % n, ((j % n) + n) % n) ? 1.0 : 0.1; }
  double fastFraction() const {
    int c = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) c += fast(i, j);
    return double(c) / (n * n);
  }
  double normalAngleDeg() const { return std::atan2(double(k1), double(k2)) * 180.0 / M_PI; }
};

// Layers along a lattice axis: with the gradient along them chi = 0, so D_par is the pair sum
// sum_ij K(D_i, D_j) F(r_ij) d_ij,x^2 exactly (the harmonic pair means of the diagonal bonds that
// cross an interface make it fall below the arithmetic mean, by O(dx / thickness)); across them
// the bonds are in series and D_perp is the harmonic mean exactly.
TEST(Tensor, AlignedLaminateMatchesTheOperatorsExactValues) {
  for (const Laminate lam : {Laminate{0, 4, 64}, Laminate{4, 0, 64}}) {
    const ParticleSet cell = latticeColumn(2, {lam.n, lam.n, 1}, kDx, 1, {},
                                           [&](int i, int j, int) { return lam.diffusivity(i, j); }, 0);
    const poresph::TensorResult t = poresph::solveTensor(cell);
    const poresph::CubicSpline kernel(2, kDx);
    const int along = lam.k1 == 0 ? 0 : 1;  // the lab axis along the layers
    double pair = 0.0, free = 0.0;
    for (int j = 0; j < lam.n; ++j)
      for (int i = 0; i < lam.n; ++i)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            if (di == 0 && dj == 0) continue;
            const double r = std::hypot(di, dj) * kDx, d2 = std::pow(along == 0 ? di : dj, 2);
            pair += poresph::pairDiffusivity(lam.diffusivity(i, j), lam.diffusivity(i + di, j + dj)) * kernel.F(r) * d2;
            free += poresph::pairDiffusivity(1.0, 1.0) * kernel.F(r) * d2;
          }
    const double phi = lam.fastFraction(), par = pair / free, perp = 1.0 / (phi + (1 - phi) / 0.1);
    EXPECT_NEAR(t.principal_tau[0], 1.0 / par, 1e-8);
    EXPECT_NEAR(t.principal_tau[1], 1.0 / perp, 1e-8);
    EXPECT_NEAR(t.axis_angle_deg[1], lam.normalAngleDeg(), 1e-6);
  }
}

// Tilted layers tens of sites thick: the continuum laminate within 1 %, its normal within 1 deg.
TEST(Tensor, TiltedLaminateGivesArithmeticAndHarmonicMeansOnItsAxes) {
  for (const Laminate lam : {Laminate{1, 2, 224}, Laminate{1, 1, 128}, Laminate{0, 1, 96}, Laminate{1, 0, 96}}) {
    const ParticleSet cell = latticeColumn(2, {lam.n, lam.n, 1}, kDx, 1, {},
                                           [&](int i, int j, int) { return lam.diffusivity(i, j); }, 0);
    const poresph::TensorResult t = poresph::solveTensor(cell);
    const double phi = lam.fastFraction();
    const double par = phi + (1 - phi) * 0.1, perp = 1.0 / (phi + (1 - phi) / 0.1);
    EXPECT_NEAR(t.principal_tau[0], 1.0 / par, 0.01 / par) << lam.k1 << "," << lam.k2;
    EXPECT_NEAR(t.principal_tau[1], 1.0 / perp, 0.01 / perp) << lam.k1 << "," << lam.k2;
    // principal_tau[1] (the slow direction) lies along the layers' normal.
    EXPECT_NEAR(t.axis_angle_deg[1], lam.normalAngleDeg(), 1.0) << lam.k1 << "," << lam.k2;
    EXPECT_LT(t.symmetry_defect, 1e-8);
  }
}

}  // namespace

namespace {

// The column readings of an anisotropic medium (issue 13's hypothesis, its steady half): a column
// with periodic sides measures 1 / d_p,zz (open-sided), one between no-flux walls tends to
// (d_p^-1)_zz (confined) as it lengthens, once it is several periods wide (a wall that cuts the
// layers has a boundary layer about a period thick: at W = one period, 8 W long, the walled column
// reads 3.5 % above the confined value). A 45-degree laminate, W = 4 periods.
TEST(Tensor, LaminateColumnsReadOpenSidedWithPeriodicSidesAndConfinedBetweenWalls) {
  const Laminate lam{4, 4, 64};
  auto d = [&](int i, int j, int) { return j < 0 ? 1.0 : lam.diffusivity(i, j); };
  const ParticleSet cell = latticeColumn(2, {lam.n, lam.n, 1}, kDx, 1, {}, d, 0);
  const poresph::TensorResult t = poresph::solveTensor(cell);
  ASSERT_GT(t.confined_tau[1], 1.2 * t.open_sided_tau[1]);  // the two readings are far apart
  std::vector<double> walls, periodic, lateral_periodic, lateral_walls;
  for (int periods : {2, 8}) {
    const int L = periods * lam.n;
    auto dc = [&](int i, int j, int k) { return j >= L ? 1.0 : d(i, j, k); };
    const ParticleSet col = latticeColumn(2, {lam.n, L, 1}, kDx, 1, {}, dc);
    const poresph::SteadyResult p = poresph::solveSteady(col, steadyWith(true, {true, false, false}));
    const poresph::SteadyResult w = poresph::solveSteady(col, steadyWith(true, {false, false, false}));
    periodic.push_back(p.tau);
    walls.push_back(w.tau);
    lateral_periodic.push_back(p.flux_direction[0]);
    lateral_walls.push_back(w.flux_direction[0]);
    EXPECT_EQ(p.flux_direction[1], 1.0);
  }
  // With periodic sides the column carries the tensor's mean lateral flux, d_p,xy / d_p,yy per unit
  // axial flux; between walls only what the ends turn sideways, fading as 1 / L.
  const double lateral = t.d_p[0][1] / t.d_p[1][1];
  EXPECT_GT(std::abs(lateral), 0.2);
  EXPECT_NEAR(lateral_periodic[1], lateral, 0.01 * std::abs(lateral));
  EXPECT_LT(std::abs(lateral_walls[1]), 0.1 * std::abs(lateral));
  EXPECT_LT(std::abs(lateral_walls[1]), 0.5 * std::abs(lateral_walls[0]));
  // 8 W long: the ends' resistance (boundary layers of D = 1) has faded to a few 1e-3.
  EXPECT_NEAR(periodic[1], t.open_sided_tau[1], 0.005 * t.open_sided_tau[1]);
  EXPECT_NEAR(walls[1], t.confined_tau[1], 0.01 * t.confined_tau[1]);
  EXPECT_LT(std::abs(periodic[1] - t.open_sided_tau[1]), std::abs(periodic[0] - t.open_sided_tau[1]));
  EXPECT_LT(std::abs(walls[1] - t.confined_tau[1]), std::abs(walls[0] - t.confined_tau[1]));
}

}  // namespace

namespace {

// A solid row across the cell: no path along y, so tau along y is infinite (not NaN, not huge),
// while along x the cell is a set of open channels.
TEST(Tensor, AxisWithoutAPercolatingPathHasInfiniteTau) {
  const ParticleSet cell = latticeColumn(2, {12, 10, 1}, kDx, 1, [](int, int j, int) { return j == 4; }, {}, 0);
  const poresph::TensorResult t = poresph::solveTensor(cell);
  EXPECT_TRUE(std::isinf(t.principal_tau[1]));
  EXPECT_TRUE(std::isinf(t.open_sided_tau[1]));
  EXPECT_TRUE(std::isinf(t.confined_tau[1]));
  EXPECT_TRUE(std::isfinite(t.principal_tau[0]));
  EXPECT_NEAR(t.axis_angle_deg[1], 0.0, 1e-6);  // the blocked direction is the gradient axis
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a) EXPECT_FALSE(std::isnan(t.tau[b][a])) << b << a;

  // Circles whose lattice images touch in both directions: no path at all.
  const ParticleSet closed = latticeColumn(2, {20, 20, 1}, kDx, 1, [](int i, int j, int) {
    const double u = i % 10 + 0.5 - 5.0, v = j % 10 + 0.5 - 5.0;
    return u * u + v * v < 4.75 * 4.75;
  }, {}, 0);
  const poresph::TensorResult none = poresph::solveTensor(closed);
  EXPECT_TRUE(std::isinf(none.principal_tau[0]));
  EXPECT_TRUE(std::isinf(none.principal_tau[1]));
}

}  // namespace

namespace {

// Simple cubic spheres and the 2-D square circle array: cubic symmetry makes the tensor
// isotropic, and a column with periodic sides, several cells long, reads its diagonal. (Spheres
// of radius 4.75 at pitch 10, 2 x 2 x 8 cells: tensor 1.4562, periodic column 1.4471, as an
// independent solve of the same operator gives in issue 14.)
TEST(Tensor, CubicArraysAreIsotropicAndTheirPeriodicColumnReadsTheDiagonal) {
  for (int dim : {2, 3}) {
    const int pitch = 10;
    const double radius = dim == 3 ? 4.75 : 4.0;  // solid fraction 0.45 in 3-D, 0.50 in 2-D
    auto solid = [&](int i, int j, int k) {
      const double u = i % pitch + 0.5 - pitch / 2.0, v = j % pitch + 0.5 - pitch / 2.0,
                   w = dim == 3 ? k % pitch + 0.5 - pitch / 2.0 : 0.0;
      return u * u + v * v + w * w < radius * radius;
    };
    const ParticleSet cell = latticeColumn(dim, {2 * pitch, 2 * pitch, 2 * pitch}, kDx, dim - 1, solid, {}, 0);
    const poresph::TensorResult t = poresph::solveTensor(cell);
    EXPECT_TRUE(t.lattice_path);
    for (int b = 0; b < dim; ++b)
      for (int a = 0; a < dim; ++a)
        EXPECT_NEAR(t.d_p[b][a], a == b ? t.d_p[0][0] : 0.0, 1e-8) << dim << "-D " << b << a;
    EXPECT_GT(t.principal_tau[0], 1.2);
    std::array<int, 3> n{2 * pitch, 2 * pitch, 2 * pitch};
    n[std::size_t(dim - 1)] = 8 * pitch;
    const ParticleSet column = latticeColumn(dim, n, kDx, dim - 1, solid);
    const double tau = poresph::solveSteady(column, steadyWith(false, {true, dim == 3, false})).tau;
    // The ends (a fluid face against the reservoir) fade as 1 / length: 8 cells leave about 1 %.
    EXPECT_NEAR(tau, t.open_sided_tau[std::size_t(dim - 1)], 0.015 * tau) << dim << "-D";
  }
}

}  // namespace

namespace {

// Walls on the cell faces of simple cubic spheres are mirror planes of the medium: with mirror
// images the walled column must read exactly what the periodic one reads (the periodic solution is
// symmetric about those planes), on every path; plain walls read 4.6 % more (issue 14: 1.514
// against 1.447 from an independent solve).
TEST(Mirror, WallsOnSymmetryPlanesReadAsPeriodicFaces) {
  const int pitch = 10;
  auto solid = [&](int i, int j, int k) {
    const double u = i % pitch + 0.5 - pitch / 2.0, v = j % pitch + 0.5 - pitch / 2.0, w = k % pitch + 0.5 - pitch / 2.0;
    return u * u + v * v + w * w < 4.75 * 4.75;
  };
  const ParticleSet column = latticeColumn(3, {2 * pitch, 2 * pitch, 8 * pitch}, kDx, 2, solid);
  for (bool general : {false, true}) {
    poresph::SteadySettings s = steadyWith(general, {true, true, false});
    const double periodic = poresph::solveSteady(column, s).tau;
    s.wrap = {false, false, false};
    const double walls = poresph::solveSteady(column, s).tau;
    s.mirror = {true, true, false};
    const poresph::SteadyResult m = poresph::solveSteady(column, s);
    EXPECT_EQ(m.lattice_path, !general);
    EXPECT_NEAR(m.tau, periodic, 1e-8 * periodic) << "general " << general;
    EXPECT_NEAR(periodic, 1.4471, 1e-4);
    EXPECT_NEAR(walls, 1.514, 2e-3);
  }
}

TEST(Mirror, TransientMirrorEqualsPeriodicOnASymmetricMedium) {
  // Mirror-symmetric in x and y about the box's faces: a pattern that is even about the centre
  // planes of a periodic cell and is cut there.
  auto solid = [](int i, int j, int k) {
    const int u = std::min(i, 11 - i), v = std::min(j, 9 - j);
    return ((u * 7 + v * 3 + k * 5) % 11) < 4;
  };
  for (int dim : {3, 2}) {
    const ParticleSet p = latticeColumn(dim, {12, 10, 14}, kDx, dim - 1, solid);
    for (poresph::Integrator scheme : {poresph::Integrator::Heun, poresph::Integrator::BDF2}) {
      for (bool single : {false, true}) {
        if (single && scheme != poresph::Integrator::Heun) continue;
        poresph::TransientSettings s;
        s.integrator = scheme;
        s.single_precision = single;
        s.cg_tolerance = 1e-12;
        s.output_tv = {0.1};
        s.snapshot_tv = {0.1};
        s.mirror = {true, dim == 3, false};
        const poresph::TransientResult m = poresph::runTransient(p, s);
        // The periodic cell of the mirrored medium is twice as wide: build it and compare.
        const ParticleSet doubled = latticeColumn(dim, {24, dim == 3 ? 20 : 10, 14}, kDx, dim - 1,
                                                  [&](int i, int j, int k) {
                                                    return solid(i < 12 ? i : 23 - i, j < 10 ? j : 19 - j, k);
                                                  });
        s.mirror = {false, false, false};
        s.wrap = {true, dim == 3, false};
        s.single_precision = false;
        const poresph::TransientResult w = poresph::runTransient(doubled, s);
        // Match particles by position.
        std::map<std::array<long, 3>, double> at;
        for (std::size_t i = 0; i < doubled.size(); ++i)
          at[{std::lround(doubled.position[i][0] / kDx * 2), std::lround(doubled.position[i][1] / kDx * 2),
              std::lround(doubled.position[i][2] / kDx * 2)}] = w.snapshots[0][i];
        double worst = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i)
          worst = std::max(worst, std::abs(m.snapshots[0][i] - at.at({std::lround(p.position[i][0] / kDx * 2),
                                                                       std::lround(p.position[i][1] / kDx * 2),
                                                                       std::lround(p.position[i][2] / kDx * 2)})));
        EXPECT_LT(worst, single ? 1e-5 : 1e-9) << dim << "-D scheme " << int(scheme) << " float " << single;
      }
    }
  }
}

}  // namespace

namespace {

// The free column's transient tau carries the walls' missing kernel support (docs/SPHDIFF.md,
// --n1-check); mirror faces remove it: 2-D 40 sites wide +0.85 % -> +0.02 %, 3-D 20 wide
// +3.2 % -> +0.05 % at T_v = 0.2.
TEST(Mirror, FreeColumnTransientHasNoWallBias) {
  for (int dim : {2, 3}) {
    const ParticleSet col = latticeColumn(dim, {dim == 3 ? 20 : 40, dim == 3 ? 20 : 60, 30}, kDx, dim - 1);
    std::array<double, 2> tau{};
    for (int m = 0; m < 2; ++m) {
      poresph::AnalysisSettings s;
      s.transient.integrator = poresph::Integrator::BDF2;
      s.transient.output_tv = {0.1, 0.2};
      s.tau_at = 0.2;
      s.steady = false;
      s.transient.mirror = {m == 1, m == 1 && dim == 3, false};
      tau[std::size_t(m)] = poresph::analyse(col, s).tau;
    }
    EXPECT_GT(tau[0] - 1.0, 5e-3) << dim << "-D walls";
    EXPECT_LT(std::abs(tau[1] - 1.0), 1e-3) << dim << "-D mirror";
  }
}

}  // namespace
