// The lattice multigrid preconditioner and its CG: the cycle is a symmetric positive definite
// operator (what CG needs), the lattice operator equals the assembled general one, CG on a shifted
// system (a I + s K) matches Eigen's sparse Cholesky, and iteration counts stay flat as the
// medium grows (a broken hierarchy shows as counts that grow with size).
#include <gtest/gtest.h>
#include <gsl/gsl_rng.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "discretisation/general_operator.hpp"
#include "discretisation/lattice_connectivity.hpp"
#include "discretisation/lattice_detect.hpp"
#include "discretisation/lattice_operator.hpp"
#include "linear/multigrid.hpp"
#include "linear/pcg.hpp"
#include "lattice_column.hpp"

namespace {

using namespace poresph;

/// A porous column: staggered blocks and one-site baffles with holes.
ParticleSet medium(int n, int nz) {
  return test::latticeColumn(3, {n, n, nz}, 2e-4, 2, [n](int i, int j, int k) {
    const bool block = (i % 5 < 2) && (j % 5 < 3) && (k % 7 < 4);
    const bool baffle = k % 9 == 8 && !((i + k) % n < 3);
    return block || baffle;
  });
}

struct Problem {
  ParticleSet set;
  detail::LatticeGrid grid;
  Connectivity conn;
  std::vector<double> held;
};

Problem problem(int n, int nz) {
  Problem p{medium(n, nz), {}, {}, {}};
  p.grid = *detail::detectLattice(p.set, p.set.dx, 1e-9);
  p.conn = detail::latticeConnectivity(p.set, p.grid);
  p.held.resize(p.set.size());
  for (std::size_t i = 0; i < p.set.size(); ++i) p.held[i] = p.set.kind[i] == Kind::Inlet ? 1.0 : 0.0;
  return p;
}

Eigen::VectorXd randomOnDynamic(const detail::LatticeOperator& op, unsigned long seed) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  Eigen::VectorXd x(static_cast<Eigen::Index>(op.size()));
  for (long u = 0; u < x.size(); ++u) x[u] = gsl_rng_uniform(rng) - 0.5;
  gsl_rng_free(rng);
  return x;
}

}  // namespace

TEST(Multigrid, CycleIsSymmetricPositiveDefinite) {
  // In double to rounding; in float to float rounding (CG around it stays in double).
  const Problem p = problem(24, 36);
  const detail::LatticeOperator op(p.set, p.grid, p.conn.open, 1);
  for (const auto& [precision, tolerance] : {std::pair{detail::MultigridPrecision::Double, 1e-10},
                                             std::pair{detail::MultigridPrecision::Single, 1e-5}}) {
    detail::MultigridSettings settings;
    settings.precision = precision;
    detail::AggregationMultigrid mg(op, settings);
    EXPECT_EQ(mg.single(), precision == detail::MultigridPrecision::Single);
    for (const auto& [a, s] : {std::pair{0.0, 1.0}, std::pair{1.5, 2e-3}}) {
      mg.setShift(a, s);
      const Eigen::VectorXd x = randomOnDynamic(op, 1), y = randomOnDynamic(op, 2);
      Eigen::VectorXd bx = Eigen::VectorXd::Constant(x.size(), 7.0), by;  // old contents must not matter
      mg.apply(x, bx);
      mg.apply(y, by);
      EXPECT_NEAR(x.dot(by), y.dot(bx), tolerance * std::abs(x.dot(by))) << "a = " << a << ", single " << mg.single();
      EXPECT_GT(x.dot(bx), 0.0);
      EXPECT_GT(y.dot(by), 0.0);
      EXPECT_GE(mg.levels(), 3u);
    }
  }
}

TEST(Multigrid, FloatCycleOnColumnsDoubleOnTheSingularCell) {
  // A column's K is nonsingular (its unknowns couple to the held layers): the cycle runs in float
  // by default, and CG with it reaches the same solution as with the double cycle, in as many
  // iterations. The periodic cell problem (every site an unknown, K singular) keeps it in double.
  const Problem p = problem(24, 36);
  const detail::LatticeOperator column(p.set, p.grid, p.conn.open, 1);
  EXPECT_TRUE(column.anchored());
  EXPECT_TRUE(detail::AggregationMultigrid(column).single());
  detail::Pcg single(column);
  Eigen::VectorXd xs = Eigen::VectorXd::Zero(long(column.size()));
  const auto rs = single.solve(0.0, 1.0, column.inletSource(), xs, 1e-10, 300);
  detail::MultigridSettings settings;
  settings.precision = detail::MultigridPrecision::Double;
  detail::Pcg in_double(column, detail::multigridPreconditioner(column, settings));
  Eigen::VectorXd xd = Eigen::VectorXd::Zero(xs.size());
  const auto rd = in_double.solve(0.0, 1.0, column.inletSource(), xd, 1e-10, 300);
  const int it = rd.iterations;
  EXPECT_TRUE(rs.converged);
  EXPECT_LE(std::abs(rs.iterations - it), 1) << "float " << rs.iterations << ", double " << it;
  EXPECT_LT((xs - xd).cwiseAbs().maxCoeff(), 1e-8 * xd.cwiseAbs().maxCoeff());

  std::vector<bool> all(p.set.size(), true);  // every particle an unknown: K singular
  const detail::LatticeOperator cell(p.set, p.grid, all, 1);
  EXPECT_FALSE(cell.anchored());
  EXPECT_FALSE(detail::AggregationMultigrid(cell).single());
}

TEST(Multigrid, LatticeOperatorEqualsTheAssembledOperator) {
  const Problem p = problem(10, 14);
  const detail::LatticeOperator op(p.set, p.grid, p.conn.open, 1);
  const detail::SphSystem sys = detail::buildSphSystem(p.set, p.conn.open, p.held, 1e-9, p.set.dx, 1);
  ASSERT_EQ(std::size_t(sys.A.rows()), op.size());
  EXPECT_EQ(sys.interactions, op.interactions());
  const Eigen::VectorXd x = randomOnDynamic(op, 3);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(x.size());
  op.apply(x, y, 0.0, 1.0, 0.0, 1.0);  // K x = -A x
  Eigen::VectorXd xc(sys.A.rows());
  auto unknown = [&](std::size_t i) { return op.unknownAt()[std::size_t(p.grid.site[i])]; };
  for (long r = 0; r < sys.A.rows(); ++r) xc[r] = x[unknown(sys.particle[std::size_t(r)])];
  const Eigen::VectorXd yc = -(sys.A * xc);
  const Eigen::VectorXd f = op.inletSource();
  for (long r = 0; r < sys.A.rows(); ++r) {
    const std::size_t i = sys.particle[std::size_t(r)];
    EXPECT_NEAR(y[unknown(i)], yc[r], 1e-12 * yc.cwiseAbs().maxCoeff());
    EXPECT_NEAR(f[unknown(i)], sys.b[r], 1e-12 * sys.b.cwiseAbs().maxCoeff());
  }
}

TEST(Multigrid, ShiftedSolveMatchesSparseCholesky) {
  const Problem p = problem(12, 16);
  const detail::LatticeOperator op(p.set, p.grid, p.conn.open, 1);
  const detail::SphSystem sys = detail::buildSphSystem(p.set, p.conn.open, p.held, 1e-9, p.set.dx, 1);
  const double a = 1.5, s = 400.0;  // a I + dt K with dt = 400 s (about 300 x Heun's step)
  Eigen::SparseMatrix<double> A = -s * sys.A;
  for (long r = 0; r < A.rows(); ++r) A.coeffRef(r, r) += a;
  const Eigen::VectorXd b = randomOnDynamic(op, 4);
  Eigen::VectorXd bc(A.rows());
  auto unknown = [&](long r) { return op.unknownAt()[std::size_t(p.grid.site[sys.particle[std::size_t(r)]])]; };
  for (long r = 0; r < A.rows(); ++r) bc[r] = b[unknown(r)];
  const Eigen::VectorXd xc = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>(A).solve(bc);
  detail::Pcg pcg(op);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
  const auto res = pcg.solve(a, s, b, x, 1e-12, 200);
  EXPECT_TRUE(res.converged);
  EXPECT_LT(res.iterations, 20);
  for (long r = 0; r < A.rows(); ++r)
    EXPECT_NEAR(x[unknown(r)], xc[r], 1e-10 * xc.cwiseAbs().maxCoeff());
}

TEST(Multigrid, ARightHandSideHandedOverBecomesTheResidual) {
  // CG on b's own storage (Pcg::solve with an rvalue) takes the same iterations to the same bits
  // as with b kept, and leaves b - A x in it.
  const Problem p = problem(16, 24);
  const detail::LatticeOperator op(p.set, p.grid, p.conn.open, 1);
  const Eigen::VectorXd b = op.inletSource();
  detail::Pcg kept(op), handed(op);
  Eigen::VectorXd xk = Eigen::VectorXd::Zero(b.size()), xh = xk;
  const auto rk = kept.solve(0.0, 1.0, b, xk, 1e-10, 300);
  Eigen::VectorXd r = b;
  const auto rh = handed.solve(0.0, 1.0, std::move(r), xh, 1e-10, 300);
  EXPECT_TRUE(rk.converged);
  EXPECT_EQ(rk.iterations, rh.iterations);
  EXPECT_EQ(rk.residual, rh.residual);
  EXPECT_TRUE(xk == xh);
  Eigen::VectorXd kx = Eigen::VectorXd::Zero(b.size());
  op.apply(xh, kx, 0.0, 1.0, 0.0, 1.0);
  ASSERT_EQ(r.size(), b.size());
  EXPECT_LT((r - (b - kx)).norm(), 1e-8 * b.norm());  // CG's recurrence against the true residual
}

TEST(Multigrid, IterationsStayFlatAsTheMediumGrows) {
  int first = 0;
  for (int n : {12, 24, 48}) {
    const Problem p = problem(n, n + n / 2);
    const detail::LatticeOperator op(p.set, p.grid, p.conn.open, 1);
    detail::Pcg pcg(op);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(long(op.size()));
    const auto r = pcg.solve(0.0, 1.0, op.inletSource(), x, 1e-10, 300);
    std::printf("%d x %d x %d sites: %zu levels, %d CG iterations\n", n, n, n + n / 2,
                detail::AggregationMultigrid(op).levels(), r.iterations);
    EXPECT_TRUE(r.converged);
    if (first == 0) first = r.iterations;
    EXPECT_LE(r.iterations, first + 8);
    EXPECT_LT(r.iterations, 30);
  }
}

namespace {
/// The problem's set with per-particle volumes and diffusivities drawn from [0.3, 1] (as cut cells
/// and mixed phases give), on the general operator's path.
Problem uneven(int n, int nz) {
  Problem p = problem(n, nz);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 11);
  for (std::size_t i = 0; i < p.set.size(); ++i) {
    p.set.volume[i] *= 0.3 + 0.7 * gsl_rng_uniform(rng);
    p.set.diffusivity[i] = 0.3 + 0.7 * gsl_rng_uniform(rng);
  }
  gsl_rng_free(rng);
  return p;
}
}  // namespace

TEST(Multigrid, GeneralOperatorCycleIsSymmetricPositiveDefinite) {
  const Problem p = uneven(24, 36);
  const detail::GeneralOperator op(p.set, p.conn.open, 1e-9, p.set.dx, 1);
  detail::AggregationMultigrid mg(op);
  EXPECT_GE(mg.levels(), 3u);
  EXPECT_FALSE(mg.single());
  detail::MultigridSettings single;
  single.precision = detail::MultigridPrecision::Single;  // the float cycle is the lattice's only
  EXPECT_THROW(detail::AggregationMultigrid(op, single), std::invalid_argument);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 5);
  Eigen::VectorXd x(long(op.size())), y(long(op.size()));
  for (long i = 0; i < x.size(); ++i) {
    x[i] = gsl_rng_uniform(rng) - 0.5;
    y[i] = gsl_rng_uniform(rng) - 0.5;
  }
  gsl_rng_free(rng);
  for (const auto& [a, s] : {std::pair{0.0, 1.0}, std::pair{1.5, 400.0}}) {
    mg.setShift(a, s);
    Eigen::VectorXd bx, by;
    mg.apply(x, bx);
    mg.apply(y, by);
    EXPECT_NEAR(x.dot(by), y.dot(bx), 1e-10 * std::abs(x.dot(by))) << "a = " << a;
    EXPECT_GT(x.dot(bx), 0.0);
    EXPECT_GT(y.dot(by), 0.0);
  }
}

TEST(Multigrid, GeneralOperatorSolvesMatchSparseCholeskyInFlatIterations) {
  // (a M + s K) x = f with M = diag(V): a shifted (implicit) and the steady system, against
  // Eigen's sparse Cholesky of the assembled matrix; CG iterations must not grow with the medium
  // (Jacobi CG needed 10 to 30 x as many here, growing as n^(1/3)).
  int first = 0;
  for (int n : {12, 24, 48}) {
    const Problem p = uneven(n, n + n / 2);
    const detail::GeneralOperator op(p.set, p.conn.open, 1e-9, p.set.dx, 1);
    detail::Pcg pcg(op);
    for (const auto& [a, s] : {std::pair{0.0, 1.0}, std::pair{1.0, 400.0}}) {
      const Eigen::VectorXd f = op.inletSource() * (a > 0.0 ? 1e3 : 1.0);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(f.size());
      const auto r = pcg.solve(a, s, f, x, 1e-11, 500);
      std::printf("general %d x %d x %d sites, a = %g: %d CG iterations\n", n, n, n + n / 2, a, r.iterations);
      EXPECT_TRUE(r.converged);
      EXPECT_LT(r.iterations, 35);
      if (a == 0.0) {
        if (first == 0) first = r.iterations;
        EXPECT_LE(r.iterations, first + 8);
      }
      if (n == 12) {
        Eigen::SparseMatrix<double> A = s * op.K();
        for (long i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += a * (*op.mass())[i];
        const Eigen::VectorXd xc = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>(A).solve(f);
        EXPECT_LT((x - xc).cwiseAbs().maxCoeff(), 1e-9 * xc.cwiseAbs().maxCoeff()) << "a = " << a;
      }
    }
  }
}
