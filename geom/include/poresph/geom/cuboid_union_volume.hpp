#pragma once
/// \file cuboid_union_volume.hpp
/// The solid volume inside an axis-aligned box of a union of cuboids (plates; overlaps counted
/// once), exact up to floating point: inclusion-exclusion over the cuboids that reach the box,
/// each term the volume of the box clipped by the six faces of every cuboid of the term (a convex
/// polyhedron clipped plane by plane), terms whose intersection is empty pruned with all their
/// supersets. A box inside one cuboid is answered without clipping. Used for the sub-voxel
/// geometry of plate media (subvoxel.hpp); checked against CGAL's exact-kernel halfspace
/// intersection in tests/geom/test_plate_subvoxel.cpp.
///
/// \code
///   poresph::geom::Cuboid slab;                       // |z - 0.5| <= 0.25, wide in x and y
///   slab.centre = {0.5, 0.5, 0.5};
///   slab.half = {10, 10, 0.25};
///   double v = poresph::geom::cuboidUnionBoxVolume({&slab}, {0, 0, 0}, {1, 1, 1});  // 0.5
/// \endcode
#include <vector>

#include "poresph/geom/shapes.hpp"

namespace poresph::geom {

/// Volume of the union of the cuboids inside the box [lo, hi]. Cuboids that miss the box cost a
/// separating-axis test each. Throws std::invalid_argument when more than kMaxCuboidsPerBox of
/// them cut the box (the inclusion-exclusion is exponential in that number).
double cuboidUnionBoxVolume(const std::vector<const Cuboid*>& cuboids, const Vec3& lo, const Vec3& hi);

/// Beyond this many cuboids cutting one box cuboidUnionBoxVolume refuses (2^24 terms at worst).
inline constexpr int kMaxCuboidsPerBox = 24;

/// True unless a separating axis (the box's or the cuboid's) shows that the cuboid misses the
/// box [lo, hi]: a cheap, conservative candidate test (edge-cross axes are not tried).
bool cuboidMayTouchBox(const Cuboid& c, const Vec3& lo, const Vec3& hi);

}  // namespace poresph::geom
