// readLatticeLayout / readLatticeBox (lattice_box.hpp): the metadata section shared with readMedium
// (medium_header.hpp), then the two mask grids clipped to one box by OpenVDB's partial read (one
// read per piece of a halo wrapped across the lattice's faces that the box does not already hold).
#include "poresph/lattice_box.hpp"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "medium_header.hpp"

namespace poresph {

using namespace detail;

namespace {

std::string boxText(const SiteBox& b) {
  std::string t;
  for (int a = 0; a < 3; ++a)
    t += (a ? " x " : "") + std::to_string(b.lo[std::size_t(a)]) + ".." + std::to_string(b.hi[std::size_t(a)]);
  return t;
}

void openFile(vdb::io::File& file, const std::string& path) {
  try {
    file.open(false);
  } catch (const std::exception& e) {
    fail(path, std::string("not a readable OpenVDB file (") + e.what() + ")");
  }
}

void requireVoxelSize(const vdb::GridBase& grid, double dx, const std::string& path) {
  if (std::abs(grid.voxelSize()[0] - dx) > 1e-9 * dx)
    fail(path, "grid '" + grid.getName() + "' voxel size disagrees with dx");
}

// The mask grid `name` clipped to the sites of `box`: its world box runs from a quarter site past
// the centre of the first site to a quarter past that of the last, which OpenVDB's conversion to
// index space gives as exactly those sites whether it rounds or floors.
vdb::BoolGrid::Ptr readClipped(vdb::io::File& file, const LatticeLayout& l, const char* name, const SiteBox& box) {
  const ParticleSet& p = l.frame;
  vdb::Vec3d lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = p.lo[std::size_t(a)] + (box.lo[std::size_t(a)] + 0.75) * p.dx;
    hi[a] = p.lo[std::size_t(a)] + (box.hi[std::size_t(a)] - 0.25) * p.dx;
  }
  // The whole lattice is read unclipped: clipping every node to a box that holds them all cost
  // as much as iterating the voxels.
  const bool whole = box.lo == std::array<int, 3>{0, 0, 0} && box.hi == l.dims;
  const auto grid = vdb::gridPtrCast<vdb::BoolGrid>(whole ? file.readGrid(name) : file.readGrid(name, vdb::BBoxd(lo, hi)));
  if (!grid) fail(l.path, std::string("grid '") + name + "' is not a BoolGrid");
  requireVoxelSize(*grid, p.dx, l.path);
  // The clipped read prunes the tree, so a fully fluid (or solid) leaf comes back as a tile: its
  // voxels again, at most the box's (the file's own tiles, which readMedium refuses, are then
  // indistinguishable and taken as their sites).
  grid->tree().voxelizeActiveTiles(false);
  return grid;
}

// Field by field, in one order for both sides of readInChild.
template <typename Io, typename L>
void transferLayout(Io& io, L& l) {
  io.str(l.path);
  transferInfo(io, l.info);
  transferFrame(io, l.frame);
  io.pod(l.dims), io.pod(l.boundary_layers), io.pod(l.fluid_site_count), io.pod(l.solid_site_count);
}
template <typename Io, typename B>
void transferBox(Io& io, B& b) {
  io.pod(b.box), io.pod(b.read), io.vec(b.site_fluid);
  io.pod(b.box_fluid_sites), io.pod(b.box_solid_sites), io.pod(b.voxels_read);
}

LatticeLayout layoutOf(const std::string& path) {
  vdb::io::File file(path);
  openFile(file, path);
  MediumHeader h = readHeader(file, path);
  LatticeLayout l;
  l.path = path;
  l.info = h.medium.info;
  l.frame = h.medium.particles.frame();
  l.dims = {h.dims[0], h.dims[1], h.dims[2]};
  if (l.info.schema_version < 3 || !file.hasGrid(kFluidGrid) || file.hasGrid(kParticleGrid))
    fail(path, "not a lattice medium (schema 3 with grid 'fluid'): its particles are a point list; read it whole");
  if (!file.hasGrid(kSolidGrid)) fail(path, "grid 'solid' is missing");
  l.boundary_layers = kImpliedLayers;
  l.fluid_site_count = requireMeta<vdb::Int64Metadata>(*h.meta, path, "fluid_site_count");
  l.solid_site_count = requireMeta<vdb::Int64Metadata>(*h.meta, path, "solid_site_count");
  const std::int64_t sites = std::int64_t(l.sites());
  if (l.fluid_site_count < 0 || l.solid_site_count < 0 || l.fluid_site_count + l.solid_site_count > sites)
    fail(path, "fluid_site_count " + std::to_string(l.fluid_site_count) + " and solid_site_count " +
                   std::to_string(l.solid_site_count) + " do not fit the lattice's " + std::to_string(sites) + " sites");
  for (const char* name : {kFluidGrid, kSolidGrid}) requireVoxelSize(*file.readGridMetadata(name), l.frame.dx, path);
  file.close();
  return l;
}

// Along one axis, a span of a box's read (read coordinates [lo, hi)) and where its sites lie in
// the lattice (read = lattice + shift): the span inside the lattice (shift 0) and, along a wrapped
// axis, the spans past either face, taken from the other end. A span past a face whose sites the
// span inside already holds (a box across the whole axis) is copied from it, not read again.
struct ReadSpan {
  int lo, hi, shift;
  bool copied;
};

std::array<std::vector<ReadSpan>, 3> readSpans(const SiteBox& read, const std::array<int, 3>& dims) {
  std::array<std::vector<ReadSpan>, 3> spans;
  for (std::size_t a = 0; a < 3; ++a) {
    const int n = dims[a], lo = read.lo[a], hi = read.hi[a];
    const ReadSpan inside{std::max(0, lo), std::min(n, hi), 0, false};
    spans[a].push_back(inside);
    auto held = [&](int from, int to) { return from >= inside.lo && to <= inside.hi; };  // lattice [from, to)
    if (lo < 0) spans[a].push_back({lo, 0, -n, held(lo + n, n)});
    if (hi > n) spans[a].push_back({n, hi, n, held(0, hi - n)});
  }
  return spans;
}

// The lattice boxes to read, each with its shift: every product of spans not copied.
std::vector<std::pair<SiteBox, std::array<int, 3>>> readPieces(const std::array<std::vector<ReadSpan>, 3>& spans) {
  std::vector<std::pair<SiteBox, std::array<int, 3>>> pieces;
  for (const ReadSpan& z : spans[2])
    for (const ReadSpan& y : spans[1])
      for (const ReadSpan& x : spans[0])
        if (!x.copied && !y.copied && !z.copied)
          pieces.push_back({{{x.lo - x.shift, y.lo - y.shift, z.lo - z.shift}, {x.hi - x.shift, y.hi - y.shift, z.hi - z.shift}},
                            {x.shift, y.shift, z.shift}});
  return pieces;
}

LatticeBoxSites boxOf(const LatticeLayout& l, const SiteBox& box, int halo, const std::array<bool, 3>& wrap,
                      std::uintmax_t fileBytes) {
  if (halo < 0) fail(l.path, "a box's halo must be >= 0 sites, not " + std::to_string(halo));
  for (int a = 0; a < 3; ++a) {
    if (box.lo[std::size_t(a)] < 0 || box.hi[std::size_t(a)] > l.dims[std::size_t(a)] ||
        box.lo[std::size_t(a)] >= box.hi[std::size_t(a)])
      fail(l.path, "box " + boxText(box) + " is empty or not inside the lattice (" + std::to_string(l.dims[0]) + " x " +
                       std::to_string(l.dims[1]) + " x " + std::to_string(l.dims[2]) + " sites)");
    if (wrap[std::size_t(a)] && halo > l.dims[std::size_t(a)])
      fail(l.path, "a wrapped halo of " + std::to_string(halo) + " sites is wider than the lattice along " +
                       std::string(1, "xyz"[a]));
  }
  LatticeBoxSites out;
  out.box = box;
  for (std::size_t a = 0; a < 3; ++a) {
    out.read.lo[a] = wrap[a] ? box.lo[a] - halo : std::max(0, box.lo[a] - halo);
    out.read.hi[a] = wrap[a] ? box.hi[a] + halo : std::min(l.dims[a], box.hi[a] + halo);
  }
  limitChildAddressSpace(fileBytes, out.read.sites());
  out.site_fluid.assign(out.read.sites(), 0);

  vdb::io::File file(l.path);
  openFile(file, l.path);
  const vdb::Vec3i dims(l.dims[0], l.dims[1], l.dims[2]);
  const std::array<std::vector<ReadSpan>, 3> spans = readSpans(out.read, l.dims);
  for (const auto& piece : readPieces(spans)) {
    const SiteBox& sites = piece.first;
    const std::array<int, 3>& shift = piece.second;
    const bool home = shift == std::array<int, 3>{0, 0, 0};  // only here are the box's own sites
    auto at = [&](const vdb::Coord& c) {
      return out.index(c.x() + shift[0], c.y() + shift[1], c.z() + shift[2]);
    };
    const auto fluid = readClipped(file, l, kFluidGrid, sites);
    forEachLatticeVoxel(*fluid, dims, l.path, [&](const vdb::Coord& c) {
      if (!sites.contains(c.x(), c.y(), c.z())) return;  // a clipped leaf may keep a voxel on its edge
      out.site_fluid[at(c)] = 1;
      ++out.voxels_read;
      if (home && box.contains(c.x(), c.y(), c.z())) ++out.box_fluid_sites;
    });
    const auto solid = readClipped(file, l, kSolidGrid, sites);
    forEachLatticeVoxel(*solid, dims, l.path, [&](const vdb::Coord& c) {
      if (!sites.contains(c.x(), c.y(), c.z())) return;
      if (out.site_fluid[at(c)])
        fail(l.path, "damaged: site (" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " +
                         std::to_string(c.z()) + ") is both fluid and solid");
      ++out.voxels_read;
      if (home && box.contains(c.x(), c.y(), c.z())) ++out.box_solid_sites;
    });
  }
  // The copied spans, from the sites read: along each axis a copied span's sites are those at
  // (read coordinate - shift) inside the lattice, which no copied span holds.
  bool any_copied = false;
  for (const auto& axis_spans : spans)
    for (const ReadSpan& span : axis_spans) any_copied = any_copied || span.copied;
  for (int k = out.read.lo[2]; any_copied && k < out.read.hi[2]; ++k)
    for (int j = out.read.lo[1]; j < out.read.hi[1]; ++j)
      for (int i = out.read.lo[0]; i < out.read.hi[0]; ++i) {
        std::array<int, 3> from{i, j, k};
        bool copied = false;
        for (std::size_t a = 0; a < 3; ++a)
          for (const ReadSpan& span : spans[a])
            if (span.copied && from[a] >= span.lo && from[a] < span.hi) from[a] -= span.shift, copied = true;
        if (copied) out.site_fluid[out.index(i, j, k)] = out.site_fluid[out.index(from[0], from[1], from[2])];
      }
  file.close();
  return out;
}

}  // namespace

LatticeLayout readLatticeLayout(const std::string& path) {
  initialiseOpenVdb();
  const std::uintmax_t bytes = requireMediumFile(path);
  LatticeLayout l;
  readInChild(
      path, bytes, [&] { l = layoutOf(path); }, [&](ChildWriter& out) { transferLayout(out, l); },
      [&](ParentReader& in) { transferLayout(in, l); });
  return l;
}

LatticeBoxSites readLatticeBox(const LatticeLayout& l, const SiteBox& box, int halo, const std::array<bool, 3>& wrap) {
  initialiseOpenVdb();
  const std::uintmax_t bytes = requireMediumFile(l.path);
  LatticeBoxSites b;
  readInChild(
      l.path, bytes, [&] { b = boxOf(l, box, halo, wrap, bytes); }, [&](ChildWriter& out) { transferBox(out, b); },
      [&](ParentReader& in) { transferBox(in, b); });
  return b;
}

void checkPartitionCounts(const LatticeLayout& l, std::int64_t fluid_sites, std::int64_t solid_sites) {
  if (fluid_sites != l.fluid_site_count || solid_sites != l.solid_site_count)
    fail(l.path, "damaged or truncated: its boxes hold " + std::to_string(fluid_sites) + " fluid and " +
                     std::to_string(solid_sites) + " solid sites, metadata 'fluid_site_count' and 'solid_site_count' say " +
                     std::to_string(l.fluid_site_count) + " and " + std::to_string(l.solid_site_count));
}

}  // namespace poresph
