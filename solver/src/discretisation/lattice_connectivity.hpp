#pragma once
// The two implementations behind findConnectivity (connectivity.hpp), which picks the first when
// the set is a uniform lattice. latticeConnectivity works on the set's dense box (one byte per
// site): two particles are connected when they interact, i.e. when the weight class of their
// offset is nonzero (0 < r < 2h). A fluid particle is open when its component holds an inlet or
// outlet site; the set spans when a component holds an inlet, an outlet and a fluid site. Without
// wrapped or mirrored faces the present sites' runs along x are joined by union-find, slabs of
// planes on `threads` threads; across such faces a breadth-first search goes over the stencil
// from the inlet's components, then from the outlet sites none of them reached. Gives the same
// answer as the cell-list union-find, in a fraction of its time and memory.
//
//   const Connectivity c = latticeConnectivity(particles, *detectLattice(particles, h, D_e), threads);
#include "discretisation/lattice_detect.hpp"
#include "discretisation/neighbours.hpp"
#include "poresph/connectivity.hpp"

namespace poresph::detail {

Connectivity latticeConnectivity(const ParticleSet& particles, const LatticeGrid& grid, int threads = 1);

/// Any particle set: union-find over the pairs with 0 < r < 2h from a cell list (connectivity.cpp).
/// wrap: the periodic and mirrored axes (neighbours.hpp).
Connectivity unionFindConnectivity(const ParticleSet& particles, double h, const Wrap& wrap = {});

}  // namespace poresph::detail
