#pragma once
// A test medium file as mkmedium writes a lattice medium: solid(i, j, k) of each site
// (lattice_media.hpp); with a `fill`, the pores that reach neither end (with fill's connectivity,
// i.e. its wrapped axes) are made solid and flood_filled is set, generator_params.h_factor 1;
// `periodic` is the file's flag. writeMedium stores it as a lattice (schema 3, grid `fluid`).
//
//   poresph::SteadySettings walls;
//   writeLatticeMedium(path, 3, {10, 9, 14}, 2, media::speckle, &walls, {false, false, false});
//   writeLatticeMedium(path, 3, {10, 9, 14}, 2, media::cavity, nullptr, {true, true, true});  // pores kept
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <functional>

#include "poresph/discretisation.hpp"
#include "poresph/mask_particles.hpp"
#include "poresph/medium_file.hpp"

namespace poresph::test {

inline void writeLatticeMedium(const std::filesystem::path& path, int dim, std::array<int, 3> n, int axis,
                               const std::function<bool(int, int, int)>& solid, const DiscretisationSettings* fill,
                               std::array<bool, 3> periodic) {
  Medium m;
  if (dim == 2) n[2] = 1, periodic[2] = false;
  const double dx = 1e-4;
  m.solid = openMask(n, dx);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        if (solid(i, j, k)) m.solid.solid[m.solid.index(i, j, k)] = 1;
  m.particles = particlesFromMask(m.solid, dim, axis);
  if (fill) {
    const Discretisation d(m.particles, *fill);
    for (std::size_t q = 0; q < m.particles.size(); ++q)
      if (m.particles.kind[q] == Kind::Fluid && !d.connectivity().open[q]) {
        int c[3] = {0, 0, 0};
        for (int a = 0; a < dim; ++a) c[a] = int(std::floor(m.particles.position[q][std::size_t(a)] / dx));
        m.solid.solid[m.solid.index(c[0], c[1], c[2])] = 1;
      }
    m.particles = particlesFromMask(m.solid, dim, axis);
  }
  m.particles.periodic = periodic;
  std::size_t pore = 0;
  for (auto v : m.solid.solid) pore += v == 0;
  m.info.porosity = m.info.porosity_open = double(pore) / double(m.solid.sites());
  m.info.flood_filled = fill != nullptr;
  m.info.generator = "poresph tests";
  m.info.generator_params = "{\"h_factor\": 1}";
  writeMedium(path.string(), m);
}

}  // namespace poresph::test
