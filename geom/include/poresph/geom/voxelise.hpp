#pragma once
/// \file voxelise.hpp
/// The column lattice and exact voxelisation of solid bodies at lattice-site centres
/// (METHOD.md section 4): site (i, j, k) is solid when its centre
/// origin + ((i + 1/2) dx, (j + 1/2) dx, (k + 1/2) dx) lies inside (or on) a body.
/// Bodies are clipped at the column faces simply because only sites inside the column exist,
/// except along the axes marked `periodic`: there a body that crosses a face reappears on the
/// opposite one (every image shifted by a whole number of periods P_a = dims[a] dx that reaches
/// into the column is voxelised too), so the mask is one cell of a periodic medium.
///
/// Why no OpenVDB voxeliser here: OpenVDB 10 has no oriented-box rasteriser, and
/// ParticlesToLevelSet drops spheres outside its radius limits; an exact centre-inside test per
/// body over its index bounding box is simple, exact and fast (a paper-size plate medium is a few
/// million tests). OpenVDB is used where it does help: surface meshing (mesh_export.hpp).
///
/// \code
///   poresph::SolidMask m = poresph::geom::makeLattice(2, {12e-3, 12e-3, 0}, 1e-4);  // 120 x 120
///   poresph::geom::addSphere(m, 2, {{1.5e-3, 1.5e-3, 0}, 1e-3});
///   double n = poresph::geom::porosity(m);
/// \endcode
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "poresph/geom/shapes.hpp"
#include "poresph/medium_file.hpp"

namespace poresph::geom {

/// Number of lattice sites that best fits length L at spacing dx: round(L / dx), at least 1.
int sitesAlong(double length, double dx);

/// An all-pore lattice with origin 0 and N_a = sitesAlong(size[a], dx) sites along each of the
/// first `dim` axes (dims[2] = 1 in 2-D). The column actually covered is N_a dx, which may differ
/// from the request by up to dx/2 per axis. Throws std::invalid_argument on dim not 2 or 3,
/// dx <= 0 or a non-positive size.
SolidMask makeLattice(int dim, const Vec3& size, double dx);

/// Axes along which bodies wrap across the column faces (x, y, z).
using PeriodicAxes = std::array<bool, 3>;

/// Marks the sites whose centres lie in the body (or, along `periodic` axes, in one of its images
/// shifted by whole periods); returns how many turned from pore to solid. If `changed` is given,
/// the indices of those sites are appended (so a caller can undo a body). In 2-D (dim = 2) a
/// Sphere is a circle in the x-y plane and periodic[2] is ignored.
std::size_t addSphere(SolidMask& mask, int dim, const Sphere& s, std::vector<std::size_t>* changed = nullptr,
                      const PeriodicAxes& periodic = {false, false, false});
std::size_t addCuboid(SolidMask& mask, const Cuboid& c, std::vector<std::size_t>* changed = nullptr,
                      const PeriodicAxes& periodic = {false, false, false});

/// Convenience: every body of a list.
void addSpheres(SolidMask& mask, int dim, const std::vector<Sphere>& spheres,
                const PeriodicAxes& periodic = {false, false, false});

/// Number of solid sites.
std::size_t solidCount(const SolidMask& mask);

/// Pore fraction of the lattice, closed pores included.
double porosity(const SolidMask& mask);

/// Checks that the thinnest solid feature (a plate's thickness, a sphere's diameter), of size
/// `thinnest`, is resolved by the lattice. Throws std::invalid_argument when it is under 1 dx
/// (the body could vanish or break into pieces); returns a one-line warning when it is under
/// 2 dx (the 26-neighbour stencil can then leak through it diagonally), else an empty string.
std::string checkResolution(double thinnest, double dx, const std::string& what);

}  // namespace poresph::geom
