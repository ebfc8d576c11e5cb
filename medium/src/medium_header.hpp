#pragma once
// Internal to poresph::medium: what the whole-medium reader (medium_file.cpp) and the box reader
// (lattice_box.cpp) share: the grid names, one-line errors, the metadata section of a file and
// the voxel check of a mask grid. Keeps OpenVDB out of the public headers.
//
//   openvdb::io::File file(path);  file.open(false);
//   MediumHeader h = readHeader(file, path);   // throws MediumError naming the file and the fault
#include <openvdb/openvdb.h>

#include <string>

#include "poresph/medium_file.hpp"

namespace poresph::detail {

namespace vdb = openvdb;

constexpr const char* kSolidGrid = "solid";
constexpr const char* kParticleGrid = "particles";
constexpr const char* kFluidGrid = "fluid";
// The boundary layers a lattice medium's `fluid` grid implies at each end (docs/MEDIUM_FORMAT.md).
constexpr int kImpliedLayers = 3;

/// OpenVDB's type registry, once per process (what any read needs first).
void initialiseOpenVdb();

// A damaged file can put anything into a message (a type name of 100 MB, control bytes), so every
// message is cut to one printable line.
constexpr std::size_t kMaxWhat = 240;

inline std::string printable(const std::string& s, std::size_t limit) {
  std::string out;
  for (unsigned char c : s) {
    if (out.size() >= limit) {
      out += "...";
      break;
    }
    out += (c >= 0x20 && c < 0x7f) ? char(c) : '?';
  }
  return out;
}

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw MediumError(printable(path, 4096) + ": " + printable(what, kMaxWhat));
}

template <typename MetaT>
auto requireMeta(const vdb::MetaMap& meta, const std::string& path, const std::string& key) {
  auto value = meta.getMetadata<MetaT>(key);
  if (!value) {
    if (meta[key]) fail(path, "metadata '" + key + "' has type " + meta[key]->typeName() + ", expected " + MetaT::staticTypeName());
    fail(path, "metadata '" + key + "' is missing");
  }
  return value->value();
}

// Calls fn(c) for each active voxel c of a mask grid, refusing tiles and voxels outside lattice_dims.
template <class Fn>
void forEachLatticeVoxel(const vdb::BoolGrid& grid, const vdb::Vec3i& dims, const std::string& path, Fn&& fn) {
  for (auto it = grid.cbeginValueOn(); it; ++it) {
    if (!it.isVoxelValue()) fail(path, "grid '" + grid.getName() + "' has tile values; expected voxels only");
    const vdb::Coord c = it.getCoord();
    if (c.x() < 0 || c.y() < 0 || c.z() < 0 || c.x() >= dims[0] || c.y() >= dims[1] || c.z() >= dims[2])
      fail(path, "grid '" + grid.getName() + "' has a voxel outside lattice_dims");
    fn(c);
  }
}

/// The file's metadata, checked (docs/MEDIUM_FORMAT.md): the medium's info and the frame of its
/// particle set (no particles), the lattice dims, and the metadata map for what comes after.
struct MediumHeader {
  Medium medium;
  vdb::Vec3i dims{0, 0, 0};
  vdb::MetaMap::Ptr meta;
};
/// Reads the metadata of an open file. Throws MediumError.
MediumHeader readHeader(vdb::io::File& file, const std::string& path);

}  // namespace poresph::detail
