#pragma once
/// \file mask_particles.hpp
/// A particle set from a solid/pore lattice (METHOD.md sections 3-4), for media built in code or
/// read from an image: one fluid particle (D = 1, V = dx^dim) at the centre of every pore site,
/// closed pores included (the solver's connectivity excludes them), plus `layers` full layers of
/// boundary particles beyond each end face along the gradient axis, at -(j + 1/2) dx and
/// L + (j + 1/2) dx. Nothing is placed beyond the lateral faces (no flux there).
///
/// \code
///   poresph::SolidMask m = poresph::openMask({120, 120, 1}, 1e-4);   // n = 1, 2-D, 12 mm square
///   m.solid[m.index(60, 60, 0)] = 1;
///   poresph::ParticleSet p = poresph::particlesFromMask(m, 2, 1);     // gradient along y
/// \endcode
#include <array>

#include "poresph/medium_file.hpp"
#include "poresph/particle_set.hpp"

namespace poresph {

/// An all-pore lattice of dims sites (dims[2] = 1 in 2-D) at spacing dx with its origin at 0.
/// Throws std::invalid_argument on non-positive dims or dx.
SolidMask openMask(const std::array<int, 3>& dims, double dx);

/// Throws std::invalid_argument on dim not 2 or 3, an axis outside 0..dim-1, layers < 1, a mask
/// whose solid vector does not match its dims, or dims[2] != 1 in 2-D. In 2-D the third
/// coordinate of every particle is 0.
ParticleSet particlesFromMask(const SolidMask& mask, int dim, int axis, int layers = 3);

}  // namespace poresph
