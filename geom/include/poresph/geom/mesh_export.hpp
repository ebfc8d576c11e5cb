#pragma once
/// \file mesh_export.hpp
/// The solid surface of a voxelised column as an STL file, for ParaView or Blender.
/// The solid sites become the active voxels of an OpenVDB MaskGrid (voxel centres at the lattice
/// site centres), tools::topologyToLevelSet turns them into a narrow-band level set whose zero
/// crossing follows the voxel faces, and tools::volumeToMesh extracts that surface; quads are split
/// into triangles wound counter-clockwise seen from outside the solid. The surface is closed at the
/// column faces. Coordinates are written in millimetres (the usual STL convention). A 2-D mask is
/// exported as a slab one lattice spacing thick.
///
/// \code
///   std::size_t triangles = poresph::geom::writeSolidStl("solid.stl", mask);  // binary STL
/// \endcode
#include <cstddef>
#include <string>

#include "poresph/medium_file.hpp"

namespace poresph::geom {

/// Writes the surface of the solid of `mask` to `path` (binary STL unless `ascii`), through a
/// temporary file renamed on success. Returns the number of triangles (0 for an all-pore mask:
/// a valid empty STL). Throws std::runtime_error when the file cannot be written.
std::size_t writeSolidStl(const std::string& path, const SolidMask& mask, bool ascii = false);

}  // namespace poresph::geom
