#include "discretisation/lattice_connectivity.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "poresph/stencil.hpp"

namespace poresph::detail {

namespace {
enum : std::uint8_t { kPresent = 1, kInlet = 2, kOutlet = 4, kFromInlet = 8, kFromOutlet = 16 };
}

Connectivity latticeConnectivity(const ParticleSet& p, const LatticeGrid& g) {
  const long nx = g.dims[0], ny = g.dims[1], nz = g.dims[2];
  std::vector<long> offsets;
  // Without images, a span fill: per neighbour row (dy, dz), how far along x the stencil reaches
  // (-1: not a neighbour row; 0: straight across; 1: also diagonally).
  std::array<std::array<int, 3>, 3> reach_x;
  for (auto& r : reach_x) r.fill(-1);
  for (const StencilOffset& o : interactionStencil(nz > 1 ? 3 : 2, 1.0))  // h <= dx: the 3^d cube at most
    if (g.w[std::size_t(o.r2 - 1)] != 0.0) {
      offsets.push_back(o.d[0] + nx * (o.d[1] + ny * o.d[2]));
      int& r = reach_x[std::size_t(o.d[1] + 1)][std::size_t(o.d[2] + 1)];
      r = std::max(r, std::abs(o.d[0]));
    }
  std::vector<std::uint8_t> state(g.sites(), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    state[std::size_t(g.site[i])] = std::uint8_t(kPresent | (p.kind[i] == Kind::Inlet    ? kInlet
                                                             : p.kind[i] == Kind::Outlet ? kOutlet
                                                                                         : 0));
  // The padding layer is never present, so a site's neighbours are always inside the box; across a
  // wrapped face they are the padding's images.
  const bool images = g.imagesAny();
  auto open = [&](long s, std::uint8_t mark) {
    return (state[std::size_t(s)] & kPresent) && !(state[std::size_t(s)] & mark);
  };
  // Marks every present site reached from the seeds (already marked), calling seen(state) for each
  // seed and each site reached. With images: breadth first over the stencil. Without: by runs
  // along x (the row's in-line neighbours are the run itself; a run's neighbour rows are scanned
  // over its x range widened by the stencil's reach), several times faster on a porous box.
  std::vector<std::int64_t> queue;
  struct Run {
    long row, x0, x1;  // [x0, x1) on row y + ny z, every site marked
  };
  std::vector<Run> runs;
  auto flood = [&](std::uint8_t mark, auto&& seen) {
    if (images) {
      for (std::size_t q = 0; q < queue.size(); ++q) {
        seen(state[std::size_t(queue[q])]);
        for (long off : offsets) {
          const long s = g.image(queue[q] + off);
          if (open(s, mark)) {
            state[std::size_t(s)] |= mark;
            queue.push_back(s);
          }
        }
      }
      return;
    }
    const bool along_x = reach_x[1][1] >= 1;
    // The run through the marked site `row * nx + x`, its sites marked and seen.
    auto claim = [&](long row, long x) {
      const long o = row * nx;
      long x0 = x, x1 = x + 1;
      if (along_x) {
        while (open(o + x0 - 1, mark)) state[std::size_t(o + --x0)] |= mark;
        while (open(o + x1, mark)) state[std::size_t(o + x1++)] |= mark;
      }
      for (long i = x0; i < x1; ++i) seen(state[std::size_t(o + i)]);
      runs.push_back({row, x0, x1});
    };
    for (std::int64_t s : queue) claim(long(s) / nx, long(s) % nx);
    queue.clear();
    while (!runs.empty()) {
      const Run r = runs.back();
      runs.pop_back();
      const long y = r.row % ny, z = r.row / ny;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy) {
          const int ext = reach_x[std::size_t(dy + 1)][std::size_t(dz + 1)];
          if (ext < 0 || (dy == 0 && dz == 0)) continue;
          if (y + dy < 0 || y + dy >= ny || z + dz < 0 || z + dz >= nz) continue;
          const long row = r.row + dy + ny * dz, o = row * nx;
          for (long x = std::max(0L, r.x0 - ext); x < std::min(nx, r.x1 + ext); ++x)
            if (open(o + x, mark)) {
              state[std::size_t(o + x)] |= mark;
              claim(row, x);
            }
        }
    }
  };
  Connectivity c;
  // The inlet's components one at a time: one spans when it holds an outlet and a fluid site.
  for (std::size_t s = 0; s < state.size(); ++s) {
    if (!(state[s] & kInlet) || (state[s] & kFromInlet)) continue;
    state[s] |= kFromInlet;
    queue.assign(1, std::int64_t(s));
    bool outlet = false, fluid = false;
    flood(kFromInlet, [&](std::uint8_t t) {
      outlet = outlet || (t & kOutlet);
      fluid = fluid || !(t & (kInlet | kOutlet));
    });
    c.spans = c.spans || (outlet && fluid);
  }
  // The outlet's components the inlet's do not hold (those are open already).
  queue.clear();
  for (std::size_t s = 0; s < state.size(); ++s)
    if ((state[s] & kOutlet) && !(state[s] & kFromInlet)) {
      state[s] |= kFromOutlet;
      queue.push_back(std::int64_t(s));
    }
  flood(kFromOutlet, [](std::uint8_t) {});
  c.open.assign(p.size(), false);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::uint8_t s = state[std::size_t(g.site[i])];
    if (p.kind[i] != Kind::Fluid) continue;
    if (s & (kFromInlet | kFromOutlet))
      c.open[i] = true;
    else
      ++c.closed_count;
  }
  return c;
}

}  // namespace poresph::detail
