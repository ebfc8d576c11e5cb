#pragma once
/// \file lattice_box.hpp
/// One box of a lattice medium, read without the rest: what a rank of a distributed solve needs
/// (solver/petsc's solveSteadyByBox). A schema-3 lattice file (docs/MEDIUM_FORMAT.md) stores its
/// fluid sites as the BoolGrid `fluid`, the boundary layers implied, so a box of it is the grids
/// `fluid` and `solid` clipped to the box (OpenVDB's io::File::readGrid(name, bbox)), with no
/// particle list anywhere. readLatticeLayout() reads the metadata alone (dims, dx, axis, layers,
/// periodic axes, counts); readLatticeBox() then the sites of one index box and a halo around it.
/// Like readMedium(), each parses the file in a forked child with bounded memory and time, so a
/// damaged file gives a MediumError, not a crash or a hang.
///
/// What is checked per box: every site read lies inside lattice_dims, the grids' voxel size is
/// dx, and no site is both fluid and solid. (OpenVDB's clipped read prunes the tree, so a leaf
/// that is all fluid comes back as a tile: tiles are taken as their sites here, where readMedium
/// refuses a file that stores any.) The grids' site counts (the metadata
/// that catches a truncated grid) cannot be checked on one box: the boxes of a partition of the
/// lattice must together hold them, which checkPartitionCounts() checks once the caller has
/// summed its boxes' counts (e.g. over MPI ranks).
///
/// \code
///   poresph::LatticeLayout l = poresph::readLatticeLayout("medium.vdb");  // throws MediumError
///   poresph::SiteBox box{{0, 0, 0}, {l.dims[0], l.dims[1], l.dims[2] / 2}};
///   poresph::LatticeBoxSites b = poresph::readLatticeBox(l, box);          // halo of one site
///   poresph::LatticeBoxSites c = poresph::readLatticeBox(l, box, 1, {true, true, true});  // wrapped
///   bool fluid = b.fluid(i, j, k);     // any (i, j, k) of b.read
///   poresph::checkPartitionCounts(l, fluid_sum_over_boxes, solid_sum_over_boxes);
/// \endcode
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "poresph/medium_file.hpp"

namespace poresph {

/// The index box [lo, hi) of lattice sites (site (i, j, k) as in SolidMask; in 2-D lo[2] = 0, hi[2] = 1).
struct SiteBox {
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
  std::size_t sites() const {
    std::size_t n = 1;
    for (int a = 0; a < 3; ++a) n *= std::size_t(hi[std::size_t(a)] > lo[std::size_t(a)] ? hi[std::size_t(a)] - lo[std::size_t(a)] : 0);
    return n;
  }
  bool contains(int i, int j, int k) const {
    return i >= lo[0] && i < hi[0] && j >= lo[1] && j < hi[1] && k >= lo[2] && k < hi[2];
  }
};

/// What a schema-3 lattice file says of its lattice, without any site.
struct LatticeLayout {
  std::string path;
  MediumInfo info;
  /// The particle set's frame (dim, gradient axis, dx, column box, periodic axes), no particles.
  ParticleSet frame;
  std::array<int, 3> dims{0, 0, 0};  ///< lattice sites per axis (lattice_dims)
  /// Held boundary layers beyond each end of the gradient axis, each across the whole
  /// cross-section: inlet (C = 1) at axis index -1 ... -boundary_layers, outlet (C = 0) at
  /// dims[axis] ... dims[axis] + boundary_layers - 1.
  int boundary_layers = 0;
  std::int64_t fluid_site_count = 0, solid_site_count = 0;  ///< the grids' active voxels, as written
  std::size_t sites() const { return std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]); }
};

/// The fluid sites of one box and its halo.
struct LatticeBoxSites {
  SiteBox box;   ///< as asked
  /// The box grown by the halo, clipped to the lattice along the axes not wrapped: what fluid()
  /// covers. Along a wrapped axis it runs past the faces (e.g. from -1), and a site there is the
  /// one on the opposite side of the lattice (-1 is dims - 1).
  SiteBox read;
  std::vector<std::uint8_t> site_fluid;  ///< over `read`, x fastest: 1 = fluid site
  std::size_t box_fluid_sites = 0, box_solid_sites = 0;  ///< inside `box` (not the halo)
  /// Active voxels of both clipped grids (halo included): what the read kept. A wrapped halo's
  /// sites that the read already holds (along an axis the box spans whole) are copied, not read.
  std::size_t voxels_read = 0;
  bool fluid(int i, int j, int k) const { return site_fluid[index(i, j, k)] != 0; }
  /// The position of site (i, j, k) of `read` in site_fluid.
  std::size_t index(int i, int j, int k) const {
    const std::size_t nx = std::size_t(read.hi[0] - read.lo[0]), ny = std::size_t(read.hi[1] - read.lo[1]);
    return std::size_t(i - read.lo[0]) + nx * (std::size_t(j - read.lo[1]) + ny * std::size_t(k - read.lo[2]));
  }
};

/// The metadata of `path`. Throws MediumError (one line naming the file) for a file readMedium()
/// refuses at its metadata, and for any file that is not a schema-3 lattice medium (a point list,
/// or schema 1 or 2).
LatticeLayout readLatticeLayout(const std::string& path);

/// The fluid sites of `box` and of `halo` sites around it, read from the file of `layout` by
/// clipping its grids. The halo is clipped to the lattice, except along the axes `wrap` names,
/// where the halo beyond a face is read from the opposite side (a periodic cell's neighbours).
/// Throws MediumError for a box outside the lattice or empty, a wrapped halo wider than the
/// lattice, and for the faults listed in the file comment.
LatticeBoxSites readLatticeBox(const LatticeLayout& layout, const SiteBox& box, int halo = 1,
                               const std::array<bool, 3>& wrap = {false, false, false});

/// Throws MediumError ("damaged or truncated") unless the fluid and solid sites of a partition of
/// the lattice into boxes (each box's box_fluid_sites and box_solid_sites, summed) are the file's counts.
void checkPartitionCounts(const LatticeLayout& layout, std::int64_t fluid_sites, std::int64_t solid_sites);

}  // namespace poresph
