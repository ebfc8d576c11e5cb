#include "discretisation/lattice_connectivity.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <vector>

#include "common/disjoint_sets.hpp"
#include "common/parallel.hpp"
#include "poresph/stencil.hpp"

namespace poresph::detail {

namespace {

enum : std::uint8_t { kPresent = 1, kInlet = 2, kOutlet = 4, kFromInlet = 8, kFromOutlet = 16 };

/// Across wrapped or mirrored faces: breadth first over the stencil from each component of the
/// inlet sites (kFromInlet), then from the outlet sites none of those reached (kFromOutlet).
/// Returns whether an inlet component holds an outlet site and a fluid site.
bool floodAcrossImages(const LatticeGrid& g, const std::vector<long>& offsets, std::vector<std::uint8_t>& state) {
  std::vector<std::int64_t> queue;
  auto flood = [&](std::uint8_t mark, auto&& seen) {
    for (std::size_t q = 0; q < queue.size(); ++q) {
      seen(state[std::size_t(queue[q])]);
      for (long off : offsets) {
        const long s = g.image(queue[q] + off);
        if ((state[std::size_t(s)] & kPresent) && !(state[std::size_t(s)] & mark)) {
          state[std::size_t(s)] |= mark;
          queue.push_back(s);
        }
      }
    }
    queue.clear();
  };
  bool spans = false;
  for (std::size_t s = 0; s < state.size(); ++s) {
    if (!(state[s] & kInlet) || (state[s] & kFromInlet)) continue;
    state[s] |= kFromInlet;
    queue.assign(1, std::int64_t(s));
    bool outlet = false, fluid = false;
    flood(kFromInlet, [&](std::uint8_t t) {
      outlet = outlet || (t & kOutlet);
      fluid = fluid || !(t & (kInlet | kOutlet));
    });
    spans = spans || (outlet && fluid);
  }
  for (std::size_t s = 0; s < state.size(); ++s)
    if ((state[s] & kOutlet) && !(state[s] & kFromInlet)) {
      state[s] |= kFromOutlet;
      queue.push_back(std::int64_t(s));
    }
  flood(kFromOutlet, [](std::uint8_t) {});
  return spans;
}

/// Without images: the present sites' runs along x (single sites when the stencil does not reach
/// along x), joined by union-find wherever the stencil reaches from a run to one in a neighbour
/// row. reach_x[dy + 1][dz + 1]: how far along x the stencil reaches into row (dy, dz), -1 where
/// it does not. Marks kFromInlet on every site of a component holding an inlet or outlet site
/// (open); returns whether a component holds an inlet, an outlet and a fluid site.
bool joinRuns(const LatticeGrid& g, const std::array<std::array<int, 3>, 3>& reach_x, std::vector<std::uint8_t>& state,
              int threads) {
  const long nx = g.dims[0], ny = g.dims[1], nz = g.dims[2], rows = ny * nz;
  const bool along_x = reach_x[1][1] >= 1;
  auto present = [&](long s) { return (state[std::size_t(s)] & kPresent) != 0; };
  // Runs by row: row r's are [start[r], start[r + 1]), ascending in x.
  std::vector<std::int64_t> start(std::size_t(rows) + 1, 0);
  auto forRuns = [&](long r, auto&& fn) {
    const long o = r * nx;
    for (long x = 0; x < nx; ++x) {
      if (!present(o + x)) continue;
      const long x0 = x;
      while (along_x && x + 1 < nx && present(o + x + 1)) ++x;
      fn(x0, x + 1);
    }
  };
  forRange(0, std::size_t(rows), threads, [&](std::size_t r0, std::size_t r1) {
    for (std::size_t r = r0; r < r1; ++r) forRuns(long(r), [&](long, long) { ++start[r + 1]; });
  });
  std::partial_sum(start.begin(), start.end(), start.begin());
  const std::size_t runs = std::size_t(start.back());
  std::vector<std::int32_t> x0(runs), x1(runs);
  DisjointSets<std::int32_t> sets(runs);
  forRange(0, std::size_t(rows), threads, [&](std::size_t r0, std::size_t r1) {
    for (std::size_t r = r0; r < r1; ++r) {
      std::int64_t q = start[r];
      forRuns(long(r), [&](long a, long b) {
        x0[std::size_t(q)] = std::int32_t(a);
        x1[std::size_t(q)] = std::int32_t(b);
        ++q;
      });
    }
  });
  // Row r's runs joined to those of the rows ahead of it (dz > 0, or dz = 0 and dy > 0) that they
  // reach: the two rows' runs merged in x order.
  auto joinRow = [&](long r, long z_end) {
    const long y = r % ny, z = r / ny;
    for (int dz = 0; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy) {
        const int ext = reach_x[std::size_t(dy + 1)][std::size_t(dz + 1)];
        if (ext < 0 || (dz == 0 && dy <= 0)) continue;
        if (y + dy < 0 || y + dy >= ny || z + dz >= z_end) continue;
        const long rn = r + dy + ny * dz;
        std::int64_t b = start[std::size_t(rn)];
        const std::int64_t b_end = start[std::size_t(rn) + 1];
        for (std::int64_t a = start[std::size_t(r)]; a < start[std::size_t(r) + 1]; ++a) {
          // The runs of row rn over [x0 - ext, x1 + ext) of run a; b: the first that ends past x0 - ext.
          while (b < b_end && x1[std::size_t(b)] <= x0[std::size_t(a)] - ext) ++b;
          for (std::int64_t c = b; c < b_end && x0[std::size_t(c)] < x1[std::size_t(a)] + ext; ++c)
            sets.unite(std::int32_t(a), std::int32_t(c));
        }
      }
  };
  // Slabs of planes on the threads, each touching only its own runs' parents; then the joins
  // across the slabs' last planes, in turn.
  std::vector<long> slab_end;
  {
    const int nt = threadsFor(std::size_t(rows) * std::size_t(nx), threads);
    for (int t = 1; t <= nt; ++t) slab_end.push_back(nz * t / nt);
#pragma omp parallel for num_threads(nt) schedule(static, 1)
    for (int t = 0; t < nt; ++t) {
      const long z0 = t == 0 ? 0 : slab_end[std::size_t(t) - 1], z1 = slab_end[std::size_t(t)];
      for (long r = z0 * ny; r < z1 * ny; ++r) joinRow(r, z1);
    }
  }
  for (std::size_t t = 0; t + 1 < slab_end.size(); ++t)
    if (slab_end[t] > 0)
      for (long r = (slab_end[t] - 1) * ny; r < slab_end[t] * ny; ++r) joinRow(r, nz);
  // Per component (its root) the kinds of site it holds; then the open ones' sites marked.
  enum : std::uint8_t { kFluid = 32 };
  std::vector<std::uint8_t> kinds(runs, 0);
  auto forRunSites = [&](std::size_t r0, std::size_t r1, auto&& fn) {
    for (std::size_t r = r0; r < r1; ++r)
      for (std::int64_t q = start[r]; q < start[r + 1]; ++q)
        for (long x = x0[std::size_t(q)]; x < x1[std::size_t(q)]; ++x) fn(q, long(r) * nx + x);
  };
  for (std::size_t r = 0; r < std::size_t(rows); ++r)
    forRunSites(r, r + 1, [&](std::int64_t q, long s) {
      const std::uint8_t t = state[std::size_t(s)];
      kinds[std::size_t(sets.find(std::int32_t(q)))] |= std::uint8_t((t & (kInlet | kOutlet)) | (t == kPresent ? kFluid : 0));
    });
  bool spans = false;
  for (std::size_t q = 0; q < runs; ++q)
    spans = spans || (kinds[q] & (kInlet | kOutlet | kFluid)) == (kInlet | kOutlet | kFluid);
  forRange(0, std::size_t(rows), threads, [&](std::size_t r0, std::size_t r1) {
    forRunSites(r0, r1, [&](std::int64_t q, long s) {
      const std::int32_t a = sets.root(std::int32_t(q));  // no writes: other threads read too
      if (kinds[std::size_t(a)] & (kInlet | kOutlet)) state[std::size_t(s)] |= kFromInlet;
    });
  });
  return spans;
}

}  // namespace

Connectivity latticeConnectivity(const ParticleSet& p, const LatticeGrid& g, int threads) {
  const long nx = g.dims[0], ny = g.dims[1], nz = g.dims[2];
  std::vector<long> offsets;
  std::array<std::array<int, 3>, 3> reach_x;
  for (auto& r : reach_x) r.fill(-1);
  for (const StencilOffset& o : interactionStencil(nz > 1 ? 3 : 2, 1.0))  // h <= dx: the 3^d cube at most
    if (g.w[std::size_t(o.r2 - 1)] != 0.0) {
      offsets.push_back(o.d[0] + nx * (o.d[1] + ny * o.d[2]));
      int& r = reach_x[std::size_t(o.d[1] + 1)][std::size_t(o.d[2] + 1)];
      r = std::max(r, std::abs(o.d[0]));
    }
  // The padding layer is never present, so a site's neighbours are always inside the box; across a
  // wrapped face they are the padding's images.
  std::vector<std::uint8_t> state(g.sites(), 0);
  forRange(0, p.size(), threads, [&](std::size_t i0, std::size_t i1) {
    for (std::size_t i = i0; i < i1; ++i)
      state[std::size_t(g.site[i])] = std::uint8_t(kPresent | (p.kind[i] == Kind::Inlet    ? kInlet
                                                               : p.kind[i] == Kind::Outlet ? kOutlet
                                                                                           : 0));
  });
  Connectivity c;
  c.spans = g.imagesAny() ? floodAcrossImages(g, offsets, state) : joinRuns(g, reach_x, state, threads);
  c.open.assign(p.size(), false);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::Fluid) continue;
    if (state[std::size_t(g.site[i])] & (kFromInlet | kFromOutlet))
      c.open[i] = true;
    else
      ++c.closed_count;
  }
  return c;
}

}  // namespace poresph::detail
