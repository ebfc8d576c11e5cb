#pragma once
// Test media of the lattice-file and PETSc engine tests: solid(i, j, k) of lattice site (i, j, k),
// for latticeColumn (lattice_column.hpp) or a mask (lattice_medium_file.hpp), each with a feature
// that can break a solve from a file's sites or a distributed one (dead ends, closed pores, a
// cavity to go round, a one-voxel throat).
//
//   ParticleSet p = latticeColumn(3, {10, 9, 14}, dx, 2, poresph::test::media::throat);
#include <cstdlib>

namespace poresph::test::media {

// About 40 % solid, no lattice symmetry: dead-end branches.
inline unsigned hash(int i, int j, int k) {
  return unsigned(i * 73856093) ^ unsigned(j * 19349663) ^ unsigned(k * 83492791);
}
inline bool speckle(int i, int j, int k) { return hash(i, j, k) % 5u < 2u; }
// The speckle with one fluid site sealed in a solid shell at (5, 5, 7): a closed pore among dead ends.
inline bool speckleWithPore(int i, int j, int k) {
  const bool shell = std::abs(i - 5) <= 1 && std::abs(j - 5) <= 1 && std::abs(k - 7) <= 1;
  return shell ? !(i == 5 && j == 5 && k == 7) : speckle(i, j, k);
}

// A solid shell (one site thick) sealing a 2 x 2 x 2 fluid cavity at (4..5, 4..5, 6..7), and
// a plate at z = 11 open only at x < 2, which the flow must go round.
inline bool cavity(int i, int j, int k) {
  const bool shell = i >= 3 && i <= 6 && j >= 3 && j <= 6 && k >= 5 && k <= 8;
  const bool inside = i >= 4 && i <= 5 && j >= 4 && j <= 5 && k >= 6 && k <= 7;
  return (shell && !inside) || (k == 11 && i >= 2);
}

// A solid plate across the column at z = 7 with a single open site: the one-voxel throat.
inline bool throat(int i, int j, int k) { return k == 7 && !(i == 5 && j == 4); }

}  // namespace poresph::test::media
