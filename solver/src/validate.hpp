#pragma once
// Checks shared by runTransient, solveSteady and findConnectivity: a particle set the solver can
// use, or std::invalid_argument with one line naming the field.
#include <optional>
#include <string>

#include "poresph/connectivity.hpp"
#include "poresph/particle_set.hpp"

namespace poresph::detail {

void validateParticles(const ParticleSet& particles);
/// Throws when `value` is not finite and > 0, naming it `what`.
void requirePositive(double value, const char* what);
/// Throws when a caller's connectivity is not one flag per particle of the set.
void requireMatchingConnectivity(const ParticleSet& particles, const std::optional<Connectivity>& connectivity);
/// A number as error messages show it (shortest stream form).
std::string num(double v);

}  // namespace poresph::detail
