// sphdiff's analysis settings from a medium file (see prepare_analysis.hpp).
#include "prepare_analysis.hpp"

#include <stdexcept>
#include <string>

namespace poresph::sphdiff {
namespace {

bool lateralPeriodic(const ParticleSet& p) {
  bool periodic = true;
  for (int a = 0; a < p.dim; ++a)
    if (a != p.axis) periodic = periodic && p.periodic[std::size_t(a)];
  return periodic;
}

// --lateral and --tensor against what the file says of its geometry.
void applyPeriodicity(Options& o, const ParticleSet& p) {
  const bool file_lateral = lateralPeriodic(p);
  const bool periodic = o.lateral.empty() ? file_lateral : o.lateral == "periodic";
  for (int a = 0; a < p.dim; ++a) {
    o.analysis.transient.wrap[std::size_t(a)] = a != p.axis && periodic;
    o.analysis.transient.mirror[std::size_t(a)] = a != p.axis && o.lateral == "mirror";
  }
  o.lateral_seamed = periodic && !file_lateral;
  if (o.analysis.tensor)
    for (int a = 0; a < p.dim; ++a)
      if (!p.periodic[std::size_t(a)])
        throw std::invalid_argument(std::string("--tensor needs a medium periodic along every axis (mkmedium "
                                                "--periodic all); ") +
                                    o.medium + " is not periodic along " + "xyz"[a]);
}

}  // namespace

void prepareBoxAnalysis(Options& o, const LatticeLayout& layout) { applyPeriodicity(o, layout.frame); }

void prepareAnalysis(Options& o, const Medium& m) {
  applyPeriodicity(o, m.particles);
  // The file's flood fill wrapped where its geometry is periodic: walls there may close pores.
  o.analysis.refuse_closed = m.info.flood_filled && (o.analysis.transient.wrapsAny() || !lateralPeriodic(m.particles));
  validateAnalysis(m.particles, o.analysis);
}

}  // namespace poresph::sphdiff
