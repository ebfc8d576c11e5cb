#pragma once
/// \file subvoxel.hpp
/// Sub-voxel geometry of circles, spheres and plates (mkmedium --subvoxel on; docs/GEOMETRY.md):
/// the fluid fraction phi of every lattice cell and, per particle, the pair apertures of
/// poresph/pair_aperture.hpp, from the exact cut volumes of cut_cell.hpp (circles, spheres) and
/// cuboid_union_volume.hpp (plates). Fluid particles then get
/// V = phi dx^dim and the solver gives every pair the conductance of the fluid in the box between
/// the two sites, so a surface is where it is, not where the site centres put it (docs/RESULTS.md
/// section 5.2: the 2-D circle array within 0.4 % of the exact value at dx = 0.1 mm, against 4-10 %
/// for the staircase). Overlapping spheres (DEM contacts) are subtracted once each and the fraction
/// clamped at 0: exact for disjoint bodies, an overlap's volume counted twice otherwise. Plates
/// are cut as a union: their overlaps count once.
///
/// \code
///   std::vector<double> phi = poresph::geom::cellFluidFractions(mask, 2, circles);
///   poresph::SolidMask cut = poresph::geom::cutCellMask(mask, phi, 1e-3);   // flood-fill this
///   poresph::Medium m = poresph::geom::makeMedium(cut, poresph::geom::floodFill(cut, 2, 1), e);
///   poresph::geom::applySubvoxel(m.particles, mask, phi, circles);            // V and apertures
///   // plates: cellFluidFractions(mask, plates), applySubvoxel(m.particles, mask, phi, plates)
/// \endcode
#include <vector>

#include "poresph/geom/shapes.hpp"
#include "poresph/geom/voxelise.hpp"  // PeriodicAxes
#include "poresph/medium_file.hpp"

namespace poresph::geom {

/// Sites whose cell holds less fluid than this are solid in the sub-voxel medium: they would add
/// unknowns of negligible volume (the 2-D array's tau moves by under 0.2 % between 0 and 1e-2).
inline constexpr double kSubvoxelFloor = 1e-3;

/// Fluid fraction of every cell of the lattice (index as mask.solid), the bodies cut exactly.
/// In 2-D a Sphere is a circle. Bodies are clipped at the column faces, except along the
/// `periodic` axes, where their images across the faces are cut too (as voxelise.hpp does).
std::vector<double> cellFluidFractions(const SolidMask& mask, int dim, const std::vector<Sphere>& bodies,
                                       const PeriodicAxes& periodic = {false, false, false});

/// The mask of the sub-voxel medium: solid where phi < floor (so sites whose centre is solid but
/// whose cell holds fluid become particles).
SolidMask cutCellMask(const SolidMask& mask, const std::vector<double>& phi, double floor = kSubvoxelFloor);

/// Turns a particle set emitted on cutCellMask(mask, phi) (geom/emit_particles.hpp) into the
/// sub-voxel one: fluid particles get V = phi dx^dim, every particle its pair apertures (the
/// boundary layers' cells are fluid; solid exists inside the column only). Along a `periodic`
/// lateral axis a particle's pairs across the face are those with the particle on the opposite
/// face, their boxes cut by the bodies' images; along a periodic gradient axis the pairs of the
/// end slices with the boundary layers see the images beyond the end (what the periodic cell of
/// the tensor couples across its wrap), in the column solve too. Throws std::invalid_argument when
/// a fluid particle is not on a site of mask or phi has the wrong size.
void applySubvoxel(ParticleSet& particles, const SolidMask& mask, const std::vector<double>& phi,
                   const std::vector<Sphere>& bodies, const PeriodicAxes& periodic = {false, false, false});

/// The same for plates (3-D, gradient along z): each cell's and each pair box's solid is the
/// volume of the union of the plates inside it (cuboidUnionBoxVolume), so overlaps count once.
/// Plates are clipped at the column faces except along the `periodic` axes, as for spheres.
/// Runs on the OpenMP threads. Throws std::invalid_argument when too many plates cut one box
/// (kMaxCuboidsPerBox).
std::vector<double> cellFluidFractions(const SolidMask& mask, const std::vector<Cuboid>& plates,
                                       const PeriodicAxes& periodic = {false, false, false});
void applySubvoxel(ParticleSet& particles, const SolidMask& mask, const std::vector<double>& phi,
                   const std::vector<Cuboid>& plates, const PeriodicAxes& periodic = {false, false, false});

/// What removeSealedCutCells took out.
struct SealedCutCells {
  std::size_t particles = 0, components = 0;
  double volume = 0.0;  ///< their fluid volume [m^dim]
};

/// Removes the fluid particles of a sub-voxel set (after applySubvoxel) that no chain of pairs
/// with fluid in their box (aperture > 0) joins to a boundary layer: cut cells the flood fill of
/// the cut-cell mask saw as open, though solid seals every pair they have. Left in, such a cell
/// has no conductance to anything and makes the system singular. Keeps the order of the rest.
SealedCutCells removeSealedCutCells(ParticleSet& particles, const SolidMask& mask, const std::vector<double>& phi,
                                    const PeriodicAxes& periodic = {false, false, false});

}  // namespace poresph::geom
