#pragma once
// Checks shared by the Discretisation and the solvers: a particle set the solver can use, or
// std::invalid_argument with one line naming the field.
#include <array>
#include <string>

#include "poresph/discretisation.hpp"
#include "poresph/particle_set.hpp"

namespace poresph::detail {

void validateParticles(const ParticleSet& particles);
/// Throws when `value` is not finite and > 0, naming it `what`.
void requirePositive(double value, const char* what);
/// Throws unless a solver's settings ask for the discretisation it is given (naming the first
/// field that differs), so that a typed value is never silently replaced by the discretisation's.
void requireSameDiscretisation(const DiscretisationSettings& built, const DiscretisationSettings& asked);
/// Throws unless D_e and h_factor are physically meaningful: 1e-16 <= D_e <= 1e-3 m^2/s (solids to
/// gases) and 0 < h_factor <= 4 (a kernel reaching 8 dx already has thousands of neighbours).
void requireMeaningful(const DiscretisationSettings& s);
/// Throws unless every wrapped or mirrored axis exists and holds every particle inside the box, no
/// axis is both, the gradient axis is not mirrored and is wrapped only without boundary particles.
void requireWrappable(const ParticleSet& particles, const std::array<bool, 3>& wrap, const std::array<bool, 3>& mirror);
/// "xz", or "none": the axes as messages and reports name them.
std::string axesText(const std::array<bool, 3>& axes);
/// A number as error messages show it (shortest stream form).
std::string num(double v);

}  // namespace poresph::detail
