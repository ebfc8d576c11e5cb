// The medium.vdb contract: what writeMedium writes, readMedium gives back; what breaks the schema,
// readMedium refuses with one line naming the file.
#include "poresph/medium_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <openvdb/openvdb.h>
#include <openvdb/points/PointAttribute.h>
#include <openvdb/points/PointDataGrid.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <tuple>

namespace fs = std::filesystem;
using namespace poresph;

namespace {

std::string tmpPath(const std::string& name) { return std::string(PORESPH_TEST_TMPDIR) + "/" + name; }

// A 4x3x5 column with one solid site, its fluid particles and three boundary layers at each end.
Medium smallMedium(bool varyD) {
  Medium m;
  ParticleSet& p = m.particles;
  p.dim = 3;
  p.axis = 2;
  p.dx = 2e-4;
  p.lo = {0, 0, 0};
  p.hi = {4 * p.dx, 3 * p.dx, 5 * p.dx};
  m.solid.dims = {4, 3, 5};
  m.solid.dx = p.dx;
  m.solid.solid.assign(m.solid.sites(), 0);
  m.solid.solid[m.solid.index(1, 1, 2)] = 1;
  const double v = p.dx * p.dx * p.dx;
  for (int k = -3; k < 8; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        if (k >= 0 && k < 5 && m.solid.solid[m.solid.index(i, j, k)]) continue;
        const Kind kind = k < 0 ? Kind::Inlet : k >= 5 ? Kind::Outlet : Kind::Fluid;
        const double d = varyD && kind == Kind::Fluid && k < 2 ? 0.25 : 1.0;
        p.add({(i + 0.5) * p.dx, (j + 0.5) * p.dx, (k + 0.5) * p.dx}, v, d, kind);
      }
  m.info.porosity = 59.0 / 60.0;
  m.info.porosity_open = 59.0 / 60.0;
  m.info.flood_filled = true;
  m.info.generator = "test";
  m.info.generator_version = "0";
  m.info.generator_params = R"({"a":1})";
  m.info.seed = 18446744073709551615ull;
  return m;
}

using Row = std::tuple<Vec3, double, double, int>;
std::vector<Row> sortedRows(const ParticleSet& p) {
  std::vector<Row> rows;
  for (std::size_t i = 0; i < p.size(); ++i)
    rows.emplace_back(p.position[i], p.volume[i], p.diffusivity[i], static_cast<int>(p.kind[i]));
  std::sort(rows.begin(), rows.end());
  return rows;
}

void expectSameParticles(const ParticleSet& a, const ParticleSet& b) {
  ASSERT_EQ(a.size(), b.size());
  const auto ra = sortedRows(a), rb = sortedRows(b);
  for (std::size_t i = 0; i < ra.size(); ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(std::get<0>(ra[i])[c], std::get<0>(rb[i])[c], 1e-12);
    EXPECT_NEAR(std::get<1>(ra[i]), std::get<1>(rb[i]), 1e-7 * std::get<1>(ra[i]));
    EXPECT_FLOAT_EQ(std::get<2>(ra[i]), std::get<2>(rb[i]));
    EXPECT_EQ(std::get<3>(ra[i]), std::get<3>(rb[i]));
  }
}

// Rewrites the file of `medium` (smallMedium by default) through a caller's edit of its metadata
// and grids, bypassing writeMedium's checks.
template <typename Edit>
std::string tampered(const std::string& name, Edit edit, const Medium& medium = smallMedium(false)) {
  const std::string good = tmpPath("good_" + name + ".vdb");
  writeMedium(good, medium);
  openvdb::io::File in(good);
  in.open();
  openvdb::GridPtrVec grids = *in.getGrids();
  openvdb::MetaMap meta = *in.getMetadata();
  in.close();
  edit(grids, meta);
  const std::string bad = tmpPath(name + ".vdb");
  openvdb::io::File out(bad);
  out.write(grids, meta);
  out.close();
  return bad;
}

// smallMedium with one particle a hundredth of a site off its centre: stored as a point list.
Medium pointListMedium() {
  Medium m = smallMedium(false);
  m.particles.position[0][0] += 0.01 * m.particles.dx;
  return m;
}

std::vector<std::string> gridNames(const std::string& path) {
  openvdb::io::File f(path);
  f.open();
  std::vector<std::string> names;
  for (auto it = f.beginName(); it != f.endName(); ++it) names.push_back(*it);
  f.close();
  std::sort(names.begin(), names.end());
  return names;
}

void dropGrid(openvdb::GridPtrVec& grids, const std::string& name) {
  grids.erase(std::remove_if(grids.begin(), grids.end(), [&](const auto& g) { return g->getName() == name; }), grids.end());
}

void expectRefused(const std::string& path, const std::string& needle) {
  try {
    readMedium(path);
    FAIL() << "accepted " << path;
  } catch (const MediumError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

}  // namespace

TEST(MediumFile, RoundTripKeepsEverything) {
  for (bool varyD : {false, true}) {
    const Medium m = smallMedium(varyD);
    const std::string path = tmpPath(varyD ? "round_trip_d.vdb" : "round_trip.vdb");
    writeMedium(path, m);
    const Medium r = readMedium(path);
    EXPECT_EQ(r.particles.dim, 3);
    EXPECT_EQ(r.particles.axis, 2);
    EXPECT_DOUBLE_EQ(r.particles.dx, m.particles.dx);
    EXPECT_EQ(r.particles.hi, m.particles.hi);
    EXPECT_EQ(r.solid.dims, m.solid.dims);
    EXPECT_EQ(r.solid.solid, m.solid.solid);
    EXPECT_EQ(r.info.seed, m.info.seed);
    EXPECT_EQ(r.info.generator_params, m.info.generator_params);
    EXPECT_TRUE(r.info.flood_filled);
    EXPECT_DOUBLE_EQ(r.info.porosity, m.info.porosity);
    expectSameParticles(m.particles, r.particles);
  }
}

TEST(MediumFile, TwoDimensionalMediumKeepsZeroThirdCoordinate) {
  Medium m;
  m.particles.dim = 2;
  m.particles.axis = 1;
  m.particles.dx = 1e-4;
  m.particles.hi = {3e-4, 2e-4, 0};
  m.solid.dims = {3, 2, 1};
  m.solid.solid.assign(6, 0);
  for (int j = -3; j < 5; ++j)
    for (int i = 0; i < 3; ++i)
      m.particles.add({(i + 0.5) * 1e-4, (j + 0.5) * 1e-4, 0}, 1e-8, 1.0,
                      j < 0 ? Kind::Inlet : j >= 2 ? Kind::Outlet : Kind::Fluid);
  const std::string path = tmpPath("two_d.vdb");
  writeMedium(path, m);
  const Medium r = readMedium(path);
  expectSameParticles(m.particles, r.particles);
  for (const Vec3& x : r.particles.position) EXPECT_EQ(x[2], 0.0);
}

TEST(MediumFile, WriteFailureLeavesNothingBehind) {
  const std::string dir = tmpPath("no_such_dir");
  EXPECT_THROW(writeMedium(dir + "/m.vdb", smallMedium(false)), MediumError);
  EXPECT_FALSE(fs::exists(dir));
  Medium empty = smallMedium(false);
  empty.particles = ParticleSet{empty.particles.dim, empty.particles.axis, empty.particles.dx,
                                empty.particles.lo, empty.particles.hi};
  const std::string path = tmpPath("empty.vdb");
  fs::remove(path);
  EXPECT_THROW(writeMedium(path, empty), MediumError);
  EXPECT_FALSE(fs::exists(path));
}

TEST(MediumFile, RefusesMissingAndForeignFiles) {
  expectRefused(tmpPath("does_not_exist.vdb"), "no such file");
  const std::string dir = tmpPath("a_directory.vdb");
  fs::create_directories(dir);
  expectRefused(dir, "is a directory");
  const std::string fifo = tmpPath("a_fifo.vdb");
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  expectRefused(fifo, "not a regular file");  // refused without opening it (which would block)
  fs::remove(fifo);
  const std::string junk = tmpPath("junk.vdb");
  { std::FILE* f = std::fopen(junk.c_str(), "w"); std::fputs("not a vdb", f); std::fclose(f); }
  expectRefused(junk, "not a readable OpenVDB file");
  const std::string foreign = tmpPath("foreign.vdb");
  openvdb::io::File(foreign).write(openvdb::GridPtrVec{openvdb::FloatGrid::create()});
  expectRefused(foreign, "not a poresph medium");
}

TEST(MediumFile, RefusesSchemaViolations) {
  expectRefused(tampered("schema99", [](auto&, openvdb::MetaMap& m) {
                  m.removeMeta("poresph_schema_version");
                  m.insertMeta("poresph_schema_version", openvdb::Int32Metadata(99));
                }), "schema version 99");
  expectRefused(tampered("no_solid", [](openvdb::GridPtrVec& g, auto&) { dropGrid(g, "solid"); }), "grid 'solid' is missing");
  expectRefused(tampered("no_particles_grid", [](openvdb::GridPtrVec& g, auto&) { dropGrid(g, "particles"); }, pointListMedium()),
                "grid 'particles' (or 'fluid') is missing");
  expectRefused(tampered("no_fluid_grid", [](openvdb::GridPtrVec& g, auto&) { dropGrid(g, "fluid"); }),
                "grid 'particles' (or 'fluid') is missing");
  expectRefused(tampered("no_dx", [](auto&, openvdb::MetaMap& m) { m.removeMeta("dx"); }), "'dx' is missing");
  expectRefused(tampered("dx_string", [](auto&, openvdb::MetaMap& m) {
                  m.removeMeta("dx");
                  m.insertMeta("dx", openvdb::StringMetadata("0.2mm"));
                }), "'dx' has type string");
}

TEST(MediumFile, RefusesBadParticleAttributes) {
  namespace vp = openvdb::points;
  auto particles = [](openvdb::GridPtrVec& g) {
    for (auto& grid : g)
      if (grid->getName() == "particles") return openvdb::gridPtrCast<vp::PointDataGrid>(grid);
    return vp::PointDataGrid::Ptr();
  };
  expectRefused(tampered("kind_float", [&](openvdb::GridPtrVec& g, auto&) {
                  auto grid = particles(g);
                  vp::dropAttribute(grid->tree(), "kind");
                  vp::appendAttribute<float>(grid->tree(), "kind");
                }, pointListMedium()), "'kind' has type float, expected int32");
  expectRefused(tampered("bad_kind", [&](openvdb::GridPtrVec& g, auto&) {
                  vp::appendAttribute<float>(particles(g)->tree(), "D", 1.0f);
                  vp::dropAttribute(particles(g)->tree(), "kind");
                  vp::appendAttribute<int32_t>(particles(g)->tree(), "kind", 7);
                }, pointListMedium()), "kind 7");
  expectRefused(tampered("nan_d", [&](openvdb::GridPtrVec& g, auto&) {
                  vp::appendAttribute<float>(particles(g)->tree(), "D", std::nanf(""));
                }, pointListMedium()), "diffusivity");
  expectRefused(tampered("negative_d", [&](openvdb::GridPtrVec& g, auto&) {
                  vp::appendAttribute<float>(particles(g)->tree(), "D", -1.0f);
                }, pointListMedium()), "diffusivity");
  expectRefused(tampered("zero_points", [&](openvdb::GridPtrVec& g, auto&) {
                  auto grid = particles(g);
                  grid->tree().clear();
                }, pointListMedium()), "no particles");
}

namespace {
// A 3 x 2 2-D column (gradient along y) with its boundary layers.
Medium twoDimensional() {
  Medium m;
  m.particles.dim = 2;
  m.particles.axis = 1;
  m.particles.dx = 1e-4;
  m.particles.hi = {3e-4, 2e-4, 0};
  m.solid.dims = {3, 2, 1};
  m.solid.dx = 1e-4;
  m.solid.solid.assign(6, 0);
  for (int j = -3; j < 5; ++j)
    for (int i = 0; i < 3; ++i)
      m.particles.add({(i + 0.5) * 1e-4, (j + 0.5) * 1e-4, 0}, 1e-8, 1.0,
                      j < 0 ? Kind::Inlet : j >= 2 ? Kind::Outlet : Kind::Fluid);
  return m;
}
}  // namespace

TEST(MediumFile, PeriodicAxesRoundTripAsZeroOneVector) {
  using Axes = std::array<bool, 3>;
  for (const Axes& axes : {Axes{false, false, false}, Axes{true, true, false}, Axes{true, true, true}, Axes{false, true, false}}) {
    Medium m = smallMedium(false);
    m.particles.periodic = axes;
    const std::string path = tmpPath("periodic.vdb");
    writeMedium(path, m);
    const Medium r = readMedium(path);
    EXPECT_EQ(r.particles.periodic, axes);
    EXPECT_EQ(r.info.schema_version, 3);
    expectSameParticles(m.particles, r.particles);
    openvdb::io::File f(path);
    f.open();
    const auto v = f.getMetadata()->metaValue<openvdb::Vec3i>("periodic_axes");
    f.close();
    EXPECT_EQ(v, openvdb::Vec3i(axes[0], axes[1], axes[2]));
  }
  Medium flat = twoDimensional();
  flat.particles.periodic = {true, true, false};
  writeMedium(tmpPath("periodic_2d.vdb"), flat);
  EXPECT_EQ(readMedium(tmpPath("periodic_2d.vdb")).particles.periodic, flat.particles.periodic);
}

TEST(MediumFile, SchemaOneFilesStillReadAsNotPeriodic) {
  Medium periodic = smallMedium(true);
  periodic.particles.periodic = {true, true, false};
  const std::string v1 = tampered("schema1", [](auto&, openvdb::MetaMap& m) {
    m.removeMeta("poresph_schema_version");
    m.insertMeta("poresph_schema_version", openvdb::Int32Metadata(1));
    m.removeMeta("periodic_axes");
  }, periodic);
  const Medium r = readMedium(v1);
  EXPECT_EQ(r.info.schema_version, 1);
  EXPECT_EQ(r.particles.periodic, (std::array<bool, 3>{false, false, false}));
  EXPECT_EQ(r.solid.solid, periodic.solid.solid);
  EXPECT_EQ(r.info.generator_params, periodic.info.generator_params);
  expectSameParticles(periodic.particles, r.particles);
  // Rewritten, it becomes a schema-3 file.
  writeMedium(tmpPath("schema1_rewritten.vdb"), r);
  EXPECT_EQ(readMedium(tmpPath("schema1_rewritten.vdb")).info.schema_version, 3);
  expectRefused(tampered("schema1_with_axes", [](auto&, openvdb::MetaMap& m) {
                  m.removeMeta("poresph_schema_version");
                  m.insertMeta("poresph_schema_version", openvdb::Int32Metadata(1));
                }), "'periodic_axes' is not part of schema version 1");
  expectRefused(tampered("schema4", [](auto&, openvdb::MetaMap& m) {
                  m.removeMeta("poresph_schema_version");
                  m.insertMeta("poresph_schema_version", openvdb::Int32Metadata(4));
                }), "schema version 4 is not supported");
}

TEST(MediumFile, RefusesBadPeriodicAxes) {
  auto setAxes = [](openvdb::Vec3i v) {
    return [v](auto&, openvdb::MetaMap& m) {
      m.removeMeta("periodic_axes");
      m.insertMeta("periodic_axes", openvdb::Vec3IMetadata(v));
    };
  };
  expectRefused(tampered("axes_two", setAxes({1, 2, 0})), "each entry must be 0 or 1");
  expectRefused(tampered("axes_negative", setAxes({0, 0, -1})), "each entry must be 0 or 1");
  expectRefused(tampered("axes_missing", [](auto&, openvdb::MetaMap& m) { m.removeMeta("periodic_axes"); }),
                "'periodic_axes' is missing");
  expectRefused(tampered("axes_string", [](auto&, openvdb::MetaMap& m) {
                  m.removeMeta("periodic_axes");
                  m.insertMeta("periodic_axes", openvdb::StringMetadata("xy"));
                }), "'periodic_axes' has type string");
  expectRefused(tampered("axes_2d_z", setAxes({1, 0, 1}), twoDimensional()), "cannot be periodic along z");
  Medium flat = twoDimensional();
  flat.particles.periodic = {false, false, true};
  const std::string path = tmpPath("written_2d_z.vdb");
  fs::remove(path);
  EXPECT_THROW(writeMedium(path, flat), MediumError);
  EXPECT_FALSE(fs::exists(path));
}

// Sub-voxel pair apertures travel with their particle (the file orders particles by voxel); a set
// without them writes no aperture attribute and reads back without them; out of [0, 1] is refused.
TEST(MediumFile, PairAperturesRoundTripWithTheirParticles) {
  Medium m = smallMedium(false);
  ParticleSet& p = m.particles;
  const std::size_t slots = 13;
  auto value = [&](const Vec3& x, std::size_t s) {  // varies with the site and the slot, in [0, 1]
    long k[3];
    for (int a = 0; a < 3; ++a) k[a] = std::lround(x[a] / p.dx - 0.5) + 3;
    return float((7 * k[0] + 11 * k[1] + 13 * k[2] + 3 * long(s)) % 17) / 16.0f;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.volume[i] *= 0.5;
    for (std::size_t s = 0; s < slots; ++s) p.aperture.push_back(value(p.position[i], s));
  }
  const std::string path = tmpPath("apertures.vdb");
  writeMedium(path, m);
  const Medium r = readMedium(path);
  ASSERT_EQ(r.particles.aperture.size(), r.particles.size() * slots);
  for (std::size_t i = 0; i < r.particles.size(); ++i)
    for (std::size_t s = 0; s < slots; ++s)
      EXPECT_FLOAT_EQ(r.particles.aperture[i * slots + s], value(r.particles.position[i], s));
  const std::string plain = tmpPath("no_apertures.vdb");
  writeMedium(plain, smallMedium(false));
  EXPECT_TRUE(readMedium(plain).particles.aperture.empty());
  m.particles.aperture[5] = 1.5f;
  EXPECT_THROW(writeMedium(tmpPath("bad_aperture.vdb"), m), MediumError);
  m.particles.aperture.pop_back();
  EXPECT_THROW(writeMedium(tmpPath("bad_aperture.vdb"), m), MediumError);
}

// A lattice medium is stored as the mask of its fluid sites (schema 3) and reads back as the same
// particles, in the same order as the point list of the same sites: the solver cannot tell.
TEST(MediumFile, LatticeMediumIsStoredAsFluidMaskAndReadsBackTheSameSet) {
  const Medium m = smallMedium(false);
  const std::string path = tmpPath("lattice.vdb");
  writeMedium(path, m);
  EXPECT_EQ(gridNames(path), (std::vector<std::string>{"fluid", "solid"}));
  const Medium r = readMedium(path);
  EXPECT_EQ(r.info.schema_version, 3);
  expectSameParticles(m.particles, r.particles);
  auto sortedPositions = [](std::vector<Vec3> x) { return std::sort(x.begin(), x.end()), x; };
  EXPECT_EQ(sortedPositions(r.particles.position), sortedPositions(m.particles.position));  // exact: site centres
  EXPECT_TRUE(r.particles.aperture.empty());

  Medium points = m;  // the same sites, but volumes the mask cannot imply: a point list
  for (double& v : points.particles.volume) v *= 1.5;
  const std::string listed = tmpPath("lattice_as_points.vdb");
  writeMedium(listed, points);
  EXPECT_EQ(gridNames(listed), (std::vector<std::string>{"particles", "solid"}));
  const Medium q = readMedium(listed);
  ASSERT_EQ(q.particles.size(), r.particles.size());
  for (std::size_t i = 0; i < q.particles.size(); ++i) {
    EXPECT_EQ(q.particles.kind[i], r.particles.kind[i]) << i;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(q.particles.position[i][c], r.particles.position[i][c], 1e-12) << i;
  }

  const Medium flat = twoDimensional();
  writeMedium(tmpPath("lattice_2d.vdb"), flat);
  EXPECT_EQ(gridNames(tmpPath("lattice_2d.vdb")), (std::vector<std::string>{"fluid", "solid"}));
  const Medium f = readMedium(tmpPath("lattice_2d.vdb"));
  expectSameParticles(flat.particles, f.particles);
}

// Whatever the mask cannot say goes into a point list: an off-centre particle, two boundary layers,
// a fluid particle beyond the lattice, a diffusivity other than 1.
TEST(MediumFile, SetsTheMaskCannotImplyAreStoredAsPointLists) {
  std::vector<std::pair<std::string, Medium>> cases;
  cases.emplace_back("off_centre", pointListMedium());
  Medium twoLayers = smallMedium(false);
  for (std::size_t i = twoLayers.particles.size(); i-- > 0;) {
    const double z = twoLayers.particles.position[i][2] / twoLayers.particles.dx;
    if (z < -2 || z > 7) {
      ParticleSet& p = twoLayers.particles;
      p.position.erase(p.position.begin() + long(i)), p.volume.erase(p.volume.begin() + long(i));
      p.diffusivity.erase(p.diffusivity.begin() + long(i)), p.kind.erase(p.kind.begin() + long(i));
    }
  }
  cases.emplace_back("two_layers", twoLayers);
  Medium beyond = smallMedium(false);
  beyond.particles.add({(4 + 0.5) * beyond.particles.dx, 0.5 * beyond.particles.dx, 0.5 * beyond.particles.dx},
                       std::pow(beyond.particles.dx, 3), 1.0, Kind::Fluid);
  cases.emplace_back("beyond_lattice", beyond);
  cases.emplace_back("varied_d", smallMedium(true));
  for (const auto& [name, m] : cases) {
    const std::string path = tmpPath("points_" + name + ".vdb");
    writeMedium(path, m);
    EXPECT_EQ(gridNames(path), (std::vector<std::string>{"particles", "solid"})) << name;
    expectSameParticles(m.particles, readMedium(path).particles);
  }
}

TEST(MediumFile, RefusesBadFluidMasks) {
  auto fluidGrid = [](openvdb::GridPtrVec& g) {
    for (auto& grid : g)
      if (grid->getName() == "fluid") return openvdb::gridPtrCast<openvdb::BoolGrid>(grid);
    return openvdb::BoolGrid::Ptr();
  };
  expectRefused(tampered("fluid_and_points", [&](openvdb::GridPtrVec& g, auto&) {
                  auto points = openvdb::points::PointDataGrid::create();
                  points->setName("particles");
                  g.push_back(points);
                }), "both grid 'particles' and grid 'fluid'");
  expectRefused(tampered("fluid_in_schema2", [](auto&, openvdb::MetaMap& m) {
                  m.removeMeta("poresph_schema_version");
                  m.insertMeta("poresph_schema_version", openvdb::Int32Metadata(2));
                }), "grid 'fluid' is not part of schema version 2");
  expectRefused(tampered("fluid_outside", [&](openvdb::GridPtrVec& g, auto&) {
                  fluidGrid(g)->tree().setValueOn(openvdb::Coord(1, 1, 5), true);
                }), "grid 'fluid' has a voxel outside lattice_dims");
  expectRefused(tampered("fluid_tile", [&](openvdb::GridPtrVec& g, auto&) {
                  fluidGrid(g)->tree().addTile(1, openvdb::Coord(0, 0, 0), true, true);
                }), "grid 'fluid' has tile values");
  expectRefused(tampered("fluid_float", [&](openvdb::GridPtrVec& g, auto&) {
                  for (auto& grid : g)
                    if (grid->getName() == "fluid") {
                      auto f = openvdb::FloatGrid::create();
                      f->setName("fluid");
                      grid = f;
                    }
                }), "grid 'fluid' is not a BoolGrid");
}

// OpenVDB reads a truncated BoolGrid without an error; the site counts in the metadata make every
// cut of a lattice medium's file either refused or (when only bytes past the grids' voxels are
// lost) read as the very same medium.
TEST(MediumFile, TruncatedLatticeFileIsRefusedOrReadsTheSameMedium) {
  const Medium m = smallMedium(false);
  const std::string path = tmpPath("truncate_good.vdb");
  writeMedium(path, m);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const Medium whole = readMedium(path);
  const std::string cut = tmpPath("truncated.vdb");
  int refused = 0, same = 0;
  for (std::size_t keep = bytes.size() / 2; keep < bytes.size(); keep += 1 + (keep < bytes.size() - 200 ? 30 : 0)) {
    std::ofstream(cut, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(keep));
    try {
      const Medium r = readMedium(cut);
      EXPECT_EQ(r.solid.solid, whole.solid.solid) << keep << " of " << bytes.size() << " bytes";
      EXPECT_EQ(r.particles.position, whole.particles.position) << keep << " of " << bytes.size() << " bytes";
      EXPECT_EQ(r.particles.kind, whole.particles.kind) << keep << " of " << bytes.size() << " bytes";
      ++same;
    } catch (const MediumError&) {
      ++refused;
    }
  }
  EXPECT_GT(refused, 0);
  std::printf("truncations: %d refused, %d read as the same medium\n", refused, same);
}
