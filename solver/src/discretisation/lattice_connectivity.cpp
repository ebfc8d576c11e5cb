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
  std::vector<std::int64_t> queue;
  auto flood = [&](std::uint8_t seed, std::uint8_t mark) {
    queue.clear();
    for (std::size_t s = 0; s < state.size(); ++s)
      if (state[s] & seed) {
        state[s] |= mark;
        queue.push_back(std::int64_t(s));
      }
    for (std::size_t q = 0; q < queue.size(); ++q)
      for (long off : offsets) {
        const long s = g.imagesAny() ? g.image(queue[q] + off) : queue[q] + off;
        std::uint8_t& t = state[std::size_t(s)];
        if ((t & kPresent) && !(t & mark)) {
          t |= mark;
          queue.push_back(s);
        }
      }
  };
  flood(kInlet, kFromInlet);
  flood(kOutlet, kFromOutlet);
  Connectivity c;
  c.open.assign(p.size(), false);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::uint8_t s = state[std::size_t(g.site[i])];
    if (p.kind[i] != Kind::Fluid) continue;
    if (s & (kFromInlet | kFromOutlet)) {
      c.open[i] = true;
      if ((s & kFromInlet) && (s & kFromOutlet)) c.spans = true;
    } else
      ++c.closed_count;
  }
  return c;
}

}  // namespace poresph::detail
