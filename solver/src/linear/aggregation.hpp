#pragma once
// Aggregation and Galerkin products of the aggregation multigrid (multigrid.hpp): unknowns grouped
// by the 2 x 2 x 2 blocks of a level's grid, each block split into the pieces its own couplings
// connect, and the coarse operator P^T A P for the piecewise-constant P of that grouping. Every
// coarse entry sums its terms in one fixed order (members ascending, each one's row in order),
// so neither the thread count nor the product's implementation changes a bit.
//
//   Aggregation ag = aggregate(block_of_unknown, blocks, couple, threads);
//   RowMatrix K1 = galerkin(ag, through(ag, couple), threads);    // any level given by its rows
//   LatticeBlocks b = aggregateLatticeBlocks(op, threads);          // level 1 of a lattice operator
//   RowMatrix K = latticeGalerkin(b, op, threads);
#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include <omp.h>

#include "common/disjoint_sets.hpp"
#include "common/parallel.hpp"
#include "linear/shifted_product.hpp"

namespace poresph::detail {

class LatticeOperator;

struct Aggregation {
  std::vector<int> agg;             // fine unknown -> coarse unknown
  std::vector<std::int64_t> start;  // coarse unknown -> its range in members
  std::vector<int> members;         // fine unknowns grouped by coarse unknown, ascending within each
  std::vector<std::int64_t> key;    // coarse unknown -> its block on the coarse grid
};

/// Fine unknowns grouped by block (fkey), each block split into pieces by split(B, m, k, label):
/// for the block's k members m (ascending) it writes label[a], the piece of member a, pieces
/// numbered in the order of their first members, and returns the number of pieces. Run on
/// `threads` threads, a block at a time.
template <class Split>
Aggregation aggregateBy(const std::vector<std::int64_t>& fkey, std::size_t nblocks, Split&& split, int threads) {
  const std::size_t nf = fkey.size();
  std::vector<std::int64_t> bstart(nblocks + 1, 0);
  for (std::int64_t k : fkey) ++bstart[std::size_t(k) + 1];
  std::partial_sum(bstart.begin(), bstart.end(), bstart.begin());
  Aggregation ag;
  ag.members.resize(nf);
  {
    std::vector<std::int64_t> fill(bstart.begin(), bstart.end() - 1);
    for (std::size_t u = 0; u < nf; ++u) ag.members[std::size_t(fill[std::size_t(fkey[u])]++)] = int(u);
  }
  std::vector<int> label(nf), ncomp(nblocks, 0);
#pragma omp parallel for num_threads(threadsFor(nf, threads)) schedule(dynamic, 4096)
  for (long B = 0; B < long(nblocks); ++B) {
    const std::int64_t b0 = bstart[std::size_t(B)], b1 = bstart[std::size_t(B) + 1];
    if (b1 > b0) ncomp[std::size_t(B)] = split(B, ag.members.data() + b0, int(b1 - b0), label.data() + b0);
  }
  std::vector<std::int64_t> cbase(nblocks + 1, 0);
  for (std::size_t B = 0; B < nblocks; ++B) cbase[B + 1] = cbase[B] + ncomp[B];
  const std::size_t nc = std::size_t(cbase[nblocks]);
  ag.agg.resize(nf);
  ag.key.resize(nc);
  ag.start.resize(nc + 1);
  ag.start[nc] = std::int64_t(nf);
  // A block's coarse unknowns own exactly its fine unknowns: sort each block's members by piece.
#pragma omp parallel num_threads(threadsFor(nf, threads))
  {
    std::vector<int> sorted;
    std::vector<std::int64_t> at;
#pragma omp for schedule(dynamic, 4096)
    for (long B = 0; B < long(nblocks); ++B) {
      const std::int64_t b0 = bstart[std::size_t(B)], b1 = bstart[std::size_t(B) + 1], c0 = cbase[std::size_t(B)];
      const int pieces = ncomp[std::size_t(B)];
      if (pieces == 0) continue;
      at.assign(std::size_t(pieces) + 1, 0);
      for (std::int64_t q = b0; q < b1; ++q) ++at[std::size_t(label[std::size_t(q)]) + 1];
      std::partial_sum(at.begin(), at.end(), at.begin());
      for (int c = 0; c < pieces; ++c) {
        ag.key[std::size_t(c0 + c)] = B;
        ag.start[std::size_t(c0 + c)] = b0 + at[std::size_t(c)];
      }
      sorted.resize(std::size_t(b1 - b0));
      for (std::int64_t q = b0; q < b1; ++q) {
        const int c = label[std::size_t(q)], u = ag.members[std::size_t(q)];
        sorted[std::size_t(at[std::size_t(c)]++)] = u;
        ag.agg[std::size_t(u)] = int(c0 + c);
      }
      std::copy(sorted.begin(), sorted.end(), ag.members.begin() + b0);
    }
  }
  return ag;
}

/// aggregateBy with each block split into the pieces its own couplings connect (union-find):
/// couple(u, fn) calls fn(j, value) for the entries of row u (the diagonal included).
template <class Couple>
Aggregation aggregate(const std::vector<std::int64_t>& fkey, std::size_t nblocks, Couple&& couple, int threads) {
  return aggregateBy(
      fkey, nblocks,
      [&](long B, const int* m, int k, int* label) {
        thread_local DisjointSets<int> sets;
        thread_local std::vector<int> first;
        sets.reset(std::size_t(k));
        for (int a = 0; a < k; ++a)
          couple(m[a], [&](int j, double v) {
            if (j == m[a] || v == 0.0 || fkey[std::size_t(j)] != B) return;
            sets.unite(a, int(std::lower_bound(m, m + k, j) - m));
          });
        first.assign(std::size_t(k), -1);
        int count = 0;
        for (int a = 0; a < k; ++a) {
          const int r = sets.find(a);
          if (first[std::size_t(r)] < 0) first[std::size_t(r)] = count++;
          label[a] = first[std::size_t(r)];
        }
        return count;
      },
      threads);
}

using CoarseRow = std::vector<std::pair<int, double>>;

/// P^T A P for the aggregation, row by row: row_of(I, row, pos) appends coarse row I's entries
/// (J, value) to the empty `row` in ascending J; pos is a scratch map over the coarse unknowns,
/// all -1, which row_of leaves so.
template <class RowOf>
RowMatrix galerkinRows(const Aggregation& ag, RowOf&& row_of, int threads) {
  const std::size_t nc = ag.key.size();
  const int nt = threadsFor(ag.members.size(), threads);
  std::vector<std::vector<int>> cols(static_cast<std::size_t>(nt));
  std::vector<std::vector<double>> vals(static_cast<std::size_t>(nt));
  std::vector<int> count(nc, 0);
#pragma omp parallel num_threads(nt)
  {
    const std::size_t id = std::size_t(omp_get_thread_num()), n = std::size_t(omp_get_num_threads());
    std::vector<int> pos(nc, -1);
    CoarseRow row;
    // A coarse row couples to at most the 27 blocks around its own, more only where blocks split
    // into pieces: reserving that saves the copies of growing (untouched capacity costs no memory).
    cols[id].reserve(27 * (nc * (id + 1) / n - nc * id / n));
    vals[id].reserve(cols[id].capacity());
    for (std::size_t I = nc * id / n; I < nc * (id + 1) / n; ++I) {
      row.clear();
      row_of(I, row, pos);
      for (const auto& [J, v] : row) {
        cols[id].push_back(J);
        vals[id].push_back(v);
      }
      count[I] = int(row.size());
    }
  }
  RowMatrix K(static_cast<long>(nc), static_cast<long>(nc));
  std::vector<std::size_t> at(cols.size() + 1, 0);  // each thread's part's place in K
  for (std::size_t t = 0; t < cols.size(); ++t) at[t + 1] = at[t] + cols[t].size();
  K.resizeNonZeros(long(at.back()));
  int* outer = K.outerIndexPtr();
  outer[0] = 0;
  for (std::size_t I = 0; I < nc; ++I) outer[I + 1] = outer[I] + count[I];
  // Each thread copies its own part (K's pages are first touched there) and frees it.
#pragma omp parallel num_threads(nt)
  {
    const std::size_t id = std::size_t(omp_get_thread_num());
    std::copy(cols[id].begin(), cols[id].end(), K.innerIndexPtr() + at[id]);
    std::copy(vals[id].begin(), vals[id].end(), K.valuePtr() + at[id]);
    std::vector<int>().swap(cols[id]);
    std::vector<double>().swap(vals[id]);
  }
  return K;
}

/// Adds (J, v) to row: a new entry for a J not yet in it, else v added to J's entry.
inline void addTo(CoarseRow& row, std::vector<int>& pos, int J, double v) {
  if (pos[std::size_t(J)] < 0) {
    pos[std::size_t(J)] = int(row.size());
    row.emplace_back(J, v);
  } else {
    row[std::size_t(pos[std::size_t(J)])].second += v;
  }
}

/// Sorts the entries of row from `first` on by column and resets their pos.
inline void closeRow(CoarseRow& row, std::vector<int>& pos, std::size_t first = 0) {
  for (std::size_t k = first; k < row.size(); ++k) pos[std::size_t(row[k].first)] = -1;
  // Insertion sort: a row holds about 20 distinct columns, where std::sort's set-up dominates
  // (the same order, as the columns are distinct).
  for (std::size_t k = first + 1; k < row.size(); ++k)
    for (std::size_t j = k; j > first && row[j - 1].first > row[j].first; --j) std::swap(row[j - 1], row[j]);
}

/// P^T A P for the aggregation, A given by its rows mapped to coarse unknowns:
/// coarse(u, fn) calls fn(J, value) for the entries of fine row u (the diagonal included), J the
/// coarse unknown of the entry's column (through(), or a caller's own map). Each entry sums its
/// terms in the order the members' rows give them.
template <class CoarseCouple>
RowMatrix galerkin(const Aggregation& ag, CoarseCouple&& coarse, int threads) {
  return galerkinRows(
      ag,
      [&](std::size_t I, CoarseRow& row, std::vector<int>& pos) {
        for (std::int64_t q = ag.start[I]; q < ag.start[I + 1]; ++q)
          coarse(ag.members[std::size_t(q)], [&](int J, double v) { addTo(row, pos, J, v); });
        closeRow(row, pos);
      },
      threads);
}

/// couple (as in aggregate()) with each column mapped to its coarse unknown, for galerkin().
template <class Couple>
auto through(const Aggregation& ag, Couple& couple) {
  return [&ag, &couple](int u, auto&& fn) { couple(u, [&](int j, double v) { fn(ag.agg[std::size_t(j)], v); }); };
}

/// A lattice operator's unknowns aggregated by the 2 x 2 x 2 blocks of its box (from the
/// couplings inside each block and across wrapped or mirrored faces), with what the Galerkin
/// product reads off the lattice.
struct LatticeBlocks {
  Aggregation ag;
  std::vector<std::int64_t> sites;  // per unknown, its box site
  std::vector<std::uint8_t> place;  // per unknown, its place in its block: bit a set when upper along axis a
  std::array<long, 3> grid{1, 1, 1};  // the block grid (level 1's)
};
LatticeBlocks aggregateLatticeBlocks(const LatticeOperator& op, int threads);

/// P^T K P of a lattice operator on its blocks. Without couplings across wrapped or mirrored
/// faces a neighbour's block follows from the member's place and the stencil offset, so each
/// term goes to one of the 27 blocks around the row's own without looking up the neighbour's
/// coarse unknown and without a branch on whether it holds one (a missing neighbour adds -w * 0,
/// which changes no sum); a block split into pieces takes the look-ups. 2.3 to 2.6 x faster than
/// latticeGalerkinByLookup (100^3 and 160^3 sites, one thread), and the same matrix to the last
/// bit. With such couplings it is latticeGalerkinByLookup.
RowMatrix latticeGalerkin(const LatticeBlocks& blocks, const LatticeOperator& op, int threads);
/// The same product through each neighbour's coarse unknown (galerkin()).
RowMatrix latticeGalerkinByLookup(const LatticeBlocks& blocks, const LatticeOperator& op, int threads);

}  // namespace poresph::detail
