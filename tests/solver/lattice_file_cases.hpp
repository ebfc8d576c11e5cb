#pragma once
// The lattice files every solve from a file's sites is checked on against solveSteady of the
// same file read whole (the built-in one in test_steady_lattice_file.cpp, the distributed one in
// tests/petsc): the media of lattice_media.hpp with a feature that can break such a solve (dead
// ends, a cavity to go round, a one-voxel throat, whole 8^3 leaves of fluid), under walls,
// mirrors and periodic lateral faces, in 2-D, and with the gradient along x.
//
//   for (const LatticeFileCase& c : latticeFileCases()) {
//     const SteadySettings s = c.settings(1);                      // its lateral faces, one thread
//     writeLatticeMedium(path, c.dim, c.n, c.axis, c.solid, &c.fill(), c.periodic);
//     compare(solveSteady(readMedium(path).particles, s), mySolve(path, s), c.what);
//   }
#include <array>
#include <string>
#include <vector>

#include "lattice_media.hpp"
#include "poresph/steady.hpp"

namespace poresph::test {

struct LatticeFileCase {
  std::string file;             // the file's name: cases that share one share their medium
  int dim = 3;
  std::array<int, 3> n{1, 1, 1};
  int axis = 2;
  bool (*solid)(int, int, int) = nullptr;
  std::array<bool, 3> periodic{false, false, false};  // the file's flag; its flood fill wraps there
  std::array<bool, 3> wrap{false, false, false};      // the solve's lateral faces
  std::array<bool, 3> mirror{false, false, false};
  std::string what;
  /// The solve's settings: its lateral faces, tolerance 1e-11.
  SteadySettings settings(int threads) const {
    SteadySettings s;
    s.wrap = wrap;
    s.mirror = mirror;
    s.tolerance = 1e-11;
    s.threads = threads;
    return s;
  }
  /// The flood fill's settings: the file's periodic axes wrapped (as mkmedium fills).
  DiscretisationSettings fill() const {
    DiscretisationSettings f;
    for (int a = 0; a < 3; ++a) f.wrap[std::size_t(a)] = periodic[std::size_t(a)] && a != axis;
    return f;
  }
};

inline const std::vector<LatticeFileCase>& latticeFileCases() {
  using namespace media;
  constexpr std::array<bool, 3> no{false, false, false}, xy{true, true, false}, x{true, false, false},
      y{false, true, false}, z{false, false, true};
  static const std::vector<LatticeFileCase> cases = {
      {"speckle", 3, {10, 9, 14}, 2, speckle, no, no, no, "speckle, walls"},
      {"speckle", 3, {10, 9, 14}, 2, speckle, no, no, xy, "speckle, mirror x y"},
      {"speckle_periodic", 3, {10, 9, 14}, 2, speckle, xy, xy, no, "speckle, periodic x y"},
      {"speckle_periodic_x", 3, {10, 9, 14}, 2, speckle, x, x, no, "speckle, periodic x, walls y"},
      {"speckle_periodic_x", 3, {10, 9, 14}, 2, speckle, x, x, y, "speckle, periodic x, mirror y"},
      {"cavity", 3, {9, 9, 14}, 2, cavity, no, no, no, "cavity"},
      {"throat", 3, {10, 9, 14}, 2, throat, no, no, no, "throat, walls"},
      {"throat", 3, {10, 9, 14}, 2, throat, no, xy, no, "throat, wrapped (seamed)"},
      {"throat_wide", 3, {16, 16, 20}, 2, throat, no, no, no, "throat, 16 x 16 x 20 (all-fluid leaves)"},
      {"speckle_2d", 2, {24, 30, 1}, 1, speckle, x, x, no, "2-D, periodic x"},
      {"speckle_x", 3, {14, 9, 10}, 0, speckle, z, z, y, "gradient x, mirror y, periodic z"},
  };
  return cases;
}

}  // namespace poresph::test
