#include "discretisation/lattice_connectivity.hpp"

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
  for (const StencilOffset& o : interactionStencil(nz > 1 ? 3 : 2, 1.0))  // h <= dx: the 3^d cube at most
    if (g.w[std::size_t(o.r2 - 1)] != 0.0) offsets.push_back(o.d[0] + nx * (o.d[1] + ny * o.d[2]));
  std::vector<std::uint8_t> state(g.sites(), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    state[std::size_t(g.site[i])] = std::uint8_t(kPresent | (p.kind[i] == Kind::Inlet    ? kInlet
                                                             : p.kind[i] == Kind::Outlet ? kOutlet
                                                                                         : 0));
  // The padding layer is never present, so a site's neighbours are always inside the box; across a
  // wrapped face they are the padding's images.
  const bool images = g.imagesAny();
  std::vector<std::int64_t> queue;
  // Breadth-first from queue[from] on, marking every present site reached; calls seen(state) for
  // each site taken from the queue.
  auto flood = [&](std::size_t from, std::uint8_t mark, auto&& seen) {
    for (std::size_t q = from; q < queue.size(); ++q) {
      seen(state[std::size_t(queue[q])]);
      for (long off : offsets) {
        const long s = images ? g.image(queue[q] + off) : queue[q] + off;
        std::uint8_t& t = state[std::size_t(s)];
        if ((t & kPresent) && !(t & mark)) {
          t |= mark;
          queue.push_back(s);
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
    flood(0, kFromInlet, [&](std::uint8_t t) {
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
  flood(0, kFromOutlet, [](std::uint8_t) {});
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
