#pragma once
/// \file cut_cell.hpp
/// Exact volumes of a body cut by an axis-aligned box: the area of a circle inside a rectangle
/// (closed form: the chord length integrated piecewise, sqrt(r^2 - u^2) having an elementary
/// antiderivative), and the volume of a sphere inside a box (the circle's closed form integrated
/// over the box's height by Gauss-Legendre quadrature between the heights where the slice's circle
/// meets an edge or a corner of the box, in a cosine substitution that removes the square-root
/// endpoint behaviour: relative error below 1e-12). Used for the sub-voxel fluid fractions
/// (subvoxel.hpp).
///
/// \code
///   double a = poresph::geom::circleBoxArea({0, 0, 0}, 1.0, {0, 0, 0}, {2, 2, 0});     // pi / 4
///   double v = poresph::geom::sphereBoxVolume({0, 0, 0}, 1.0, {-1, -1, 0}, {1, 1, 1});  // 2 pi / 3
/// \endcode
#include "poresph/particle_set.hpp"

namespace poresph::geom {

/// Area of the disc (centre c[0], c[1], radius r) inside [lo[0], hi[0]] x [lo[1], hi[1]].
double circleBoxArea(const Vec3& c, double r, const Vec3& lo, const Vec3& hi);

/// Volume of the ball (centre c, radius r) inside the box [lo, hi].
double sphereBoxVolume(const Vec3& c, double r, const Vec3& lo, const Vec3& hi);

}  // namespace poresph::geom
