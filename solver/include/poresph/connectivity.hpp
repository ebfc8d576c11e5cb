#pragma once
/// \file connectivity.hpp
/// Which fluid particles the solver can reach from a boundary: two particles are connected when
/// they interact, 0 < r < 2h (METHOD.md section 2). Used to exclude closed pores from the profile
/// and to detect a medium with no open path.
#include <cstddef>
#include <vector>

#include "poresph/particle_set.hpp"

namespace poresph {

struct Connectivity {
  std::vector<bool> open;       ///< per particle: fluid reachable from an inlet or outlet particle
  std::size_t closed_count = 0; ///< fluid particles not reachable
  bool spans = false;           ///< some fluid path joins inlet and outlet
};

Connectivity findConnectivity(const ParticleSet& particles, double h);

}  // namespace poresph
