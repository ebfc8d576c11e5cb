#pragma once
// Internal: exact volumes of spheres clipped by slabs and boxes, and of two-sphere lenses.
#include <vector>

#include "poresph/geom/shapes.hpp"

namespace poresph::geom::dem {

// Volume of a sphere (centre height zc, radius r) between the planes z = z0 and z = z1 (z0 <= z1).
double sphereSlabVolume(double zc, double r, double z0, double z1);

// Volume of the sphere inside the axis-aligned box [lo, hi]: analytic when the sphere's footprint
// lies inside the box's x-y rectangle, otherwise GSL adaptive quadrature over z of the exact
// circle-rectangle area.
double sphereBoxVolume(const Sphere& s, const Vec3& lo, const Vec3& hi);

// Volume of the lens common to two spheres of radii r1, r2 at centre distance d.
double lensVolume(double r1, double r2, double d);

// Solid volume in the slab z0 <= z <= z1 of a box periodic in x and y (periods box_x, box_y):
// the images make up what a side cuts off, so each sphere counts by its slab volume; lenses
// (nearest image) are subtracted when the centre of their base disc lies in the slab.
double solidVolumePeriodicSlab(const std::vector<Sphere>& spheres, double box_x, double box_y, double z0, double z1);

}  // namespace poresph::geom::dem
