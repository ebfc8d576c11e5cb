#pragma once
// The two implementations behind findConnectivity (connectivity.hpp), which picks the first when
// the set is a uniform lattice. latticeConnectivity: flood fill on the set's dense box:
// two particles are connected when they interact, i.e. when the weight class of their offset is
// nonzero (0 < r < 2h). A search through every present site for each component of the inlet
// sites (the set spans when one holds an outlet site and a fluid site), then one from the outlet
// sites none of those reached (a spanning medium needs little of it); a fluid particle is open
// when a search reaches it. The search claims runs along x, or, across wrapped or mirrored faces,
// goes breadth first over the stencil. Gives the same answer as the cell-list union-find, in a fraction
// of its time and memory (one byte per site).
//
//   const Connectivity c = latticeConnectivity(particles, *detectLattice(particles, h, D_e));
#include "discretisation/lattice_detect.hpp"
#include "discretisation/neighbours.hpp"
#include "poresph/connectivity.hpp"

namespace poresph::detail {

Connectivity latticeConnectivity(const ParticleSet& particles, const LatticeGrid& grid);

/// Any particle set: union-find over the pairs with 0 < r < 2h from a cell list (connectivity.cpp).
/// wrap: the periodic and mirrored axes (neighbours.hpp).
Connectivity unionFindConnectivity(const ParticleSet& particles, double h, const Wrap& wrap = {});

}  // namespace poresph::detail
