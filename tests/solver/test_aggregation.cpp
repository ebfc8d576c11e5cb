// Level 1 of the lattice multigrid (linear/aggregation.hpp): its blocks' pieces read off a table of
// occupancies are the union-find's of aggregate() over the operator's couplings, numbered alike;
// the Galerkin product summed by neighbour block is the one that looks up each neighbour's coarse
// unknown, to the last bit, on media whose blocks split into pieces, in 2-D and 3-D, at h = dx and
// below; and it is P^T K P: symmetric, each coarse row summing to its members' coupling to held
// particles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include "discretisation/lattice_connectivity.hpp"
#include "discretisation/lattice_detect.hpp"
#include "discretisation/lattice_operator.hpp"
#include "lattice_column.hpp"
#include "lattice_media.hpp"
#include "linear/aggregation.hpp"

namespace {

using namespace poresph;

struct Lattice {
  ParticleSet set;
  detail::LatticeGrid grid;
  Connectivity conn;
};

Lattice lattice(ParticleSet p, double h_factor) {
  Lattice l{std::move(p), {}, {}};
  l.grid = *detail::detectLattice(l.set, h_factor * l.set.dx, 1e-9);
  l.conn = detail::latticeConnectivity(l.set, l.grid);
  return l;
}

bool sameBits(const detail::RowMatrix& a, const detail::RowMatrix& b) {
  const long n = a.nonZeros();
  return a.rows() == b.rows() && n == b.nonZeros() &&
         std::memcmp(a.outerIndexPtr(), b.outerIndexPtr(), sizeof(int) * std::size_t(a.rows() + 1)) == 0 &&
         std::memcmp(a.innerIndexPtr(), b.innerIndexPtr(), sizeof(int) * std::size_t(n)) == 0 &&
         std::memcmp(a.valuePtr(), b.valuePtr(), sizeof(double) * std::size_t(n)) == 0;
}

std::vector<std::pair<const char*, ParticleSet>> media() {
  using test::latticeColumn;
  return {{"speckle 3-D", latticeColumn(3, {12, 11, 16}, 2e-4, 2, test::media::speckle)},
          {"cavity 3-D", latticeColumn(3, {10, 9, 14}, 2e-4, 2, test::media::cavity)},
          {"speckle 2-D", latticeColumn(2, {13, 15, 1}, 2e-4, 1, test::media::speckle)},
          {"open 3-D", latticeColumn(3, {7, 8, 9}, 2e-4, 0)}};
}

}  // namespace

TEST(Aggregation, LatticeBlocksArePiecesTheUnionFindFinds) {
  for (double h : {1.0, 0.8, 0.6})
    for (auto& [name, set] : media()) {
      const Lattice l = lattice(set, h);
      const detail::LatticeOperator op(l.set, l.grid, l.conn.open, 1);
      ASSERT_FALSE(op.imageCouplings());
      const std::array<long, 3> dims = op.dims();
      const std::vector<std::int32_t>& unknown = op.unknownAt();
      const std::vector<std::int64_t> sites = op.unknownSites();
      for (int threads : {1, 2}) {
        const detail::LatticeBlocks b = detail::aggregateLatticeBlocks(op, threads);
        std::vector<std::int64_t> fkey(sites.size());
        for (std::size_t u = 0; u < sites.size(); ++u) {
          const long s = long(sites[u]), x = s % dims[0], y = (s / dims[0]) % dims[1], z = s / (dims[0] * dims[1]);
          fkey[u] = (x - 1) / 2 + b.grid[0] * ((y - 1) / 2 + b.grid[1] * (dims[2] > 1 ? (z - 1) / 2 : 0));
        }
        auto couple = [&](int u, auto&& fn) {
          for (const auto& [off, w] : op.neighbours())
            if (const std::int32_t J = unknown[std::size_t(sites[std::size_t(u)] + off)]; J >= 0) fn(J, -w);
        };
        const detail::Aggregation ag =
            detail::aggregate(fkey, std::size_t(b.grid[0] * b.grid[1] * b.grid[2]), couple, threads);
        const std::string what = std::string(name) + ", h = " + std::to_string(h) + " dx, threads " + std::to_string(threads);
        EXPECT_EQ(b.ag.agg, ag.agg) << what;
        EXPECT_EQ(b.ag.start, ag.start) << what;
        EXPECT_EQ(b.ag.members, ag.members) << what;
        EXPECT_EQ(b.ag.key, ag.key) << what;
      }
    }
}

TEST(Aggregation, LatticeGalerkinByBlockIsTheLookUpToTheLastBit) {
  bool split_seen = false;
  for (double h : {1.0, 0.8, 0.6})
    for (auto& [name, set] : media()) {
      const Lattice l = lattice(set, h);
      const detail::LatticeOperator op(l.set, l.grid, l.conn.open, 1);
      ASSERT_FALSE(op.imageCouplings());
      for (int threads : {1, 2}) {
        const detail::LatticeBlocks b = detail::aggregateLatticeBlocks(op, threads);
        // Blocks split into pieces take the look-ups: some medium must have them.
        split_seen = split_seen || std::set<std::int64_t>(b.ag.key.begin(), b.ag.key.end()).size() < b.ag.key.size();
        EXPECT_TRUE(sameBits(detail::latticeGalerkin(b, op, threads), detail::latticeGalerkinByLookup(b, op, threads)))
            << name << ", h = " << h << " dx, threads " << threads;
      }
    }
  EXPECT_TRUE(split_seen);
}

TEST(Aggregation, LatticeGalerkinIsPTransposeKP) {
  for (auto& [name, set] : media()) {
    const Lattice l = lattice(set, 1.0);
    const detail::LatticeOperator op(l.set, l.grid, l.conn.open, 2);
    const detail::LatticeBlocks b = detail::aggregateLatticeBlocks(op, 2);
    const detail::RowMatrix K = detail::latticeGalerkin(b, op, 2);
    // K's row sum at a fine unknown is its coupling to held particles: P^T K P 1 = P^T K 1.
    const auto& unknown = op.unknownAt();
    std::vector<double> held(op.size());
    for (std::size_t u = 0; u < op.size(); ++u) {
      double coupled = op.diag()[long(u)];
      for (const auto& [off, w] : op.neighbours())
        if (unknown[std::size_t(b.sites[u] + off)] >= 0) coupled -= w;
      held[u] = coupled;
    }
    const Eigen::SparseMatrix<double> Kt = K.transpose();
    for (long I = 0; I < K.rows(); ++I) {
      double row = 0.0, members = 0.0;
      for (detail::RowMatrix::InnerIterator e(K, I); e; ++e) {
        row += e.value();
        EXPECT_NEAR(e.value(), Kt.coeff(e.col(), I), 1e-12 * std::abs(e.value())) << name << ": not symmetric";
      }
      for (std::int64_t q = b.ag.start[std::size_t(I)]; q < b.ag.start[std::size_t(I) + 1]; ++q)
        members += held[std::size_t(b.ag.members[std::size_t(q)])];
      EXPECT_NEAR(row, members, 1e-12 * op.diag().maxCoeff()) << name << ", coarse row " << I;
    }
  }
}
