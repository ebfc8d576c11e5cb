#pragma once
/// \file shapes.hpp
/// The solid bodies media are made of: spheres (packings, in-line arrays; circles in 2-D) and
/// oriented cuboids (plates). Plain value types shared by the generators and the voxeliser.
#include <array>

#include "poresph/particle_set.hpp"

namespace poresph::geom {

/// A sphere, or in 2-D a circle in the x-y plane (centre[2] ignored).
struct Sphere {
  Vec3 centre{0, 0, 0};  ///< [m]
  double radius = 0.0;   ///< [m]
};

/// A cuboid: the points centre + sum_a s_a axis[a] with |s_a| <= half[a].
/// The axes are orthonormal; for a plate axis[2] is the normal and half[2] the half-thickness.
struct Cuboid {
  Vec3 centre{0, 0, 0};
  std::array<Vec3, 3> axis{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  Vec3 half{0, 0, 0};  ///< half-extents along axis[0..2] [m]
};

}  // namespace poresph::geom
