#pragma once
/// \file memory_budget.hpp
/// Refusing, before allocating, a lattice or an image that cannot become a medium in this
/// machine's memory: building one (mask, flood-fill marks, the particles of its pore sites) takes
/// at least kBuildBytesPerSite bytes a site, compared with what /proc/meminfo says is available.
///
/// \code
///   poresph::geom::refuseBeyondMemory("sample.tif", 2e10);  // throws std::invalid_argument:
///   // "sample.tif: 2e+10 voxels need at least 480 GB to become a medium (24 B a voxel), more than the 22.9 GB free"
/// \endcode
#include <string>

namespace poresph::geom {

/// The least memory a site of the column costs mkmedium (mask, flood fill, particles).
constexpr double kBuildBytesPerSite = 24.0;

/// The memory available to a new process (MemAvailable), or 0 when unknown.
double availableMemoryBytes();

/// Throws std::invalid_argument "<what>: <sites> voxels need at least ... GB ..., more than the ... GB
/// free" when `sites` times kBuildBytesPerSite exceeds the available memory (never when unknown).
void refuseBeyondMemory(const std::string& what, double sites);

}  // namespace poresph::geom
