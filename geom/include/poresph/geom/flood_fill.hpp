#pragma once
/// \file flood_fill.hpp
/// Which pore sites the solver can reach from the end reservoirs, with the solver's own
/// connectivity (METHOD.md section 2): two particles interact when 0 < r < 2h, so on the lattice
/// two pore sites are joined when their offset (a, b, c) (in sites) has 0 < a^2 + b^2 + c^2 <
/// (2 h/dx)^2; at h = dx that is the 26-neighbourhood (8 in 2-D), and (2, 0, 0) is not joined.
/// A pore site in slice k along the gradient axis touches the inlet reservoir (boundary particles
/// at slices -1, -2, -3, across the whole cross-section) when (k + 1)^2 < (2 h/dx)^2, the
/// outlet when (N - k)^2 < (2 h/dx)^2. Everything else not reached is a closed pore.
/// Along the `periodic` lateral axes the offsets wrap (site N_a - 1 neighbours site 0), so a pore
/// that reaches an end face only through a periodic face is open. The gradient axis never wraps:
/// every site within reach of the opposite end slice is already a seed of that end, so the wrap
/// there could open nothing, and it would let `spans` count a path that bypasses the column.
/// OpenVDB's segmentActiveVoxels is 6-connected, hence this breadth-first search of our own.
///
/// \code
///   poresph::geom::FloodFill f = poresph::geom::floodFill(mask, 3, 2);  // h = dx
///   if (!f.spans) throw ...;   // no open path from inlet to outlet
///   bool keep = f.open(mask.index(i, j, k));
/// \endcode
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "poresph/medium_file.hpp"
#include "poresph/stencil.hpp"  // interactionStencil: which sites the fill joins

namespace poresph::geom {

struct FloodFill {
  static constexpr std::uint8_t kFromInlet = 1, kFromOutlet = 2;
  std::vector<std::uint8_t> reach;    ///< per site: kFromInlet | kFromOutlet bits; 0 = solid or closed
  std::size_t pore_sites = 0;         ///< all pore sites
  std::size_t open_sites = 0;         ///< pore sites reached from an end face (dead ends included)
  std::size_t closed_sites = 0;       ///< pore sites reached from neither
  std::size_t closed_components = 0;  ///< connected pieces of the closed pore space
  bool spans = false;                 ///< some pore path joins inlet and outlet

  bool open(std::size_t site) const { return reach[site] != 0; }
};

/// Flood fill of the pore space of `mask` from both end faces of gradient axis `axis`, wrapping
/// along the periodic axes other than `axis`. Throws std::invalid_argument on dim not 2 or 3,
/// axis outside [0, dim), h_factor <= 0, a mask whose solid vector does not match its dims, or
/// periodic[2] in 2-D.
FloodFill floodFill(const SolidMask& mask, int dim, int axis, double h_factor = 1.0,
                    const std::array<bool, 3>& periodic = {false, false, false});

}  // namespace poresph::geom
