// Solid surface to STL through OpenVDB; see mesh_export.hpp.
#include "poresph/geom/mesh_export.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/TopologyToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace poresph::geom {
namespace {

using Tri = std::array<openvdb::Vec3s, 3>;

void writeBinary(std::ofstream& out, const std::vector<Tri>& tris) {
  char header[80] = "poresph solid surface (mm)";
  out.write(header, sizeof header);
  const std::uint32_t n = std::uint32_t(tris.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const Tri& t : tris) {
    openvdb::Vec3s nrm = (t[1] - t[0]).cross(t[2] - t[0]);
    nrm.normalize();
    float rec[12] = {nrm[0], nrm[1], nrm[2]};
    for (int v = 0; v < 3; ++v)
      for (int c = 0; c < 3; ++c) rec[3 + 3 * v + c] = t[v][c];
    out.write(reinterpret_cast<const char*>(rec), sizeof rec);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

void writeAscii(std::ofstream& out, const std::vector<Tri>& tris) {
  out << "solid poresph\n";
  for (const Tri& t : tris) {
    openvdb::Vec3s nrm = (t[1] - t[0]).cross(t[2] - t[0]);
    nrm.normalize();
    out << " facet normal " << nrm[0] << ' ' << nrm[1] << ' ' << nrm[2] << "\n  outer loop\n";
    for (int v = 0; v < 3; ++v) out << "   vertex " << t[v][0] << ' ' << t[v][1] << ' ' << t[v][2] << '\n';
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid poresph\n";
}

}  // namespace

std::size_t writeSolidStl(const std::string& path, const SolidMask& m, bool ascii) {
  openvdb::initialize();
  // Millimetre voxels whose centres sit at the lattice-site centres.
  const double dx_mm = m.dx * 1e3;
  openvdb::MaskGrid grid;
  auto xform = openvdb::math::Transform::createLinearTransform(dx_mm);
  xform->postTranslate(openvdb::Vec3d(m.origin[0] * 1e3 + 0.5 * dx_mm, m.origin[1] * 1e3 + 0.5 * dx_mm,
                                      m.origin[2] * 1e3 + 0.5 * dx_mm));
  grid.setTransform(xform);
  auto acc = grid.getAccessor();
  for (int k = 0; k < m.dims[2]; ++k)
    for (int j = 0; j < m.dims[1]; ++j)
      for (int i = 0; i < m.dims[0]; ++i)
        if (m.solid[m.index(i, j, k)]) acc.setValueOn(openvdb::Coord(i, j, k));

  std::vector<Tri> tris;
  if (grid.activeVoxelCount() > 0) {
    // No closing or smoothing: the surface is the voxel model, not a prettified one.
    openvdb::FloatGrid::Ptr sdf = openvdb::tools::topologyToLevelSet(grid, 3, 0, 0, 0);
    std::vector<openvdb::Vec3s> pts;
    std::vector<openvdb::Vec3I> tri;
    std::vector<openvdb::Vec4I> quad;
    openvdb::tools::volumeToMesh(*sdf, pts, tri, quad, 0.0, 0.0);
    tris.reserve(tri.size() + 2 * quad.size());
    // volumeToMesh winds its polygons clockwise seen from outside; reverse for STL.
    for (const auto& t : tri) tris.push_back({pts[t[0]], pts[t[2]], pts[t[1]]});
    for (const auto& q : quad) {
      tris.push_back({pts[q[0]], pts[q[2]], pts[q[1]]});
      tris.push_back({pts[q[0]], pts[q[3]], pts[q[2]]});
    }
  }

  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, ascii ? std::ios::out : std::ios::out | std::ios::binary);
    if (!out) throw std::runtime_error("stl: cannot write " + path);
    if (ascii) writeAscii(out, tris);
    else writeBinary(out, tris);
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error("stl: write failed for " + path);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("stl: cannot rename temporary to " + path);
  }
  return tris.size();
}

}  // namespace poresph::geom
