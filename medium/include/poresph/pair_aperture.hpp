#pragma once
/// \file pair_aperture.hpp
/// Sub-voxel pair apertures (mkmedium --subvoxel on, docs/GEOMETRY.md): the fluid fraction c_ij of
/// the dx^dim box spanning two neighbouring lattice sites (from centre to centre along the axes
/// where they differ, the site's own width along the others). The solver then gives the pair the
/// conductance c_ij dx^(2 dim) K_ij F(r_ij) in place of V_i V_j K_ij F(r_ij) (METHOD.md section 3),
/// which puts a flat wall at its true position between the sites. Each particle carries the
/// apertures of its forward half of the h = dx stencil (offsets after 0 in z, y, x order with x
/// fastest: 4 in 2-D, 13 in 3-D), ParticleSet::aperture[i * apertureSlots(dim) + slot].
///
/// \code
///   const int s = poresph::apertureSlot(3, {1, 0, 0});   // >= 0: carried by the particle at the origin
///   double c = poresph::pairAperture(set, i, j, {1, 1, 0});  // j one site along +x and +y from i
/// \endcode
#include <array>
#include <cstddef>

#include "poresph/particle_set.hpp"

namespace poresph {

/// Apertures per particle: half the 3^dim - 1 neighbours.
inline int apertureSlots(int dim) { return dim == 2 ? 4 : 13; }

/// The slot of lattice offset o (each component -1, 0 or 1) when o is a forward offset, else
/// -1 - the slot of -o (the pair is carried by the other particle).
inline int apertureSlot(int dim, const std::array<int, 3>& o) {
  const int linear = (o[0] + 1) + 3 * (o[1] + 1) + (dim == 3 ? 9 * (o[2] + 1) : 0);
  const int centre = dim == 2 ? 4 : 13;
  return linear > centre ? linear - centre - 1 : -1 - (centre - linear - 1);
}

/// The forward offset of a slot (the inverse of apertureSlot).
inline std::array<int, 3> apertureOffset(int dim, int slot) {
  const int linear = slot + 1 + (dim == 2 ? 4 : 13);
  return {linear % 3 - 1, (linear / 3) % 3 - 1, dim == 3 ? linear / 9 - 1 : 0};
}

/// c_ij for particles i and j of a set that carries apertures, j at lattice offset o from i.
inline double pairAperture(const ParticleSet& p, std::size_t i, std::size_t j, const std::array<int, 3>& o) {
  const int n = apertureSlots(p.dim), s = apertureSlot(p.dim, o);
  return s >= 0 ? double(p.aperture[i * std::size_t(n) + std::size_t(s)])
                : double(p.aperture[j * std::size_t(n) + std::size_t(-1 - s)]);
}

}  // namespace poresph
