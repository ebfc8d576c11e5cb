#pragma once
// sphdiff's output files: the JSON report, the CSVs of tau(T_v), R^2(T_v) and of the profiles
// beside the fitted curve, and legacy-VTK point files of the concentration at snapshot times.
// Every file is written to a temporary in the same directory and renamed (poresph::writeFileAtomically).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "options.hpp"
#include "poresph/analysis.hpp"
#include "poresph/medium_file.hpp"

namespace poresph::sphdiff {

/// Paths of the files beside the report, derived from Options::prefix.
struct OutputPaths {
  std::string series_csv, profiles_csv;
  std::vector<std::string> snapshots;  ///< one per snapshot time
};
OutputPaths outputPaths(const Options& o);


/// "heun", "bdf2" or "cn": the --integrator spelling, also used in the report.
const char* integratorName(Integrator integrator);

nlohmann::json buildReport(const Options& o, const Medium& m, const AnalysisResult& r, const OutputPaths& paths);
std::string seriesCsv(const AnalysisResult& r);
std::string profilesCsv(const AnalysisResult& r, int terms);
std::string snapshotVtk(const ParticleSet& p, const AnalysisResult& r, std::size_t snapshot, double tv);
/// The snapshot as a .npy float64 array over the column's lattice sites, shape (nx, ny[, nz])
/// indexed [x, y, z] (Fortran order), C/C_0 on fluid sites and NaN where no fluid particle sits.
std::string snapshotNpy(const ParticleSet& p, const AnalysisResult& r, std::size_t snapshot);
/// Throws std::invalid_argument unless every fluid particle sits on a site of the column's lattice
/// (what snapshotNpy needs).
void requireLatticeFluid(const ParticleSet& p);

}  // namespace poresph::sphdiff
