#pragma once
// Checks shared by runTransient, solveSteady and findConnectivity: a particle set the solver can
// use, or std::invalid_argument with one line naming the field.
#include <string>

#include "poresph/particle_set.hpp"

namespace poresph::detail {

void validateParticles(const ParticleSet& particles);
/// Throws when `value` is not finite and > 0, naming it `what`.
void requirePositive(double value, const char* what);
/// A number as error messages show it (shortest stream form).
std::string num(double v);

}  // namespace poresph::detail
