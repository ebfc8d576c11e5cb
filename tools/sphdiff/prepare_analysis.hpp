#pragma once
// The settings a medium file implies for its analysis, shared by sphdiff and the Python module:
// which lateral faces wrap (--lateral against the file's periodic axes), --tensor's periodicity
// rule, and the refusal of closed pores in a flood-filled file.
#include "options.hpp"
#include "poresph/lattice_box.hpp"
#include "poresph/medium_file.hpp"

namespace poresph::sphdiff {

/// Sets o.analysis (wrap, mirror, refuse_closed) and o.lateral_seamed from `m`, then validates
/// the settings against its particles. Throws std::invalid_argument naming the option (a tensor
/// on a medium that is not periodic along every axis among them).
///
/// \code
///   const Medium m = readMedium(o.medium);
///   prepareAnalysis(o, m);
///   const AnalysisResult r = analyse(m.particles, o.analysis);
/// \endcode
void prepareAnalysis(Options& o, const Medium& m);

/// The same for a lattice file read by box (its metadata alone): wrap, mirror and
/// o.lateral_seamed from its periodic axes. The settings are checked by the solve.
void prepareBoxAnalysis(Options& o, const LatticeLayout& layout);

}  // namespace poresph::sphdiff
