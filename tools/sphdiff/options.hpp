#pragma once
// sphdiff's settings as parsed from the command line, and the parsers of its list/range flags.
#include <string>
#include <vector>

#include "poresph/analysis.hpp"

namespace poresph::sphdiff {

/// Exit statuses (docs/SPHDIFF.md).
enum Exit : int { kOk = 0, kFailure = 1, kBadInput = 2, kNotConnected = 3, kCheckFailed = 4 };

struct Options {
  std::string medium;
  AnalysisSettings analysis;     ///< everything the library needs
  std::string report;            ///< JSON report path
  std::string prefix;            ///< CSV / VTK path prefix
  bool quiet = false;
  bool n1_check = false;
  int n1_dim = 2;
  std::string command_line;
  std::string snapshot_format = "vtk";  ///< --snapshot-format: vtk (particles) or npy (the lattice field)
  std::string lateral;          ///< --lateral as typed: "walls", "periodic" or "" (what the file says)
  bool lateral_seamed = false;  ///< lateral faces wrapped though the file's geometry is not periodic there
  std::string engine = "builtin";  ///< --engine: builtin or petsc (engine.hpp)
  std::string petsc_options;       ///< --petsc-options, PETSc's own -ksp_* / -pc_* options
};

/// "0.05,0.1,0.2" -> values; throws std::invalid_argument naming `flag` on a bad entry.
std::vector<double> parseList(const std::string& text, const std::string& flag);

/// "START:STOP:STEP" -> poresph::tvRange(START, STOP, STEP).
std::vector<double> parseRange(const std::string& text, const std::string& flag);

/// Merges extra times (snapshots, --tau-at) into the output times, in order, and returns them as
/// the exact output values they matched (to 1e-9 relative), sorted and without duplicates.
std::vector<double> mergeSnapshots(std::vector<double>& output_tv, const std::vector<double>& snapshot_tv);

}  // namespace poresph::sphdiff
