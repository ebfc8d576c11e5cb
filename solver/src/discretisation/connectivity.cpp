// Closed-pore detection for any particle set: union-find over the interaction graph (pairs with
// 0 < r < 2h, and a nonzero aperture where the set has sub-voxel apertures) from a cell list; a
// fluid particle is open when its component holds a boundary particle. (Lattice sets get the
// dense-box search of lattice_connectivity.cpp, faster and one byte per site; the Discretisation
// chooses.)
#include "poresph/connectivity.hpp"

#include <array>
#include <cmath>

#include "common/validate.hpp"
#include "discretisation/lattice_connectivity.hpp"
#include "discretisation/neighbours.hpp"
#include "common/disjoint_sets.hpp"
#include "poresph/discretisation.hpp"
#include "poresph/pair_aperture.hpp"

namespace poresph {


namespace detail {

Connectivity unionFindConnectivity(const ParticleSet& particles, double h, const Wrap& wrap) {
  const std::size_t n = particles.size();
  detail::CellList cells(particles.position, particles.dim, 2.0 * h, wrap);
  DisjointSets<> sets(n);
  // A sub-voxel pair whose box holds no fluid (aperture 0) has no conductance: it joins nothing,
  // or a cut cell walled in by such pairs would count as open and make the system singular.
  const bool apertures = !particles.aperture.empty();
  for (std::size_t i = 0; i < n; ++i)
    cells.forEachNeighbour(i, [&](std::size_t j, const Vec3& d, double) {
      if (j <= i) return;
      if (apertures) {
        std::array<int, 3> o{0, 0, 0};
        for (int a = 0; a < particles.dim; ++a) o[std::size_t(a)] = int(std::lround(d[std::size_t(a)] / particles.dx));
        if (pairAperture(particles, i, j, o) <= 0.0) return;
      }
      sets.unite(i, j);
    });
  std::vector<char> has_inlet(n, 0), has_outlet(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (particles.kind[i] == Kind::Inlet) has_inlet[sets.find(i)] = 1;
    if (particles.kind[i] == Kind::Outlet) has_outlet[sets.find(i)] = 1;
  }
  Connectivity c;
  c.open.assign(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (particles.kind[i] != Kind::Fluid) continue;
    const std::size_t root = sets.find(i);
    if (has_inlet[root] || has_outlet[root]) {
      c.open[i] = true;
      if (has_inlet[root] && has_outlet[root]) c.spans = true;
    } else {
      ++c.closed_count;
    }
  }
  return c;
}

}  // namespace detail

Connectivity findConnectivity(const ParticleSet& particles, double h) {
  detail::validateParticles(particles);
  detail::requirePositive(h, "smoothing length h");
  // Only which weight classes interact matters here, not the weights: any positive D_e will do.
  DiscretisationSettings s;
  s.D_e = 1.0;
  s.h_factor = h / particles.dx;
  return Discretisation(particles, s).connectivity();
}

}  // namespace poresph
