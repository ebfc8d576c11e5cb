#pragma once
/// \file medium_file.hpp
/// Reader and writer of `medium.vdb`, the one file that passes from geometry to solver.
/// The schema is documented in docs/MEDIUM_FORMAT.md; readMedium() validates every rule there.
///
/// \code
///   poresph::Medium m = poresph::readMedium("medium.vdb");   // throws poresph::MediumError
///   poresph::writeMedium("copy.vdb", m);                       // temp file + rename
/// \endcode
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "poresph/particle_set.hpp"

namespace poresph {

/// The version writeMedium() writes. readMedium() also reads versions 2 (particles always as a
/// point list) and 1 (no `periodic_axes`: periodic along no axis).
inline constexpr int kMediumSchemaVersion = 3;

/// Any problem with a medium file; what() is one line naming the file and the fault.
struct MediumError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Dense solid/pore lattice of the column. Site (i, j, k) has its centre at
/// origin + ((i + 1/2) dx, (j + 1/2) dx, (k + 1/2) dx). In 2-D dims[2] = 1.
struct SolidMask {
  std::array<int, 3> dims{0, 0, 0};
  double dx = 0.0;
  Vec3 origin{0, 0, 0};           ///< corner of site (0,0,0), usually the column's lo
  std::vector<std::uint8_t> solid; ///< 1 = solid, 0 = pore; index i + dims[0] * (j + dims[1] * k)

  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims[0]) * (std::size_t(j) + std::size_t(dims[1]) * std::size_t(k));
  }
  std::size_t sites() const { return std::size_t(dims[0]) * dims[1] * dims[2]; }
};

/// File metadata: what the medium is and what made it.
struct MediumInfo {
  int schema_version = kMediumSchemaVersion;  ///< as read; writeMedium() always writes kMediumSchemaVersion
  double porosity = 0.0;             ///< total pore fraction of the column, closed pores included
  double porosity_open = 0.0;        ///< pore fraction connected to an end face (the fluid particles)
  double closed_pore_fraction = 0.0; ///< closed pore volume / total pore volume
  std::int64_t closed_pore_count = 0;
  bool flood_filled = false;         ///< closed pores were removed from the particle set
  std::string generator;             ///< e.g. "mkmedium --plates"
  std::string generator_version;
  std::string generator_params;      ///< JSON object with every parameter
  std::uint64_t seed = 0;
};

struct Medium {
  MediumInfo info;
  ParticleSet particles; ///< dim, axis, dx and the column box live here
  SolidMask solid;
};

/// Writes `m` to `path` through a temporary file in the same directory, renamed on success,
/// so a failure never leaves a half-written file. A lattice medium (every particle on a site
/// centre, V = dx^dim, D = 1, no pair apertures, three full boundary layers at each end) is
/// stored as a mask of its fluid sites, anything else as a point list (docs/MEDIUM_FORMAT.md);
/// readMedium() gives the same particle set back either way. Throws MediumError.
void writeMedium(const std::string& path, const Medium& m);

/// Reads and validates `path`. Throws MediumError naming the file and the first fault found.
Medium readMedium(const std::string& path);

}  // namespace poresph
