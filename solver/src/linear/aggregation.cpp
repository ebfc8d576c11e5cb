// Level 1 of a lattice operator: its unknowns aggregated by block, and the Galerkin product read
// off the lattice (aggregation.hpp).
#include "linear/aggregation.hpp"

#include <stdexcept>

#include "discretisation/lattice_operator.hpp"

namespace poresph::detail {

namespace {

constexpr int kOwnBlock = 13;  // the slot of a site's own block

/// The block a site's neighbour at lattice offset d lies in, relative to the site's own: slot
/// (1 + dx) + 3 (1 + dy) + 9 (1 + dz) of the 27 around it, for the site's place in its block.
int neighbourBlock(int place, const std::array<int, 3>& d) {
  int slot = 0;
  for (int a = 2; a >= 0; --a) {
    const int at = ((place >> a) & 1) + d[std::size_t(a)];  // -1 .. 2 along the block's axis
    slot = 3 * slot + (at < 0 ? 0 : at < 2 ? 1 : 2);
  }
  return slot;
}

/// A 2 x 2 x 2 block's pieces for each of the 256 occupancies of its 8 places (bit x | y << 1 |
/// z << 2), places joined by the in-block neighbours among `offsets`: each occupied place's
/// piece, numbered by first place (a block's members ascend in place order), which are the
/// pieces and numbering the union-find of aggregate() gives.
struct Pieces {
  std::array<std::uint8_t, 8> of_place;  // the piece of each occupied place
  int count;
};
std::array<Pieces, 256> blockPieces(const std::vector<std::array<int, 3>>& offsets) {
  std::array<std::uint8_t, 8> joined{};  // per place, the places its in-block couplings reach
  for (int p = 0; p < 8; ++p)
    for (const std::array<int, 3>& d : offsets)
      if (neighbourBlock(p, d) == kOwnBlock) {
        int q = p;
        for (int a = 0; a < 3; ++a) q ^= (d[std::size_t(a)] != 0) << a;
        joined[std::size_t(p)] |= std::uint8_t(1u << q);
      }
  std::array<Pieces, 256> table{};
  for (unsigned mask = 0; mask < 256; ++mask) {
    Pieces& t = table[mask];
    std::uint8_t seen = 0;
    for (int p = 0; p < 8; ++p) {
      if (!((mask >> p) & 1u) || ((seen >> p) & 1u)) continue;
      std::uint8_t piece = std::uint8_t(1u << p), grown = 0;
      while (piece != grown) {  // close the piece under the couplings among occupied places
        grown = piece;
        for (int q = 0; q < 8; ++q)
          if ((piece >> q) & 1u) piece |= std::uint8_t(joined[std::size_t(q)] & mask);
      }
      for (int q = 0; q < 8; ++q)
        if ((piece >> q) & 1u) t.of_place[std::size_t(q)] = std::uint8_t(t.count);
      seen |= piece;
      ++t.count;
    }
  }
  return table;
}

}  // namespace

LatticeBlocks aggregateLatticeBlocks(const LatticeOperator& op, int threads) {
  const std::array<long, 3> dims = op.dims();
  const long nx = dims[0], ny = dims[1], nz = dims[2];
  // Fine level: the unknowns (in site order); their sites, and their blocks on the level-1 grid.
  LatticeBlocks out;
  out.sites = op.unknownSites();
  const std::vector<std::int64_t>& sites = out.sites;
  const std::vector<std::int32_t>& unknown = op.unknownAt();
  out.grid = {(nx - 1) / 2, (ny - 1) / 2, nz > 1 ? (nz - 1) / 2 : 1};
  const std::array<long, 3>& grid1 = out.grid;
  std::vector<std::int64_t> fkey(sites.size());
  out.place.resize(sites.size());
  std::vector<std::uint8_t>& place = out.place;
  forRange(0, sites.size(), threads, [&](std::size_t u0, std::size_t u1) {
    for (std::size_t u = u0; u < u1; ++u) {
      const long s = long(sites[u]), x = s % nx, y = (s / nx) % ny, z = s / (nx * ny);
      fkey[u] = (x - 1) / 2 + grid1[0] * ((y - 1) / 2 + grid1[1] * (nz > 1 ? (z - 1) / 2 : 0));
      place[u] = std::uint8_t(int((x - 1) & 1) | int((y - 1) & 1) << 1 | (nz > 1 ? int((z - 1) & 1) << 2 : 0));
    }
  });
  // Aggregation looks at couplings inside a block only: the up to 7 lattice neighbours in a site's
  // 2 x 2 x 2 block (which they are depends on the site's place in it) and the couplings across
  // wrapped faces. The other 19 would only be skipped there.
  const auto& nbr = op.neighbours();
  const auto& offset = op.neighbourOffsets();
  const std::size_t nblocks = std::size_t(grid1[0] * grid1[1] * grid1[2]);
  if (op.imageCouplings()) {
    std::array<std::vector<std::pair<long, double>>, 8> in_block;  // by the site's place (x, y, z lower or upper)
    for (int p = 0; p < 8; ++p)
      for (std::size_t k = 0; k < nbr.size(); ++k)
        if (neighbourBlock(p, offset[k]) == kOwnBlock) in_block[std::size_t(p)].push_back(nbr[k]);
    auto couple_in_block = [&](int u, auto&& fn) {
      const long s = long(sites[std::size_t(u)]);
      for (const auto& [off, w] : in_block[place[std::size_t(u)]])
        if (const std::int32_t J = unknown[std::size_t(s + off)]; J >= 0) fn(J, -w);
      op.forEachImageCoupling(s, [&](std::int32_t J, double w) { fn(J, -w); });
    };
    out.ag = aggregate(fkey, nblocks, couple_in_block, threads);
    return out;
  }
  // Without couplings across faces a block's pieces follow from which of its 8 places hold
  // unknowns (blockPieces).
  const std::array<Pieces, 256> table = blockPieces(offset);
  out.ag = aggregateBy(
      fkey, nblocks,
      [&](long, const int* m, int k, int* label) {
        unsigned mask = 0;
        for (int a = 0; a < k; ++a) mask |= 1u << place[std::size_t(m[a])];
        const Pieces& t = table[mask];
        for (int a = 0; a < k; ++a) label[a] = t.of_place[place[std::size_t(m[a])]];
        return t.count;
      },
      threads);
  return out;
}

RowMatrix latticeGalerkinByLookup(const LatticeBlocks& blocks, const LatticeOperator& op, int threads) {
  const Aggregation& ag = blocks.ag;
  const Eigen::VectorXd& dg = op.diag();
  const std::vector<std::int32_t>& unknown = op.unknownAt();
  const auto& nbr = op.neighbours();
  return galerkin(
      ag,
      [&](int u, auto&& fn) {
        const std::int64_t s = blocks.sites[std::size_t(u)];
        fn(ag.agg[std::size_t(u)], dg[u]);
        for (const auto& [off, w] : nbr)
          if (const std::int32_t J = unknown[std::size_t(s + off)]; J >= 0) fn(ag.agg[std::size_t(J)], -w);
        op.forEachImageCoupling(long(s), [&](std::int32_t J, double w) { fn(ag.agg[std::size_t(J)], -w); });
      },
      threads);
}

namespace {

/// latticeGalerkin without couplings across wrapped or mirrored faces (aggregation.hpp).
RowMatrix byNeighbourBlock(const LatticeBlocks& blocks, const LatticeOperator& op, int threads) {
  const Aggregation& ag = blocks.ag;
  const std::vector<std::int64_t>& sites = blocks.sites;
  const std::vector<std::uint8_t>& place = blocks.place;
  const std::array<long, 3>& grid1 = blocks.grid;
  const Eigen::VectorXd& dg = op.diag();
  const std::vector<std::int32_t>& unknown = op.unknownAt();
  const auto& nbr = op.neighbours();
  const auto& offset = op.neighbourOffsets();
  const std::size_t nk = nbr.size();
  if (nk > 32) throw std::logic_error("multigrid: a lattice stencil of more than 32 neighbours");
  std::array<std::array<std::uint8_t, 32>, 8> slot{};  // per place and stencil entry: neighbourBlock
  for (int p = 0; p < 8; ++p)
    for (std::size_t k = 0; k < nk; ++k) slot[std::size_t(p)][k] = std::uint8_t(neighbourBlock(p, offset[k]));
  std::array<long, 27> block_offset{};
  for (int t = 0; t < 27; ++t)
    block_offset[std::size_t(t)] = (t % 3 - 1) + grid1[0] * ((t / 3 % 3 - 1) + grid1[1] * (t / 9 - 1));
  std::array<double, 32> neg_w{};
  for (std::size_t k = 0; k < nk; ++k) neg_w[k] = -nbr[k].second;
  // Each block's first coarse unknown (coarse unknowns go by block): its pieces are the next ones.
  const std::size_t nblocks = std::size_t(grid1[0] * grid1[1] * grid1[2]);
  std::vector<int> block_first(nblocks + 1, 0);
  for (const std::int64_t B : ag.key) ++block_first[std::size_t(B) + 1];
  std::partial_sum(block_first.begin(), block_first.end(), block_first.begin());
  return galerkinRows(
      ag,
      [&](std::size_t I, CoarseRow& row, std::vector<int>& pos) {
        const std::int64_t q0 = ag.start[I], q1 = ag.start[I + 1];
        std::array<double, 27> sum{};  // per slot, while its block is taken as one piece
        std::uint32_t reached = 1u << kOwnBlock;  // slots some term landed in
        for (std::int64_t q = q0; q < q1; ++q) {
          const int u = ag.members[std::size_t(q)];
          const std::int64_t s = sites[std::size_t(u)];
          const auto& to = slot[place[std::size_t(u)]];
          sum[kOwnBlock] += dg[u];
          // Branch-free: a term without an unknown adds -w * 0 = -0, which changes no sum.
          for (std::size_t k = 0; k < nk; ++k) {
            const std::uint32_t held = std::uint32_t(unknown[std::size_t(s + nbr[k].first)] >= 0);
            sum[to[k]] += neg_w[k] * double(held);
            reached |= held << to[k];
          }
        }
        const std::int64_t B = ag.key[I];
        for (int t = 0; t < 27; ++t) {
          if (!((reached >> t) & 1u)) continue;
          // Unknowns of a block coupled inside it are one piece (aggregate()): the own block's
          // terms all belong to row I.
          if (t == kOwnBlock) {
            row.emplace_back(int(I), sum[std::size_t(t)]);
            continue;
          }
          const std::size_t Bt = std::size_t(B + block_offset[std::size_t(t)]);
          if (block_first[Bt + 1] - block_first[Bt] == 1) {
            row.emplace_back(block_first[Bt], sum[std::size_t(t)]);
            continue;
          }
          // A block of several pieces: each term to its neighbour's own coarse unknown.
          const std::size_t first = row.size();
          for (std::int64_t q = q0; q < q1; ++q) {
            const int u = ag.members[std::size_t(q)];
            const std::int64_t s = sites[std::size_t(u)];
            const auto& to = slot[place[std::size_t(u)]];
            for (std::size_t k = 0; k < nk; ++k)
              if (to[k] == t)
                if (const std::int32_t J = unknown[std::size_t(s + nbr[k].first)]; J >= 0)
                  addTo(row, pos, ag.agg[std::size_t(J)], neg_w[k]);
          }
          closeRow(row, pos, first);
        }
      },
      threads);
}

}  // namespace

RowMatrix latticeGalerkin(const LatticeBlocks& blocks, const LatticeOperator& op, int threads) {
  return op.imageCouplings() ? latticeGalerkinByLookup(blocks, op, threads) : byNeighbourBlock(blocks, op, threads);
}

}  // namespace poresph::detail
