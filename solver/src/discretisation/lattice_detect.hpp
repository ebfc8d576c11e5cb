#pragma once
// Recognises a particle set on the dx lattice with one volume and one diffusivity (what mkmedium
// emits) and maps it onto a dense, padded box of sites: the one set of rules behind every lattice
// path (the Heun stencil, the implicit and steady matrix-free solvers, the flood-fill
// connectivity). Every position within 1e-6 dx of a site centre, volumes within 1e-12, identical
// diffusivities, h <= dx and a box at most 64 x the set (+ 1e6 sites); two particles on one site
// are refused (std::invalid_argument), not sent to the general path.
//
//   std::optional<LatticeGrid> g = detectLattice(particles, h, D_e);
//   if (g) site = g->site[i];   // dense index x + nx (y + ny z), one padding site on each side
//
// Along a wrapped or mirrored axis the box is the column exactly (its N sites plus the padding),
// and the padding sites stand for images: across the opposite face (wrapped) or the site beside
// them (mirrored, the face between them a mirror plane); image() maps them there.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "poresph/particle_set.hpp"

namespace poresph::detail {

struct LatticeGrid {
  std::array<long, 3> dims{1, 1, 1};  ///< dense box incl. one padding site each side (2-D: dims[2] = 1)
  std::vector<std::int64_t> site;     ///< particle -> dense site index
  double volume = 0.0;                ///< the particles' common volume [m^dim]
  double diffusivity = 0.0;           ///< their common relative diffusivity
  /// Pair weights V K F(r) [1/s] of the face (r = dx), edge (sqrt 2 dx) and corner (sqrt 3 dx)
  /// neighbours; 0 for a class at r >= 2h (not interacting).
  std::array<double, 3> w{0, 0, 0};
  std::array<bool, 3> wrap{false, false, false};    ///< periodic axes (the padding is the opposite face)
  std::array<bool, 3> mirror{false, false, false};  ///< mirrored axes (the padding is the site beside it)
  std::size_t sites() const { return std::size_t(dims[0] * dims[1] * dims[2]); }
  bool imagesAny() const {
    for (int a = 0; a < 3; ++a)
      if (wrap[std::size_t(a)] || mirror[std::size_t(a)]) return true;
    return false;
  }
  /// The site a dense index stands for: itself, or for the padding of a wrapped axis the site
  /// across the opposite face, of a mirrored axis the site beside it.
  long image(long s) const {
    long c[3] = {s % dims[0], (s / dims[0]) % dims[1], s / (dims[0] * dims[1])};
    for (std::size_t a = 0; a < 3; ++a) {
      const long last = dims[a] - 1;
      if (wrap[a]) c[a] = c[a] == 0 ? last - 1 : c[a] == last ? 1 : c[a];
      if (mirror[a]) c[a] = c[a] == 0 ? 1 : c[a] == last ? last - 1 : c[a];
    }
    return c[0] + dims[0] * (c[1] + dims[1] * c[2]);
  }
  /// True when site s (not padding) has a neighbour across a wrapped or mirrored face.
  bool onImageFace(long s) const {
    const long c[3] = {s % dims[0], (s / dims[0]) % dims[1], s / (dims[0] * dims[1])};
    for (std::size_t a = 0; a < 3; ++a)
      if ((wrap[a] || mirror[a]) && (c[a] == 1 || c[a] == dims[a] - 2)) return true;
    return false;
  }
};

/// Pair weights V K F(r) [1/s] of the face, edge and corner neighbours (LatticeGrid::w) of lattice
/// particles of volume `volume` and diffusivity D [m^2/s] (D_e times the relative one) at spacing
/// dx and smoothing length h: the one computation behind every lattice path, the distributed
/// steady solve (solver/petsc) included.
std::array<double, 3> latticePairWeights(int dim, double dx, double h, double volume, double D);

/// The dense-box description of a uniform lattice set, or nothing (h > dx, off-lattice positions,
/// mixed volumes or diffusivities, a box too sparse to be worth it). Throws std::invalid_argument
/// when two particles of a lattice set sit on one site. `wrap`: the periodic axes (the caller has
/// checked that every particle lies in the box along them); `mirror`: the mirrored axes; the
/// positions are read on `threads` threads (the result does not depend on them).
std::optional<LatticeGrid> detectLattice(const ParticleSet& particles, double h, double D_e,
                                         const std::array<bool, 3>& wrap = {false, false, false},
                                         const std::array<bool, 3>& mirror = {false, false, false}, int threads = 1);

}  // namespace poresph::detail
