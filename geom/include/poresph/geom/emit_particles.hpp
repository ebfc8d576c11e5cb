#pragma once
/// \file emit_particles.hpp
/// Turns a voxelised, flood-filled column into the solver's particle set and the medium.vdb
/// metadata (METHOD.md sections 3-4): one fluid particle (volume dx^d, D = 1) per open pore site,
/// at the site centre; `boundary_layers` full layers of boundary particles (D = 1) beyond each end
/// face across the whole cross-section: inlet at x_axis = -(j + 1/2) dx, outlet at L + (j + 1/2) dx,
/// j = 0 .. layers-1: poresph::particlesFromMask on the mask with its closed pores made solid.
///
/// \code
///   poresph::geom::FloodFill f = poresph::geom::floodFill(mask, 3, 2);
///   poresph::geom::EmitSettings e;  // 3-D, axis z, three layers, closed pores removed
///   poresph::Medium m = poresph::geom::makeMedium(mask, f, e);
///   m.info.generator_params = json.dump();  m.info.seed = seed;
///   poresph::writeMedium("medium.vdb", m);
/// \endcode
#include <array>

#include "poresph/geom/flood_fill.hpp"
#include "poresph/medium_file.hpp"

namespace poresph::geom {

struct EmitSettings {
  int dim = 3;
  int axis = 2;              ///< gradient axis; the project's media use the last dimension
  int boundary_layers = 3;
  bool keep_closed = false;  ///< true: closed pores stay in the particle set (flood_filled = false)
  /// Recorded as ParticleSet::periodic; the boundary layers are emitted whatever it says (a solver
  /// that wraps the gradient axis ignores them). Give the flood fill the same axes.
  std::array<bool, 3> periodic{false, false, false};
};

/// The particle set. Throws std::invalid_argument on bad settings (periodic[2] in 2-D among them)
/// or a flood fill of another mask.
ParticleSet emitParticles(const SolidMask& mask, const FloodFill& fill, const EmitSettings& s);

/// Porosities and closed-pore figures of MediumInfo (generator fields left empty).
/// porosity_open is the connected pore fraction whether or not closed pores are kept.
MediumInfo describeMedium(const SolidMask& mask, const FloodFill& fill, bool keep_closed);

/// Both of the above plus the mask: a Medium ready for writeMedium() once the caller has filled
/// info.generator, generator_version, generator_params and seed (set here to "poresph::geom",
/// poresph::kVersion, "{}" and 0).
Medium makeMedium(const SolidMask& mask, const FloodFill& fill, const EmitSettings& s);

}  // namespace poresph::geom
