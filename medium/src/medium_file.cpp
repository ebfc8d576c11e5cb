// medium.vdb reader and writer. The schema is docs/MEDIUM_FORMAT.md; every rule there is checked
// in readMedium() so that the solver can trust what it gets.
#include "poresph/medium_file.hpp"
#include "medium_header.hpp"
#include "poresph/output_file.hpp"
#include "poresph/pair_aperture.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/points/PointAttribute.h>
#include <openvdb/points/PointConversion.h>
#include <openvdb/points/PointCount.h>

#include <tbb/task_arena.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <new>
#include <optional>

namespace poresph {

void detail::initialiseOpenVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

namespace {
using namespace detail;

namespace vdb = openvdb;
namespace vp = openvdb::points;




// Lattice site (i, j, k) sits at the centre of voxel (i, j, k): index space is the lattice.
vdb::math::Transform::Ptr latticeTransform(double dx, const Vec3& origin) {
  auto t = vdb::math::Transform::createLinearTransform(dx);
  t->postTranslate(vdb::Vec3d(origin[0] + 0.5 * dx, origin[1] + 0.5 * dx, origin[2] + 0.5 * dx));
  return t;
}

std::string apertureName(std::size_t slot) { return "aperture_" + std::to_string(slot); }

bool allEqual(const std::vector<double>& v, double value) {
  for (double x : v)
    if (x != value) return false;
  return true;
}

vdb::BoolGrid::Ptr solidGrid(const SolidMask& mask, const vdb::math::Transform::Ptr& transform) {
  auto grid = vdb::BoolGrid::create(false);
  grid->setName(kSolidGrid);
  grid->setTransform(transform);
  auto acc = grid->getAccessor();
  for (int k = 0; k < mask.dims[2]; ++k)
    for (int j = 0; j < mask.dims[1]; ++j)
      for (int i = 0; i < mask.dims[0]; ++i)
        if (mask.solid[mask.index(i, j, k)]) acc.setValueOn(vdb::Coord(i, j, k), true);
  return grid;
}

template <typename T>
void addAttribute(vp::PointDataGrid& grid, const vdb::tools::PointIndexGrid& index, const char* name,
                  const std::vector<T>& values) {
  vp::appendAttribute<T>(grid.tree(), name);
  vp::populateAttribute(grid.tree(), index.tree(), name, vp::PointAttributeVector<T>(values));
}

vp::PointDataGrid::Ptr particleGrid(const ParticleSet& set, const vdb::math::Transform::Ptr& transform) {
  std::vector<vdb::Vec3R> positions;
  positions.reserve(set.size());
  for (const Vec3& p : set.position) positions.emplace_back(p[0], p[1], p[2]);
  const vp::PointAttributeVector<vdb::Vec3R> wrapper(positions);
  auto index = vdb::tools::createPointIndexGrid<vdb::tools::PointIndexGrid>(wrapper, *transform);
  auto grid = vp::createPointDataGrid<vp::NullCodec, vp::PointDataGrid>(*index, wrapper, *transform);
  grid->setName(kParticleGrid);

  std::vector<std::int32_t> kind(set.kind.size());
  for (std::size_t i = 0; i < kind.size(); ++i) kind[i] = static_cast<std::int32_t>(set.kind[i]);
  addAttribute(*grid, *index, "kind", kind);
  // D and V are written only where they vary from their defaults (1 and dx^dim), as the schema says.
  if (!allEqual(set.diffusivity, 1.0))
    addAttribute(*grid, *index, "D", std::vector<float>(set.diffusivity.begin(), set.diffusivity.end()));
  if (!allEqual(set.volume, std::pow(set.dx, set.dim)))
    addAttribute(*grid, *index, "V", std::vector<float>(set.volume.begin(), set.volume.end()));
  // Sub-voxel pair apertures, one attribute per forward stencil offset, only when the set has them.
  const std::size_t slots = std::size_t(apertureSlots(set.dim));
  if (!set.aperture.empty())
    for (std::size_t s = 0; s < slots; ++s) {
      std::vector<float> values(set.size());
      for (std::size_t i = 0; i < set.size(); ++i) values[i] = set.aperture[i * slots + s];
      addAttribute(*grid, *index, apertureName(s).c_str(), values);
    }
  return grid;
}

// Site index of a coordinate along one axis when it lies within 1e-6 dx of a site centre.
std::optional<long> siteIndex(double x, double lo, double dx) {
  const double u = (x - lo) / dx - 0.5;
  const double i = std::round(u);
  if (!(std::abs(u - i) <= 1e-6) || !(std::abs(i) < 1e15)) return std::nullopt;
  return long(i);
}

// The `fluid` grid of a lattice medium, or null when the particle set is not one: every particle
// within 1e-6 dx of a site centre, V = dx^dim within 1e-12, D = 1, no pair apertures, fluid particles inside the lattice, and
// the boundary particles exactly kImpliedLayers full layers beyond each end face.
vdb::BoolGrid::Ptr impliedFluidGrid(const Medium& m, const vdb::math::Transform::Ptr& transform) {
  const ParticleSet& p = m.particles;
  if (!p.aperture.empty() || !allEqual(p.diffusivity, 1.0)) return nullptr;
  const double volume = std::pow(p.dx, p.dim);  // dx * dx * dx may differ in the last bit
  for (double v : p.volume)
    if (!(std::abs(v - volume) <= 1e-12 * volume)) return nullptr;
  const std::array<int, 3>& dims = m.solid.dims;
  auto all = vdb::BoolGrid::create(false);  // every particle's site, to find two on one site
  auto fluid = vdb::BoolGrid::create(false);
  fluid->setName(kFluidGrid);
  fluid->setTransform(transform);
  auto allAcc = all->getAccessor();
  auto fluidAcc = fluid->getAccessor();
  std::size_t boundary = 0;
  for (std::size_t n = 0; n < p.size(); ++n) {
    int c[3] = {0, 0, 0};
    for (int a = 0; a < p.dim; ++a) {
      const std::optional<long> i = siteIndex(p.position[n][std::size_t(a)], p.lo[std::size_t(a)], p.dx);
      long from = 0, to = dims[std::size_t(a)] - 1;
      if (a == p.axis && p.kind[n] == Kind::Inlet) from = -kImpliedLayers, to = -1;
      if (a == p.axis && p.kind[n] == Kind::Outlet) from = to + 1, to += kImpliedLayers;
      if (!i || *i < from || *i > to) return nullptr;
      c[a] = int(*i);
    }
    if (p.dim == 2 && p.position[n][2] != 0.0) return nullptr;
    const vdb::Coord xyz(c[0], c[1], c[2]);
    if (allAcc.isValueOn(xyz)) return nullptr;  // two particles on one site: only a point list says that
    allAcc.setValueOn(xyz, true);
    if (p.kind[n] == Kind::Fluid)
      fluidAcc.setValueOn(xyz, true);
    else
      ++boundary;
  }
  const std::size_t cross = m.solid.sites() / std::size_t(dims[std::size_t(p.axis)]);
  return boundary == 2 * std::size_t(kImpliedLayers) * cross ? fluid : nullptr;
}

// The active voxel counts of the grids go into the metadata: OpenVDB reads a truncated BoolGrid
// without an error (the missing bytes become whatever the stream left), so the reader compares.
vdb::MetaMap fileMetadata(const Medium& m, const vdb::GridPtrVec& grids) {
  const ParticleSet& p = m.particles;
  const MediumInfo& info = m.info;
  vdb::MetaMap meta;
  for (const auto& g : grids)
    if (g->isType<vdb::BoolGrid>()) meta.insertMeta(g->getName() + "_site_count", vdb::Int64Metadata(std::int64_t(g->activeVoxelCount())));
  meta.insertMeta("poresph_schema_version", vdb::Int32Metadata(kMediumSchemaVersion));
  meta.insertMeta("dimension", vdb::Int32Metadata(p.dim));
  meta.insertMeta("gradient_axis", vdb::Int32Metadata(p.axis));
  meta.insertMeta("dx", vdb::DoubleMetadata(p.dx));
  meta.insertMeta("column_length", vdb::DoubleMetadata(p.length()));
  meta.insertMeta("column_lo", vdb::Vec3DMetadata(vdb::Vec3d(p.lo[0], p.lo[1], p.lo[2])));
  meta.insertMeta("column_hi", vdb::Vec3DMetadata(vdb::Vec3d(p.hi[0], p.hi[1], p.hi[2])));
  meta.insertMeta("periodic_axes", vdb::Vec3IMetadata(vdb::Vec3i(p.periodic[0], p.periodic[1], p.periodic[2])));
  meta.insertMeta("lattice_dims", vdb::Vec3IMetadata(vdb::Vec3i(m.solid.dims[0], m.solid.dims[1], m.solid.dims[2])));
  meta.insertMeta("porosity", vdb::DoubleMetadata(info.porosity));
  meta.insertMeta("porosity_open", vdb::DoubleMetadata(info.porosity_open));
  meta.insertMeta("closed_pore_fraction", vdb::DoubleMetadata(info.closed_pore_fraction));
  meta.insertMeta("closed_pore_count", vdb::Int64Metadata(info.closed_pore_count));
  meta.insertMeta("flood_filled", vdb::BoolMetadata(info.flood_filled));
  meta.insertMeta("generator", vdb::StringMetadata(info.generator));
  meta.insertMeta("generator_version", vdb::StringMetadata(info.generator_version));
  meta.insertMeta("generator_params", vdb::StringMetadata(info.generator_params));
  // A string keeps the full unsigned 64-bit range, which Int64Metadata would not.
  meta.insertMeta("seed", vdb::StringMetadata(std::to_string(info.seed)));
  return meta;
}


void checkParticleSet(const ParticleSet& p, const std::string& path) {
  if (p.dim != 2 && p.dim != 3) fail(path, "dimension = " + std::to_string(p.dim) + ", expected 2 or 3");
  if (p.axis < 0 || p.axis >= p.dim) fail(path, "gradient_axis = " + std::to_string(p.axis) + " is not an axis of a " + std::to_string(p.dim) + "-D medium");
  if (!(p.dx > 0) || !std::isfinite(p.dx)) fail(path, "dx must be a positive length, got " + std::to_string(p.dx));
  for (int a = 0; a < p.dim; ++a)
    if (!(p.hi[a] > p.lo[a])) fail(path, "column box is empty along axis " + std::to_string(a));
  if (p.dim == 2 && p.periodic[2]) fail(path, "periodic_axes: a 2-D medium cannot be periodic along z");
  if (!p.aperture.empty() && p.aperture.size() != p.size() * std::size_t(apertureSlots(p.dim)))
    fail(path, "pair apertures: " + std::to_string(p.aperture.size()) + " values for " + std::to_string(p.size()) +
                   " particles, expected " + std::to_string(apertureSlots(p.dim)) + " each");
  for (float c : p.aperture)
    if (!(c >= 0.0f && c <= 1.0f)) fail(path, "pair aperture " + std::to_string(c) + " is outside [0, 1]");
}

/// periodic_axes of a schema-2 file: a vec3i of 0/1 flags for x, y, z.
std::array<bool, 3> readPeriodic(const vdb::MetaMap& meta, const std::string& path) {
  const vdb::Vec3i v = requireMeta<vdb::Vec3IMetadata>(meta, path, "periodic_axes");
  std::array<bool, 3> out{};
  for (int a = 0; a < 3; ++a) {
    if (v[a] != 0 && v[a] != 1)
      fail(path, "periodic_axes = (" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) +
                     "): each entry must be 0 or 1");
    out[a] = v[a] == 1;
  }
  return out;
}

void checkMask(const SolidMask& mask, const std::string& path) {
  for (int a = 0; a < 3; ++a)
    if (mask.dims[a] < 1) fail(path, "lattice_dims must be positive");
  if (mask.solid.size() != mask.sites()) fail(path, "solid mask size does not match lattice_dims");
}

// The lattice spans the column box (within the half site that rounding allows), so the mask's size
// rests on three metadata that must agree, not on one damageable field.
void checkLatticeDims(const vdb::Vec3i& dims, const ParticleSet& p, const std::string& path) {
  for (int a = 0; a < 3; ++a) {
    if (dims[a] < 1) fail(path, "lattice_dims must be positive");
    const double extent = a < p.dim ? (p.hi[a] - p.lo[a]) / p.dx : 1.0;
    if (!(std::abs(dims[a] - extent) <= 1.0))
      fail(path, "lattice_dims[" + std::to_string(a) + "] = " + std::to_string(dims[a]) + " disagrees with the column box (" +
                     std::to_string(extent) + " sites of dx)");
  }
}


SolidMask readSolid(const vdb::BoolGrid& grid, const vdb::Vec3i& dims, const ParticleSet& p, const std::string& path) {
  SolidMask mask;
  mask.dims = {dims[0], dims[1], dims[2]};
  mask.dx = p.dx;
  mask.origin = p.lo;
  mask.solid.assign(mask.sites(), 0);
  forEachLatticeVoxel(grid, dims, path, [&](const vdb::Coord& c) { mask.solid[mask.index(c.x(), c.y(), c.z())] = 1; });
  return mask;
}

// The particles a `fluid` grid implies, in the order a point list of the same sites has (by leaf,
// then by voxel), so the solver gets the same set whichever way a lattice medium was stored.
void readFluid(const vdb::BoolGrid& fluid, const vdb::Vec3i& dims, ParticleSet& p, const std::string& path) {
  forEachLatticeVoxel(fluid, dims, path, [](const vdb::Coord&) {});
  vdb::BoolTree sites(fluid.tree());
  auto acc = vdb::tree::ValueAccessor<vdb::BoolTree>(sites);
  const int n = dims[p.axis], u = (p.axis + 1) % 3, v = (p.axis + 2) % 3;  // the lateral axes
  for (int i = 0; i < dims[u]; ++i)
    for (int j = 0; j < dims[v]; ++j)
      for (int l = 1; l <= kImpliedLayers; ++l) {
        vdb::Coord in, out;
        in[u] = out[u] = i;
        in[v] = out[v] = j;
        in[p.axis] = -l;
        out[p.axis] = n - 1 + l;
        acc.setValueOn(in, true);
        acc.setValueOn(out, true);
      }
  p.reserve(sites.activeVoxelCount());
  const double volume = std::pow(p.dx, p.dim);
  for (auto leaf = sites.cbeginLeaf(); leaf; ++leaf)
    for (auto it = leaf->cbeginValueOn(); it; ++it) {
      const vdb::Coord s = it.getCoord();
      const Kind kind = s[p.axis] < 0 ? Kind::Inlet : s[p.axis] >= n ? Kind::Outlet : Kind::Fluid;
      Vec3 x{};
      for (int a = 0; a < p.dim; ++a) x[std::size_t(a)] = p.lo[std::size_t(a)] + (s[a] + 0.5) * p.dx;
      p.add(x, volume, 1.0, kind);
    }
}

void requireAttributeType(const vp::AttributeSet::Descriptor& d, const std::string& path, const char* name,
                          const std::string& expected, bool required) {
  const std::size_t pos = d.find(name);
  if (pos == vp::AttributeSet::INVALID_POS) {
    if (required) fail(path, std::string("particle attribute '") + name + "' is missing");
    return;
  }
  const std::string type = d.valueType(pos);
  if (type != expected)
    fail(path, std::string("particle attribute '") + name + "' has type " + type + ", expected " + expected);
}

void readParticles(const vp::PointDataGrid& grid, ParticleSet& p, const std::string& path) {
  const auto leaf0 = grid.tree().cbeginLeaf();
  // Counted without threads: the reader runs in a forked child (readMedium), where no TBB workers exist.
  const vdb::Index64 count = leaf0 ? vp::pointCount(grid.tree(), vp::NullFilter(), false, false) : 0;
  if (count == 0) fail(path, "grid 'particles' holds no particles");
  const auto& desc = leaf0->attributeSet().descriptor();
  requireAttributeType(desc, path, "kind", "int32", true);
  requireAttributeType(desc, path, "D", "float", false);
  requireAttributeType(desc, path, "V", "float", false);
  const bool hasD = desc.find("D") != vp::AttributeSet::INVALID_POS;
  const bool hasV = desc.find("V") != vp::AttributeSet::INVALID_POS;
  const std::size_t slots = std::size_t(apertureSlots(p.dim));
  const bool hasAperture = desc.find(apertureName(0)) != vp::AttributeSet::INVALID_POS;
  for (std::size_t s = 0; s < slots; ++s)
    requireAttributeType(desc, path, apertureName(s).c_str(), "float", hasAperture);
  const double defaultVolume = std::pow(p.dx, p.dim);

  p.reserve(count);
  const auto& xform = grid.transform();
  for (auto leaf = grid.tree().cbeginLeaf(); leaf; ++leaf) {
    vp::AttributeHandle<vdb::Vec3f> pos(leaf->constAttributeArray("P"));
    vp::AttributeHandle<std::int32_t> kind(leaf->constAttributeArray("kind"));
    std::unique_ptr<vp::AttributeHandle<float>> diff, vol;
    if (hasD) diff = std::make_unique<vp::AttributeHandle<float>>(leaf->constAttributeArray("D"));
    if (hasV) vol = std::make_unique<vp::AttributeHandle<float>>(leaf->constAttributeArray("V"));
    std::vector<std::unique_ptr<vp::AttributeHandle<float>>> aperture;
    if (hasAperture)
      for (std::size_t s = 0; s < slots; ++s)
        aperture.push_back(std::make_unique<vp::AttributeHandle<float>>(leaf->constAttributeArray(apertureName(s))));
    for (auto idx = leaf->beginIndexOn(); idx; ++idx) {
      const vdb::Vec3d w = xform.indexToWorld(idx.getCoord().asVec3d() + vdb::Vec3d(pos.get(*idx)));
      const std::int32_t k = kind.get(*idx);
      if (k < 0 || k > 2) fail(path, "particle kind " + std::to_string(k) + " is not 0 (fluid), 1 (inlet) or 2 (outlet)");
      const double d = diff ? diff->get(*idx) : 1.0;
      if (!std::isfinite(d) || d <= 0) fail(path, "particle diffusivity D = " + std::to_string(d) + " must be finite and > 0");
      const double v = vol ? vol->get(*idx) : defaultVolume;
      if (!std::isfinite(v) || v <= 0) fail(path, "particle volume V = " + std::to_string(v) + " must be positive");
      p.add({w.x(), w.y(), p.dim == 2 ? 0.0 : w.z()}, v, d, static_cast<Kind>(k));
      for (const auto& a : aperture) {
        const float c = a->get(*idx);
        if (!(c >= 0.0f && c <= 1.0f)) fail(path, "pair aperture " + std::to_string(c) + " is outside [0, 1]");
        p.aperture.push_back(c);
      }
    }
  }
}

}  // namespace

MediumHeader detail::readHeader(vdb::io::File& file, const std::string& path) {
  const vdb::MetaMap::Ptr meta = file.getMetadata();
  if (!meta->getMetadata<vdb::Int32Metadata>("poresph_schema_version"))
    fail(path, "not a poresph medium (metadata 'poresph_schema_version' is missing)");

  MediumHeader h;
  h.meta = meta;
  Medium& m = h.medium;
  m.info.schema_version = requireMeta<vdb::Int32Metadata>(*meta, path, "poresph_schema_version");
  if (m.info.schema_version < 1 || m.info.schema_version > kMediumSchemaVersion)
    fail(path, "schema version " + std::to_string(m.info.schema_version) + " is not supported (this build reads versions 1 to " +
                   std::to_string(kMediumSchemaVersion) + ")");
  ParticleSet& p = m.particles;
  if (m.info.schema_version == 1) {
    if ((*meta)["periodic_axes"]) fail(path, "metadata 'periodic_axes' is not part of schema version 1");
  } else {
    p.periodic = readPeriodic(*meta, path);
  }
  p.dim = requireMeta<vdb::Int32Metadata>(*meta, path, "dimension");
  p.axis = requireMeta<vdb::Int32Metadata>(*meta, path, "gradient_axis");
  p.dx = requireMeta<vdb::DoubleMetadata>(*meta, path, "dx");
  const vdb::Vec3d lo = requireMeta<vdb::Vec3DMetadata>(*meta, path, "column_lo");
  const vdb::Vec3d hi = requireMeta<vdb::Vec3DMetadata>(*meta, path, "column_hi");
  p.lo = {lo[0], lo[1], lo[2]};
  p.hi = {hi[0], hi[1], hi[2]};
  checkParticleSet(p, path);
  const double length = requireMeta<vdb::DoubleMetadata>(*meta, path, "column_length");
  if (std::abs(length - p.length()) > 1e-9 * length) fail(path, "column_length disagrees with column_lo/column_hi");

  MediumInfo& info = m.info;
  info.porosity = requireMeta<vdb::DoubleMetadata>(*meta, path, "porosity");
  info.porosity_open = requireMeta<vdb::DoubleMetadata>(*meta, path, "porosity_open");
  info.closed_pore_fraction = requireMeta<vdb::DoubleMetadata>(*meta, path, "closed_pore_fraction");
  info.closed_pore_count = requireMeta<vdb::Int64Metadata>(*meta, path, "closed_pore_count");
  info.flood_filled = requireMeta<vdb::BoolMetadata>(*meta, path, "flood_filled");
  info.generator = requireMeta<vdb::StringMetadata>(*meta, path, "generator");
  info.generator_version = requireMeta<vdb::StringMetadata>(*meta, path, "generator_version");
  info.generator_params = requireMeta<vdb::StringMetadata>(*meta, path, "generator_params");
  const std::string seed = requireMeta<vdb::StringMetadata>(*meta, path, "seed");
  try {
    info.seed = std::stoull(seed);
  } catch (const std::exception&) {
    fail(path, "metadata 'seed' = '" + seed + "' is not an unsigned integer");
  }
  if (!(info.porosity >= 0 && info.porosity <= 1)) fail(path, "porosity must be in [0, 1]");

  h.dims = requireMeta<vdb::Vec3IMetadata>(*meta, path, "lattice_dims");
  checkLatticeDims(h.dims, p, path);
  return h;
}

void writeMedium(const std::string& path, const Medium& m) {
  initialiseOpenVdb();
  checkParticleSet(m.particles, path);
  checkMask(m.solid, path);
  if (m.particles.size() == 0) fail(path, "refusing to write a medium with no particles");

  const auto transform = latticeTransform(m.particles.dx, m.particles.lo);
  vdb::GridBase::Ptr fluid = impliedFluidGrid(m, transform);
  vdb::GridPtrVec grids{solidGrid(m.solid, transform), fluid ? fluid : particleGrid(m.particles, transform)};

  namespace fs = std::filesystem;
  const OutputTarget out = resolveOutput(path);
  if (!out.via_temp) {  // /dev/null or a FIFO: written through, as there is no file to read back
    try {
      vdb::io::File(out.path).write(grids, fileMetadata(m, grids));
    } catch (const std::exception& e) {
      fail(path, std::string("cannot write: ") + e.what());
    }
    return;
  }
  const fs::path target(out.path);
  const fs::path temp = target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  TempFileGuard guard(temp.string());
  try {
    vdb::io::File file(temp.string());
    file.write(grids, fileMetadata(m, grids));
    file.close();
  } catch (const std::exception& e) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    fail(path, std::string("cannot write: ") + e.what());
  }
  // OpenVDB's writer does not report a failed write (a full disk leaves a truncated file without
  // an error), so the file is flushed to disk and read back before it replaces the target.
  std::string problem;
  const int fd = ::open(temp.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) problem = std::string("cannot flush it to disk: ") + std::strerror(errno);
  if (fd >= 0) ::close(fd);
  if (problem.empty()) {
    try {
      vdb::io::File check(temp.string());
      check.open();
      for (const auto& g : grids)
        if (check.readGrid(g->getName())->activeVoxelCount() != g->activeVoxelCount())
          throw std::runtime_error("grid " + g->getName() + " reads back with other voxels");
      check.close();
    } catch (const std::exception&) {
      problem = "the written file reads back incomplete (is the disk full?)";
    }
  }
  if (!problem.empty()) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    fail(path, "cannot write: " + problem);
  }
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    fail(path, "cannot write: " + ec.message());
  }
}

namespace {

// --- Reading in a child process -------------------------------------------------------------------
// OpenVDB's library is built with assert() enabled and trusts the lengths and counts in the file, so
// some damaged files abort the process, loop for ever or allocate gigabytes before any exception is
// thrown. readMedium therefore parses in a forked child with bounded memory and CPU time, and the
// child sends the validated Medium back through a pipe. A child that dies names the damage instead
// of taking the caller down.

// Memory the child may add to what it inherited: headroom for OpenVDB's own tables and a few
// times the file itself before the lattice size is known, then what the lattice can need.
constexpr std::size_t kChildBaseBytes = std::size_t(1) << 30;
constexpr std::size_t kBytesPerSite = 256;  // mask + decoded grids + Medium, with margin

std::size_t currentAddressSpace() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  statm >> pages;
  return pages * std::size_t(::sysconf(_SC_PAGESIZE));
}

// Soft limit only, so that it can be raised again once the metadata says how big the lattice is.
void limitAddressSpace(std::size_t extra) {
  rlimit r{};
  ::getrlimit(RLIMIT_AS, &r);
  const std::size_t want = currentAddressSpace() + extra;
  r.rlim_cur = r.rlim_max == RLIM_INFINITY ? rlim_t(want) : std::min(rlim_t(want), r.rlim_max);
  ::setrlimit(RLIMIT_AS, &r);
}

// CPU seconds for a file of `bytes`: far beyond a healthy read (hundreds of MB/s), short enough that
// a damaged count looping for ever is stopped in seconds.
rlim_t cpuSecondsFor(std::uintmax_t bytes) { return rlim_t(3 + bytes / (2u << 20)); }

// Field by field, in one order for both sides; a field added to Medium must be added here.
template <typename Io, typename M>
void transfer(Io& io, M& m) {
  transferInfo(io, m.info);
  auto& p = m.particles;
  transferFrame(io, p);
  io.vec(p.position), io.vec(p.volume), io.vec(p.diffusivity), io.vec(p.kind), io.vec(p.aperture);
  auto& s = m.solid;
  io.pod(s.dims), io.pod(s.dx), io.pod(s.origin), io.vec(s.solid);
}

[[noreturn]] void childMain(const std::string& path, std::uintmax_t fileBytes, int fd, const std::function<void()>& read,
                            const std::function<void(ChildWriter&)>& send) {
  // What OpenVDB prints on its way down (an assertion text) would break the caller's one-line
  // message; the child's answer goes through the pipe only.
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDOUT_FILENO), ::dup2(null, STDERR_FILENO);
  const rlimit noCore{0, 0};
  ::setrlimit(RLIMIT_CORE, &noCore);
  const rlim_t cpu = cpuSecondsFor(fileBytes);
  const rlimit cpuLimit{cpu, cpu + 1};
  ::setrlimit(RLIMIT_CPU, &cpuLimit);
  limitAddressSpace(kChildBaseBytes + 4 * std::size_t(fileBytes));
  // The parent's TBB workers do not exist in the child, but TBB's state says they do: an OpenVDB
  // parallel_for in the default arena would wait for them for ever (seen once in about 20 reads
  // when the parent had used TBB). An arena of one slot runs every task on this thread.
  ChildWriter out{fd};
  std::string error;
  try {
    tbb::task_arena alone(1, 1);
    alone.execute([&] { read(); });
    out.pod('M');
    send(out);
    ::_exit(0);
  } catch (const MediumError& e) {
    error = e.what();
  } catch (const std::bad_alloc&) {
    error = path + ": damaged: a length or count in it claims more memory than a file of " + std::to_string(fileBytes) +
            " bytes can hold";
  } catch (const std::exception& e) {  // OpenVDB's own: its text may hold whatever the file held
    error = path + ": damaged: " + printable(e.what(), kMaxWhat);
  }
  out.pod('E');
  out.str(printable(error, kMaxWhat + 4096 + 2));
  ::_exit(0);
}

std::string signalName(int sig) {
  switch (sig) {
    case SIGABRT: return "an OpenVDB assertion aborted the read";
    case SIGSEGV: case SIGBUS: return "the OpenVDB reader crashed on it (signal " + std::to_string(sig) + ")";
    case SIGXCPU: case SIGKILL: return "reading it did not finish in the CPU time its size allows (a count out of range?)";
    default: return "the reader process died of signal " + std::to_string(sig);
  }
}

}  // namespace

void detail::readInChild(const std::string& path, std::uintmax_t fileBytes, const std::function<void()>& read,
                         const std::function<void(ChildWriter&)>& send, const std::function<void(ParentReader&)>& receive) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) fail(path, std::string("cannot start the reader: ") + std::strerror(errno));
  std::fflush(nullptr);  // what the parent buffered must not be written twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]), ::close(fds[1]);
    fail(path, std::string("cannot start the reader: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    childMain(path, fileBytes, fds[1], read, send);
  }
  ::close(fds[1]);
  struct Reap {  // the child is reaped on every path out, and killed if it is still running
    pid_t pid;
    int fd;
    int status = 0;
    bool done = false;
    int wait() {
      if (!done) {
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
        done = true;
      }
      return status;
    }
    ~Reap() {
      ::close(fd);
      if (!done) {
        ::kill(pid, SIGKILL);
        wait();
      }
    }
  } reap{pid, fds[0]};

  // The CPU limit stops a busy child; a wall-clock limit also stops one that blocks.
  const int wallMs = int(std::min<rlim_t>(4 * cpuSecondsFor(fileBytes) + 10, 3600) * 1000);
  pollfd pfd{fds[0], POLLIN, 0};
  int ready;
  while ((ready = ::poll(&pfd, 1, wallMs)) < 0 && errno == EINTR) {}
  if (ready == 0) fail(path, "damaged: reading it did not finish within " + std::to_string(wallMs / 1000) + " s");

  ParentReader in(fds[0], path);
  char tag = 0;
  if (in.bytes(&tag, 1) && tag == 'M') {
    receive(in);
    reap.wait();
    return;
  }
  if (tag == 'E') {
    std::string error;
    in.str(error);
    throw MediumError(error);
  }
  const int status = reap.wait();
  if (WIFSIGNALED(status)) fail(path, "damaged: " + signalName(WTERMSIG(status)));
  fail(path, "the reader process ended without an answer (exit " + std::to_string(WEXITSTATUS(status)) + ")");
}

void detail::limitChildAddressSpace(std::uintmax_t fileBytes, std::size_t sites) {
  limitAddressSpace(kChildBaseBytes + 4 * std::size_t(fileBytes) + kBytesPerSite * sites);
}

std::uintmax_t detail::requireMediumFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) fail(path, "no such file");
  if (fs::is_directory(st)) fail(path, "is a directory, not a medium file");
  if (!fs::is_regular_file(st)) fail(path, "is not a regular file (a FIFO, socket or device), not a medium file");
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec) fail(path, "cannot read: " + ec.message());
  return bytes;
}

namespace {

Medium readValidated(const std::string& path, std::uintmax_t fileBytes, bool inChild) {
  vdb::io::File file(path);
  try {
    file.open(false);
  } catch (const std::exception& e) {
    fail(path, std::string("not a readable OpenVDB file (") + e.what() + ")");
  }
  MediumHeader header = readHeader(file, path);
  Medium m = std::move(header.medium);
  ParticleSet& p = m.particles;
  const vdb::Vec3i dims = header.dims;
  const vdb::MetaMap::Ptr meta = header.meta;
  if (inChild) limitChildAddressSpace(fileBytes, std::size_t(dims[0]) * dims[1] * dims[2]);

  if (!file.hasGrid(kSolidGrid)) fail(path, "grid 'solid' is missing");
  const bool points = file.hasGrid(kParticleGrid), lattice = file.hasGrid(kFluidGrid);
  if (lattice && m.info.schema_version < 3)
    fail(path, "grid 'fluid' is not part of schema version " + std::to_string(m.info.schema_version));
  if (points && lattice) fail(path, "has both grid 'particles' and grid 'fluid'; a medium stores its particles one way");
  if (!points && !lattice) fail(path, "grid 'particles' (or 'fluid') is missing");
  // What the writer counted in each mask grid (schema 3): a truncated or damaged grid reads back
  // with another count rather than an error.
  auto expectSites = [&](const vdb::BoolGrid& grid) {
    if (m.info.schema_version < 3) return;
    const std::string key = grid.getName() + "_site_count";
    const std::int64_t want = requireMeta<vdb::Int64Metadata>(*meta, path, key);
    if (std::int64_t(grid.activeVoxelCount()) != want)
      fail(path, "damaged or truncated: grid '" + grid.getName() + "' holds " + std::to_string(grid.activeVoxelCount()) +
                     " sites, metadata '" + key + "' says " + std::to_string(want));
  };
  const auto solid = vdb::gridPtrCast<vdb::BoolGrid>(file.readGrid(kSolidGrid));
  if (!solid) fail(path, "grid 'solid' is not a BoolGrid");
  if (std::abs(solid->voxelSize()[0] - p.dx) > 1e-9 * p.dx) fail(path, "grid 'solid' voxel size disagrees with dx");
  m.solid = readSolid(*solid, dims, p, path);
  expectSites(*solid);
  if (lattice) {
    const auto fluid = vdb::gridPtrCast<vdb::BoolGrid>(file.readGrid(kFluidGrid));
    if (!fluid) fail(path, "grid 'fluid' is not a BoolGrid");
    if (std::abs(fluid->voxelSize()[0] - p.dx) > 1e-9 * p.dx) fail(path, "grid 'fluid' voxel size disagrees with dx");
    readFluid(*fluid, dims, p, path);
    expectSites(*fluid);
  } else {
    const auto particles = vdb::gridPtrCast<vp::PointDataGrid>(file.readGrid(kParticleGrid));
    if (!particles) fail(path, "grid 'particles' is not a PointDataGrid");
    readParticles(*particles, p, path);
  }
  file.close();
  return m;
}

}  // namespace

Medium readMedium(const std::string& path) {
  initialiseOpenVdb();
  const std::uintmax_t bytes = requireMediumFile(path);
  Medium m;
  readInChild(
      path, bytes, [&] { m = readValidated(path, bytes, true); }, [&](ChildWriter& out) { transfer(out, m); },
      [&](ParentReader& in) { transfer(in, m); });
  return m;
}

}  // namespace poresph
